// The body of shade_surfaces(): the procedural shading of texture.cpp evaluated across the
// lanes of a ray packet with SIMD vectors (GCC vector extensions). Included by
// texture_batch.cpp (baseline SSE2, 4 lanes per vector), texture_batch_avx2.cpp (-mavx2,
// 8 lanes) and texture_batch_avx512.cpp (-mavx512f/dq/bw/vl, 16 lanes), chosen at run time by
// the CPU, each inside its own namespace MCVO_BATCH_NS with MCVO_BATCH_WIDTH lanes. Every function mirrors its scalar twin
// in texture.hpp / texture.cpp operation for operation (same operands, same order,
// std::min/max/clamp/floor/round semantics including signed zeros, no FMA contraction), so
// the results are bit-identical to shade_surface() on either path; branches of the scalar code
// become per-lane selects, evaluated only when some lane takes them.
// scenes.Texture.BatchMatchesScalarShading checks the identity. Nothing here calls an inline
// function of another header (their out-of-line copies could be compiled for AVX2 and picked by
// the linker for baseline code): scalar helpers are repeated below.
#include <cstdint>
#include <cstring>
#include <utility>
#include <immintrin.h>

#include "scenes/texture.hpp"

namespace mcvo::scenes::MCVO_BATCH_NS {
namespace {

constexpr int kW = MCVO_BATCH_WIDTH;  // lanes per vector
typedef float vf __attribute__((vector_size(4 * kW)));
typedef int32_t vi __attribute__((vector_size(4 * kW)));
typedef uint32_t vu __attribute__((vector_size(4 * kW)));

inline uint32_t hash_u32_s(uint32_t x) {
  x ^= x >> 16;
  x *= 0x7feb352dU;
  x ^= x >> 15;
  x *= 0x846ca68bU;
  x ^= x >> 16;
  return x;
}
inline float to_unit_s(uint32_t h) { return static_cast<float>(h >> 8) * (1.0f / 16777216.0f); }

// Lane-wise 32-bit multiply by a constant. SSE2 has no pmulld: two pmuludq and shuffles.
inline vu mul(vu a, uint32_t c) {
#if MCVO_BATCH_WIDTH == 4 && !defined(__SSE4_1__)
  const __m128i x = (__m128i)a, k = _mm_set1_epi32(static_cast<int>(c));
  const __m128i even = _mm_mul_epu32(x, k), odd = _mm_mul_epu32(_mm_srli_epi64(x, 32), k);
  return (vu)_mm_unpacklo_epi32(_mm_shuffle_epi32(even, _MM_SHUFFLE(0, 0, 2, 0)),
                                _mm_shuffle_epi32(odd, _MM_SHUFFLE(0, 0, 2, 0)));
#else
  return a * c;
#endif
}

inline vf splat(float x) { return vf{} + x; }
inline vi splati(int32_t x) { return vi{} + x; }
inline int movemask(vi m) {
#if MCVO_BATCH_WIDTH == 16
  return _mm512_movepi32_mask((__m512i)m);
#elif MCVO_BATCH_WIDTH == 8
  return _mm256_movemask_ps((__m256)m);
#else
  return _mm_movemask_ps((__m128)m);
#endif
}
inline bool any(vi m) { return movemask(m) != 0; }
inline vf sel(vi m, vf a, vf b) { return m ? a : b; }
// std::min(a, b) = b < a ? b : a;  std::max(a, b) = a < b ? b : a;  std::clamp likewise.
inline vf vmin(vf a, vf b) { return b < a ? b : a; }
inline vf vmax(vf a, vf b) { return a < b ? b : a; }
inline vf vclamp(vf v, vf lo, vf hi) { return v < lo ? lo : (hi < v ? hi : v); }
inline vf vabs(vf x) { return (vf)((vu)x & 0x7fffffffu); }
inline vf copysign(vf mag, vf sgn) { return (vf)(((vu)mag & 0x7fffffffu) | ((vu)sgn & 0x80000000u)); }
inline vi to_int(vf x) { return __builtin_convertvector(x, vi); }
#if MCVO_BATCH_WIDTH == 16
// vrndscaleps (AVX-512), as roundps below (maskz form: GCC 12's unmasked one reads an
// uninitialised source).
inline vf vfloor(vf x) {
  return (vf)_mm512_maskz_roundscale_ps(0xFFFF, (__m512)x, _MM_FROUND_TO_NEG_INF | _MM_FROUND_NO_EXC);
}
inline vf vtrunc(vf x) { return (vf)_mm512_maskz_roundscale_ps(0xFFFF, (__m512)x, _MM_FROUND_TO_ZERO | _MM_FROUND_NO_EXC); }
#elif MCVO_BATCH_WIDTH == 8
// roundps (AVX): IEEE round-to-integral toward -inf / zero, which is std::floor / std::trunc
// exactly (signed zeros included, large values unchanged).
inline vf vfloor(vf x) { return (vf)_mm256_round_ps((__m256)x, _MM_FROUND_TO_NEG_INF | _MM_FROUND_NO_EXC); }
inline vf vtrunc(vf x) { return (vf)_mm256_round_ps((__m256)x, _MM_FROUND_TO_ZERO | _MM_FROUND_NO_EXC); }
#else
// std::floor and std::trunc on SSE2 (exact, with the sign of zero; |x| >= 2^23 is integral).
inline vf vfloor(vf x) {
  const vf t = __builtin_convertvector(__builtin_convertvector(x, vi), vf);
  const vf f = copysign(t > x ? t - 1.0f : t, x);
  return vabs(x) < 8388608.0f ? f : x;
}
inline vf vtrunc(vf x) {
  const vf t = copysign(__builtin_convertvector(__builtin_convertvector(x, vi), vf), x);
  return vabs(x) < 8388608.0f ? t : x;
}
#endif
// std::round: half away from zero (x - trunc(x) is exact).
inline vf vround(vf x) {
  const vf t = vtrunc(x);
  return copysign(vabs(x - t) >= 0.5f ? vabs(t) + 1.0f : vabs(t), x);
}

// hash_2i of texture.hpp, split after its linear combination (i C1 + j C2 + seed C3 mod 2^32),
// so that the four corners of a noise cell share it: (i + 1) C1 = i C1 + C1.
constexpr uint32_t kHi = 0x8da6b343U, kHj = 0xd8163841U;
inline vu hash_lin(vi i, vi j, uint32_t seed) { return mul((vu)i, kHi) + mul((vu)j, kHj) + seed * 0xcb1ab31fU; }
inline vu hash_mix(vu h) {
  h ^= h >> 15;
  h = mul(h, 0x2c1b3c6dU);
  h ^= h >> 12;
  h = mul(h, 0x297a2d39U);
  h ^= h >> 15;
  return h;
}
inline vu hash_2i(vi i, vi j, uint32_t seed) { return hash_mix(hash_lin(i, j, seed)); }
inline vf to_unit(vu h) { return __builtin_convertvector((vi)(h >> 8), vf) * (1.0f / 16777216.0f); }

inline vf value_noise(vf x, vf y, uint32_t seed) {
  const vf fx = vfloor(x), fy = vfloor(y);
  const vi ix = to_int(fx), iy = to_int(fy);
  vf tx = x - fx, ty = y - fy;
  tx = tx * tx * (3.0f - 2.0f * tx);
  ty = ty * ty * (3.0f - 2.0f * ty);
  const vu h = hash_lin(ix, iy, seed);
  const vf a = to_unit(hash_mix(h)), b = to_unit(hash_mix(h + kHi));
  const vf c = to_unit(hash_mix(h + kHj)), d = to_unit(hash_mix(h + (kHi + kHj)));
  return (a + (b - a) * tx) + ((c + (d - c) * tx) - (a + (b - a) * tx)) * ty;
}

inline vf band_weight(float f, vf w) { return vclamp(2.0f - 4.0f * f * w, splat(0.0f), splat(1.0f)); }

// Lanes past their last resolved octave add amp * 0 * (noise - 0.5) = +-0, which leaves the
// sum unchanged: the same value as the scalar loop's break.
inline vf fbm(vf x, vf y, float freq, int octaves, vf w, uint32_t seed) {
  vf sum = splat(0.0f);
  float amp = 0.5f;
  for (int o = 0; o < octaves; ++o) {
    const vf bw = band_weight(freq, w);
    if (!any(bw > 0.0f)) break;
    sum += amp * bw * (value_noise(x * freq, y * freq, seed + 977u * o) - 0.5f);
    freq *= 2.0f;
    amp *= 0.55f;
  }
  return sum;
}

inline vf box_integral(vf x, float p, float a, float b) {
  const vf k = vfloor(x / p);
  const vf r = x - k * p;
  return k * (b - a) + vclamp(r - a, splat(0.0f), splat(b - a));
}
inline vf filtered_box(vf x, vf w, float p, float a, float b) {
  const vi wide = w >= p, narrow = w < 1e-5f * p;
  vf v = (box_integral(x + 0.5f * w, p, a, b) - box_integral(x - 0.5f * w, p, a, b)) / w;
  if (any(narrow)) {
    const vf r = x - vfloor(x / p) * p;
    v = sel(narrow, sel((r >= a) & (r < b), splat(1.0f), splat(0.0f)), v);
  }
  return sel(wide, splat((b - a) / p), v);
}
inline vf filtered_span(vf x, vf w, float a, float b) {
  const vf lo = vmax(x - 0.5f * w, splat(a)), hi = vmin(x + 0.5f * w, splat(b));
  const vf v = vmax(splat(0.0f), hi - lo) / w;
  return sel(w < 1e-6f, sel((x >= a) & (x < b), splat(1.0f), splat(0.0f)), v);
}

vf pattern_factor_v(const PackedMaterial& m, vf s, vf t, vf w, uint32_t seed) {
  const float c = m.contrast;
  const float P = m.scale;
  switch (m.pattern) {
    case Pattern::kUniform:
    case Pattern::kImage:
      return splat(1.0f);
    case Pattern::kAsphalt:
      return 1.0f + c * (1.0f * fbm(s, t, 0.35f, 1, w, seed) + 1.6f * fbm(s, t, 6.0f, 2, w, seed + 1));
    case Pattern::kSidewalk: {
      const vf js = filtered_box(s, w, P, 0.0f, 0.06f * P), jt = filtered_box(t, w, P, 0.0f, 0.06f * P);
      const vf joint = js + jt - js * jt;
      const vf tone = to_unit(hash_2i(to_int(vfloor(s * m.inv_scale)), to_int(vfloor(t * m.inv_scale)), seed)) - 0.5f;
      const vf base = 1.0f + c * (tone * band_weight(m.inv_scale, w) + 1.4f * fbm(s, t, 8.0f, 2, w, seed));
      return base * (1.0f - 0.45f * joint);
    }
    case Pattern::kConcrete: {
      const vf js = filtered_box(s, w, P, 0.0f, 0.012f * P), jt = filtered_box(t, w, P, 0.0f, 0.012f * P);
      const vf seam = js + jt - js * jt;
      const vf base = 1.0f + c * (1.4f * fbm(s, t, 0.5f, 1, w, seed) + 1.0f * fbm(s, t, 10.0f, 2, w, seed + 3));
      return base * (1.0f - 0.5f * seam);
    }
    case Pattern::kBrick: {
      const float h = 0.3f * P;
      const vf row = vfloor(t / h);
      const vi odd = (to_int(row) & 1) != 0;
      const vf s2 = s + sel(odd, splat(0.5f * P), splat(0.0f));
      const vf mt = filtered_box(t, w, h, 0.0f, 0.16f * h), ms = filtered_box(s2, w, P, 0.0f, 0.05f * P);
      const vf mortar = mt + ms - mt * ms;
      const vf tone = to_unit(hash_2i(to_int(vfloor(s2 * m.inv_scale)), to_int(row), seed)) - 0.5f;
      const vf brick = 1.0f + c * (1.2f * tone * band_weight(1.0f / h, w) + 0.8f * fbm(s, t, 12.0f, 1, w, seed + 5));
      return brick * (1.0f - mortar) + 1.7f * mortar;
    }
    case Pattern::kPlaster:
      return 1.0f + c * (1.5f * fbm(s, t, 0.6f, 1, w, seed) + 1.0f * fbm(s, t, 14.0f, 2, w, seed + 2));
    case Pattern::kGlass:
      return 1.0f + c * fbm(s, t, 0.3f, 1, w, seed);
    case Pattern::kMetal:
      return 1.0f + c * (1.4f * fbm(s * 0.2f, t * 4.0f, 1.0f, 2, w * 4.0f, seed));
    case Pattern::kFoliage:
      return 1.0f + c * (1.2f * fbm(s, t, 0.8f, 1, w, seed) + 1.8f * fbm(s, t, 3.0f * m.inv_scale, 2, w, seed + 1));
    case Pattern::kGrass:
      return 1.0f + c * (1.0f * fbm(s, t, 0.5f, 1, w, seed) + 1.6f * fbm(s, t, 4.0f, 3, w, seed + 1));
    case Pattern::kBark:
      return 1.0f + c * 1.8f * fbm(s * 6.0f, t * 0.7f, 1.0f, 2, w * 6.0f, seed);
    case Pattern::kSign: {
      const vf bars = filtered_box(s, w, 0.35f, 0.06f, 0.24f) * filtered_box(t + 0.15f, w, 0.7f, 0.2f, 0.5f);
      const float bg = 0.6f + 0.8f * to_unit_s(hash_u32_s(seed ^ 0x5151u));
      return bg * (1.0f - bars) + (bg < 1.0f ? 1.8f : 0.3f) * bars;
    }
  }
  return splat(1.0f);
}

// Lane markings (marking_coverage in texture.cpp), every region evaluated only if a lane is in it.
vf marking_coverage_v(const ShadingScene& sc, vf x, vf y, vf w) {
  const float B = sc.grid_block, half = 0.5f * sc.grid_street_w;
  const vf dx = x - vround(x / B) * B, dy = y - vround(y / B) * B;
  const vi in_x = vabs(dx) < half, in_y = vabs(dy) < half;
  const vi on_street = in_x != in_y;
  if (!any(on_street)) return splat(0.0f);
  const vf lat = sel(in_y, dy, dx);
  const vf along = sel(in_y, x, y);
  const vf to_cross = sel(in_y, vabs(dx), vabs(dy));
  vf cov = splat(0.0f);
  const vi r1 = to_cross > half + 5.0f;
  const vi r2 = (to_cross > half + 1.0f) & (to_cross < half + 4.0f) & ~r1;
  const vi r3 = (to_cross > half + 4.3f) & (to_cross < half + 4.8f) & ~r1 & ~r2;
  if (any(r1 & on_street)) {
    vf c = 0.0f + filtered_span(lat, w, -0.075f, 0.075f) * filtered_box(along, w, 9.0f, 0.0f, 3.0f);
    c += filtered_span(lat, w, 3.4f, 3.55f) + filtered_span(lat, w, -3.55f, -3.4f);
    cov = sel(r1, c, cov);
  }
  if (any(r2 & on_street)) {
    const vf c = 0.0f + filtered_box(lat + 100.0f, w, 1.0f, 0.0f, 0.5f) * filtered_span(lat, w, -half + 0.6f, half - 0.6f);
    cov = sel(r2, c, cov);
  }
  if (any(r3 & on_street)) {
    const vf c = 0.0f + filtered_span(to_cross, w, half + 4.4f, half + 4.7f) * filtered_span(lat, w, -3.5f, 0.0f);
    cov = sel(r3, c, cov);
  }
  return sel(on_street, vmin(cov, splat(1.0f)), splat(0.0f));
}

// Mix::add of texture.cpp for the lanes with weight > 1e-3.
inline void mix_add(vi m, const PackedMaterial& mat, vf weight, vf factor, vf* vis, vf* nir) {
  *vis = sel(m, *vis + weight * vmin(splat(1.0f), mat.vis * factor), *vis);
  *nir = sel(m, *nir + weight * vmin(splat(1.0f), mat.nir * factor), *nir);
}

void shade_facade_v(const ShadingScene& sc, const PackedObject& o, vf s, vf t, vf w, vf* vis, vf* nir) {
  const Facade& F = sc.facades.data()[o.facade];
  const PackedMaterial& wall = sc.materials.data()[F.wall];
  const PackedMaterial& glass = sc.materials.data()[F.glass];
  const PackedMaterial& frame = sc.materials.data()[F.frame];
  vf c_glass = splat(0.0f), c_frame = splat(0.0f), c_door = splat(0.0f), c_sign = splat(0.0f);
  vf glass_tone = splat(1.0f);
  const float bay = F.bay_w;
  const vf bay_i = vfloor(s / bay);
  const vf sl = s - bay_i * bay;
  const vi ib = to_int(bay_i);
  const vi ground = t < F.ground_h;
  if (any(ground)) {
    const vf kind = to_unit(hash_2i(ib, splati(-7), o.seed));
    const vi shop = kind < F.shop_fraction;
    const vi door = ~shop & (kind < F.shop_fraction + 0.25f);
    vf g_glass = splat(0.0f), g_frame = splat(0.0f), g_door = splat(0.0f);
    if (any(shop & ground)) {
      const vf gs = filtered_span(sl, w, 0.25f, bay - 0.25f), gt = filtered_span(t, w, 0.5f, F.ground_h - 1.0f);
      const vf fs = filtered_span(sl, w, 0.15f, bay - 0.15f), ft = filtered_span(t, w, 0.4f, F.ground_h - 0.9f);
      const vf cg = gs * gt;
      g_glass = sel(shop, cg, g_glass);
      g_frame = sel(shop, fs * ft - cg, g_frame);
    }
    if (any(door & ground)) {
      const float c = 0.5f * bay;
      const vf ds = filtered_span(sl, w, c - 0.6f, c + 0.6f), dt = filtered_span(t, w, 0.0f, 2.3f);
      const vf fs = filtered_span(sl, w, c - 0.7f, c + 0.7f), ft = filtered_span(t, w, 0.0f, 2.4f);
      const vf cd = ds * dt;
      g_door = sel(door, cd, g_door);
      g_frame = sel(door, fs * ft - cd, g_frame);
    }
    vf g_sign = splat(0.0f);
    if (to_unit_s(hash_u32_s(o.seed ^ 0x51u)) < F.sign_fraction) {
      const vf band = filtered_span(t, w, F.ground_h - 0.85f, F.ground_h - 0.15f);
      g_sign = band * (1.0f - g_glass - g_frame - g_door);
    }
    c_glass = sel(ground, g_glass, c_glass);
    c_frame = sel(ground, g_frame, c_frame);
    c_door = sel(ground, g_door, c_door);
    c_sign = sel(ground, g_sign, c_sign);
  }
  if (any(~ground)) {
    const vf ft = t - F.ground_h;
    const vf fi = vfloor(ft / F.floor_h);
    const float c = 0.5f * bay, hw = 0.5f * F.win_w, fw = F.frame_w;
    const vf gs = filtered_box(s, w, bay, c - hw, c + hw);
    const vf gt = filtered_box(ft, w, F.floor_h, F.sill_h, F.sill_h + F.win_h);
    const vf os = filtered_box(s, w, bay, c - hw - fw, c + hw + fw);
    const vf ot = filtered_box(ft, w, F.floor_h, F.sill_h - fw, F.sill_h + F.win_h + fw);
    const vf mull = filtered_box(s, w, bay, c - 0.5f * fw, c + 0.5f * fw) * gt;
    const vf ug = vmax(splat(0.0f), gs * gt - mull);
    const vf uf = vmax(splat(0.0f), os * ot - ug);
    const vf tone = to_unit(hash_2i(ib, to_int(fi), o.seed ^ 0xabcu));
    const vf ut = 1.0f + band_weight(1.0f / bay, w) * (2.2f * tone - 0.8f);
    c_glass = sel(ground, c_glass, ug);
    c_frame = sel(ground, c_frame, uf);
    glass_tone = sel(ground, glass_tone, ut);
  }
  vf mv = splat(0.0f), mn = splat(0.0f);
  const vf c_wall = vmax(splat(0.0f), 1.0f - c_glass - c_frame - c_door - c_sign);
  vi m = c_wall > 1e-3f;
  if (any(m)) mix_add(m, wall, c_wall, pattern_factor_v(wall, s, t, w, o.seed) * o.tone, &mv, &mn);
  m = c_glass > 1e-3f;
  if (any(m)) mix_add(m, glass, c_glass, glass_tone * pattern_factor_v(glass, s, t, w, o.seed), &mv, &mn);
  m = c_frame > 1e-3f;
  if (any(m)) mix_add(m, frame, c_frame, splat(1.0f), &mv, &mn);
  m = c_door > 1e-3f;
  if (any(m)) {
    const PackedMaterial& door = sc.materials.data()[F.door];
    mix_add(m, door, c_door, pattern_factor_v(door, s, t, w, o.seed), &mv, &mn);
  }
  m = c_sign > 1e-3f;
  if (any(m)) {
    const PackedMaterial& sign = sc.materials.data()[F.sign];
    mix_add(m, sign, c_sign, pattern_factor_v(sign, s, t, w, o.seed), &mv, &mn);
  }
  *vis = mv;
  *nir = mn;
}

// Lanes k0 .. k0 + kW - 1 of a group (idx ascending; past its end the last lane repeats): one
// vector load or store when they are consecutive lanes of the batch, else lane by lane (built in
// registers, not through memory, to avoid store-forwarding stalls).
inline bool contiguous(const int* idx, int k0, int m) { return k0 + kW <= m && idx[k0 + kW - 1] - idx[k0] == kW - 1; }
template <int... K>
inline vf gather(const float* base, const int* idx, int k0, int m, std::integer_sequence<int, K...>) {
  return vf{base[idx[k0 + K < m ? k0 + K : m - 1]]...};
}
inline vf load(const float* base, const int* idx, int k0, int m) {
  if (contiguous(idx, k0, m)) {
    vf r;
    std::memcpy(&r, base + idx[k0], sizeof r);
    return r;
  }
  return gather(base, idx, k0, m, std::make_integer_sequence<int, kW>{});
}
inline void store(vf x, float* base, const int* idx, int k0, int m) {
  if (contiguous(idx, k0, m)) {
    std::memcpy(base + idx[k0], &x, sizeof x);
    return;
  }
  for (int k = 0; k < kW && k0 + k < m; ++k) base[idx[k0 + k]] = x[k];
}

}  // namespace

void shade_surfaces(const ShadingScene& sc, SurfaceBatch* b) {
  const PackedObject* objects = sc.objects.data();
  const PackedMaterial* materials = sc.materials.data();
  const int n = b->n;
  static_assert(SurfaceBatch::kMax % kW == 0);
  alignas(32) float s[SurfaceBatch::kMax], t[SurfaceBatch::kMax];
  uint32_t key[SurfaceBatch::kMax];
  std::memset(b->emit_vis, 0, n * sizeof(float));
  std::memset(b->emit_nir, 0, n * sizeof(float));
  std::memset(b->image, 0xff, n * sizeof(int));  // -1
  std::memset(b->img_s, 0, n * sizeof(float));
  std::memset(b->img_t, 0, n * sizeof(float));
  std::memset(b->img_w, 0, n * sizeof(float));
  // Surface coordinates as in shade_surface(); group key: object, and whether the facade applies.
  bool uniform = true;
  bool one_object = true;
  for (int i = 1; i < n; ++i) one_object &= b->object[i] == b->object[0];
  if (one_object) {
    // The common case (a packet on one surface): vectors over the lanes, the object's origin
    // broadcast. Lanes past n compute garbage that nothing reads.
    const PackedObject& o = objects[b->object[0]];
    uint32_t vertical_bits = 0;
    for (int k0 = 0; k0 < n; k0 += kW) {
      vf px, py, pz, nx, ny, nz;
      std::memcpy(&px, b->px + k0, sizeof px);
      std::memcpy(&py, b->py + k0, sizeof py);
      std::memcpy(&pz, b->pz + k0, sizeof pz);
      std::memcpy(&nx, b->nx + k0, sizeof nx);
      std::memcpy(&ny, b->ny + k0, sizeof ny);
      std::memcpy(&nz, b->nz + k0, sizeof nz);
      const vi vertical = vabs(nz) < 0.7f;
      const vf sx = px - o.ox, sy = py - o.oy, sz = pz - o.oz;
      const vf sv = sel(vertical & (vabs(nx) > vabs(ny)), sy, sx), tv = sel(vertical, sz, sy);
      std::memcpy(s + k0, &sv, sizeof sv);
      std::memcpy(t + k0, &tv, sizeof tv);
      vertical_bits |= static_cast<uint32_t>(movemask(vertical)) << k0;
    }
    vertical_bits &= n < 32 ? (1u << n) - 1 : ~0u;
    const uint32_t obj2 = b->object[0] * 2u;
    for (int i = 0; i < n; ++i) key[i] = obj2 + (o.facade >= 0 && (vertical_bits >> i & 1u) ? 1u : 0u);
    uniform = o.facade < 0 || vertical_bits == 0 || vertical_bits == (n < 32 ? (1u << n) - 1 : ~0u);
  } else {
    for (int i = 0; i < n; ++i) {
      const PackedObject& o = objects[b->object[i]];
      const float anx = __builtin_fabsf(b->nx[i]), any_ = __builtin_fabsf(b->ny[i]), anz = __builtin_fabsf(b->nz[i]);
      const bool vertical = anz < 0.7f;
      const float sx = b->px[i] - o.ox, sy = b->py[i] - o.oy, sz = b->pz[i] - o.oz;
      s[i] = vertical && anx > any_ ? sy : sx;
      t[i] = vertical ? sz : sy;
      key[i] = b->object[i] * 2u + (o.facade >= 0 && vertical ? 1u : 0u);
      uniform &= key[i] == key[0];
    }
  }
  bool done[SurfaceBatch::kMax] = {};
  int idx[SurfaceBatch::kMax];
  for (int i = 0; i < n; ++i) {
    if (done[i]) continue;
    int m = 0;
    if (uniform) {
      for (; m < n; ++m) idx[m] = m;
      i = n;
    } else {
      for (int j = i; j < n; ++j)
        if (!done[j] && key[j] == key[i]) {
          idx[m++] = j;
          done[j] = true;
        }
    }
    const int i0 = idx[0];
    const PackedObject& o = objects[b->object[i0]];
    const bool facade = key[i0] & 1u;
    const PackedMaterial& mat = materials[o.material];
    if (!facade && mat.pattern == Pattern::kImage) {
      for (int k = 0; k < m; ++k) {
        const int l = idx[k];
        SurfaceQuery q;
        q.px = b->px[l];
        q.py = b->py[l];
        q.pz = b->pz[l];
        q.nx = b->nx[l];
        q.ny = b->ny[l];
        q.nz = b->nz[l];
        q.u = b->u[l];
        q.v = b->v[l];
        q.footprint = b->footprint[l];
        q.object = b->object[l];
        const SurfaceSample r = shade_surface(sc, q);
        b->vis[l] = r.vis;
        b->nir[l] = r.nir;
        b->emit_vis[l] = r.emit_vis;
        b->emit_nir[l] = r.emit_nir;
        b->image[l] = r.image;
        b->img_s[l] = r.img_s;
        b->img_t[l] = r.img_t;
        b->img_w[l] = r.img_w;
      }
      continue;
    }
    const bool markings = !facade && mat.pattern == Pattern::kAsphalt && sc.grid_block > 0.0f;
    for (int k0 = 0; k0 < m; k0 += kW) {
      const vf vs = load(s, idx, k0, m), vt = load(t, idx, k0, m), vw = load(b->footprint, idx, k0, m);
      vf vis, nir;
      if (facade) {
        shade_facade_v(sc, o, vs, vt, vw, &vis, &nir);
      } else {
        const vf f = pattern_factor_v(mat, vs, vt, vw, o.seed) * o.tone;
        vis = vmin(splat(1.0f), mat.vis * f);
        nir = vmin(splat(1.0f), mat.nir * f);
        if (markings) {
          const vf cov = marking_coverage_v(sc, load(b->px, idx, k0, m), load(b->py, idx, k0, m), vw);
          const vi on = cov > 0.0f;
          vis = sel(on, vis + cov * (sc.marking_vis - vis), vis);
          nir = sel(on, nir + cov * (sc.marking_nir - nir), nir);
        }
        store(splat(mat.emit_vis), b->emit_vis, idx, k0, m);
        store(splat(mat.emit_nir), b->emit_nir, idx, k0, m);
      }
      store(vis, b->vis, idx, k0, m);
      store(nir, b->nir, idx, k0, m);
    }
  }
}

}  // namespace mcvo::scenes::MCVO_BATCH_NS
