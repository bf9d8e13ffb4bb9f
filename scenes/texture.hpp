#pragma once
// Procedural surface reflectance, evaluated at a ray hit. Cheap by design (it runs once per
// camera ray): an integer hash, value noise with at most three octaves, box-filtered line
// patterns. Band-limiting: `footprint_m` is the width of the pixel's footprint on the surface;
// noise octaves fade out before their wavelength falls under two footprints (they are replaced
// by their mean), line patterns (mortar, joints, window edges, markings) are box-filtered over
// the footprint analytically, so distant surfaces converge to their mean albedo instead of
// aliasing.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "scenes/scene.hpp"

namespace mcvo::scenes {

// ---- hashing and noise ----------------------------------------------------------------------
inline uint32_t hash_u32(uint32_t x) {
  x ^= x >> 16;
  x *= 0x7feb352dU;
  x ^= x >> 15;
  x *= 0x846ca68bU;
  x ^= x >> 16;
  return x;
}
// Lattice hash for noise: one multiply-xorshift round on a linear combination (cheap; it runs
// four times per noise octave per ray).
inline uint32_t hash_2i(int32_t i, int32_t j, uint32_t seed) {
  uint32_t h = static_cast<uint32_t>(i) * 0x8da6b343U + static_cast<uint32_t>(j) * 0xd8163841U + seed * 0xcb1ab31fU;
  h ^= h >> 15;
  h *= 0x2c1b3c6dU;
  h ^= h >> 12;
  h *= 0x297a2d39U;
  h ^= h >> 15;
  return h;
}
// Uniform in [0, 1).
inline float hash_unit(uint32_t seed, uint32_t i) {
  return static_cast<float>(hash_u32(hash_u32(seed) ^ (i * 0x9e3779b9U)) >> 8) * (1.0f / 16777216.0f);
}
inline float to_unit(uint32_t h) { return static_cast<float>(h >> 8) * (1.0f / 16777216.0f); }

// 2D value noise in [0, 1], C1 (smoothstep interpolation).
inline float value_noise(float x, float y, uint32_t seed) {
  const float fx = std::floor(x), fy = std::floor(y);
  const int32_t ix = static_cast<int32_t>(fx), iy = static_cast<int32_t>(fy);
  float tx = x - fx, ty = y - fy;
  tx = tx * tx * (3.0f - 2.0f * tx);
  ty = ty * ty * (3.0f - 2.0f * ty);
  const float a = to_unit(hash_2i(ix, iy, seed)), b = to_unit(hash_2i(ix + 1, iy, seed));
  const float c = to_unit(hash_2i(ix, iy + 1, seed)), d = to_unit(hash_2i(ix + 1, iy + 1, seed));
  return (a + (b - a) * tx) + ((c + (d - c) * tx) - (a + (b - a) * tx)) * ty;
}

// Weight of a feature of spatial frequency f (cycles/m) seen with footprint w (m): 1 when
// well resolved (f w < 0.25), 0 beyond f w = 0.5 (two footprints per period).
inline float band_weight(float f, float w) { return std::clamp(2.0f - 4.0f * f * w, 0.0f, 1.0f); }

// Zero-mean fractal value noise, octaves at freq, 2 freq, ...; amplitude about +-0.5.
inline float fbm(float x, float y, float freq, int octaves, float w, uint32_t seed) {
  float sum = 0.0f, amp = 0.5f;
  for (int o = 0; o < octaves; ++o) {
    const float bw = band_weight(freq, w);
    if (bw <= 0.0f) break;
    sum += amp * bw * (value_noise(x * freq, y * freq, seed + 977u * o) - 0.5f);
    freq *= 2.0f;
    amp *= 0.55f;
  }
  return sum;
}

// Box [a, b) repeated with period p (0 <= a <= b <= p), box-filtered over width w centred at x:
// the covered fraction in [0, 1].
inline float box_integral(float x, float p, float a, float b) {
  const float k = std::floor(x / p);
  const float r = x - k * p;
  return k * (b - a) + std::clamp(r - a, 0.0f, b - a);
}
inline float filtered_box(float x, float w, float p, float a, float b) {
  if (w >= p) return (b - a) / p;
  if (w < 1e-5f * p) {
    const float r = x - std::floor(x / p) * p;
    return (r >= a && r < b) ? 1.0f : 0.0f;
  }
  return (box_integral(x + 0.5f * w, p, a, b) - box_integral(x - 0.5f * w, p, a, b)) / w;
}
// A non-repeating box [a, b) filtered over width w at x.
inline float filtered_span(float x, float w, float a, float b) {
  if (w < 1e-6f) return (x >= a && x < b) ? 1.0f : 0.0f;
  const float lo = std::max(x - 0.5f * w, a), hi = std::min(x + 0.5f * w, b);
  return std::max(0.0f, hi - lo) / w;
}

// ---- packed scene for shading ---------------------------------------------------------------
struct PackedMaterial {
  Pattern pattern = Pattern::kUniform;
  float vis = 0.5f, nir = 0.5f, emit_vis = 0.0f, emit_nir = 0.0f;
  float contrast = 0.0f, scale = 1.0f, inv_scale = 1.0f;
  int image = -1;  // renderer's texture slot for Pattern::kImage
};
struct PackedObject {
  int material = 0, facade = -1;
  float ox = 0, oy = 0, oz = 0, tone = 1.0f;
  uint32_t seed = 0;
  bool has_uv = false;
};
struct ShadingScene {
  std::vector<PackedMaterial> materials;
  std::vector<Facade> facades;
  std::vector<PackedObject> objects;
  float grid_block = 0.0f, grid_street_w = 12.0f;
  float marking_vis = 0.65f, marking_nir = 0.60f;
};
ShadingScene pack_scene(const SceneDesc& scene);

// Result of a surface evaluation. `image` >= 0 asks the caller to multiply vis/nir by an image
// texture lookup at (img_s, img_t) (texture coordinates, 1 = one repeat).
struct SurfaceSample {
  float vis = 0.0f, nir = 0.0f, emit_vis = 0.0f, emit_nir = 0.0f;
  int image = -1;
  float img_s = 0.0f, img_t = 0.0f, img_w = 0.0f;
};

// Hit description: world position, unit geometric normal (facing the viewer), mesh uv if any,
// footprint width in metres.
struct SurfaceQuery {
  float px, py, pz, nx, ny, nz;
  float u = 0.0f, v = 0.0f;
  float footprint = 0.0f;
  uint32_t object = 0;
};

SurfaceSample shade_surface(const ShadingScene& scene, const SurfaceQuery& q);

// Up to 16 hits in structure-of-arrays form: the inputs of a SurfaceQuery per lane, and the
// fields of a SurfaceSample per lane as outputs.
struct SurfaceBatch {
  static constexpr int kMax = 16;
  int n = 0;  // lanes in use
  float px[kMax], py[kMax], pz[kMax], nx[kMax], ny[kMax], nz[kMax];
  float u[kMax], v[kMax], footprint[kMax];
  uint32_t object[kMax];
  float vis[kMax], nir[kMax], emit_vis[kMax], emit_nir[kMax];
  int image[kMax];
  float img_s[kMax], img_t[kMax], img_w[kMax];
};
// shade_surface() for every lane of the batch, with bit-identical results: lanes are grouped
// by object (and facade or not) and each group is evaluated across lanes with SIMD vectors
// (texture_batch_impl.hpp; AVX2 or AVX-512 when the CPU has it); image-textured lanes fall
// back to shade_surface().
void shade_surfaces(const ShadingScene& scene, SurfaceBatch* batch);
// For tests: the build of a level (0 SSE2, 4 lanes; 1 AVX2, 8 lanes; 2 AVX-512, 16 lanes),
// capped at the best level the CPU runs (shade_surfaces_level(), which shade_surfaces() uses).
void shade_surfaces_variant(const ShadingScene& scene, SurfaceBatch* batch, int level);
int shade_surfaces_level();

// Modulation factor (mean ~1) of a material's pattern at surface coordinates (s, t) in metres.
float pattern_factor(const PackedMaterial& m, float s, float t, float w, uint32_t seed);

}  // namespace mcvo::scenes
