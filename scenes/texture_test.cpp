#include "scenes/texture.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "scenes/city.hpp"

namespace mcvo::scenes {
namespace {

struct Stats {
  double mean = 0, var = 0;
};
Stats stats_of(const PackedMaterial& m, float w, int n = 20000) {
  double s = 0, s2 = 0;
  for (int i = 0; i < n; ++i) {
    const float x = 37.0f * hash_unit(1, i), y = 29.0f * hash_unit(2, i);
    const double f = pattern_factor(m, x, y, w, 7);
    s += f;
    s2 += f * f;
  }
  Stats r;
  r.mean = s / n;
  r.var = s2 / n - r.mean * r.mean;
  return r;
}

TEST(Texture, ValueNoiseIsBoundedAndDeterministic) {
  for (int i = 0; i < 1000; ++i) {
    const float x = 100.0f * hash_unit(3, i), y = 100.0f * hash_unit(4, i);
    const float v = value_noise(x, y, 5);
    EXPECT_GE(v, 0.0f);
    EXPECT_LE(v, 1.0f);
    EXPECT_EQ(v, value_noise(x, y, 5));
  }
}

TEST(Texture, FilteredBoxIsTheBoxAverage) {
  // Coverage of [0.2, 0.5) in period 1 filtered over a width of 0.1 at 0.2: half covered.
  EXPECT_NEAR(filtered_box(0.2f, 0.1f, 1.0f, 0.2f, 0.5f), 0.5f, 1e-5f);
  EXPECT_NEAR(filtered_box(7.35f, 0.1f, 1.0f, 0.2f, 0.5f), 1.0f, 1e-4f);
  EXPECT_NEAR(filtered_box(3.3f, 5.0f, 1.0f, 0.2f, 0.5f), 0.3f, 1e-6f);
  // Box-filtering preserves the mean whatever the width.
  for (float w : {0.01f, 0.3f, 0.77f}) {
    double s = 0;
    const int n = 10000;
    for (int i = 0; i < n; ++i) s += filtered_box(10.0f * i / n, w, 1.0f, 0.2f, 0.5f);
    EXPECT_NEAR(s / n, 0.3, 5e-3) << w;
  }
}

// Band-limiting: patterns keep their mean as the footprint grows, and their variance shrinks
// (no aliasing: a distant surface converges to its mean albedo).
TEST(Texture, PatternsKeepTheirMeanAndLoseVarianceWithDistance) {
  SceneDesc s;
  add_standard_materials(&s);
  const ShadingScene sc = pack_scene(s);
  for (const char* name : {"asphalt", "sidewalk", "concrete", "brick", "plaster", "foliage", "grass"}) {
    const PackedMaterial& m = sc.materials[s.find_material(name)];
    const Stats near = stats_of(m, 0.001f), far = stats_of(m, 20.0f);
    EXPECT_GT(near.var, 1e-4) << name;
    EXPECT_LT(far.var, 0.05 * near.var + 1e-9) << name;
    EXPECT_NEAR(far.mean, near.mean, 0.03 * near.mean) << name;
  }
}

TEST(Texture, AsphaltShowsTheCentreLineOnStreetsOnly) {
  SceneDesc s;
  add_standard_materials(&s);
  s.grid_block_m = 80;
  s.grid_street_w_m = 12;
  Object o;
  o.material = s.find_material("asphalt");
  s.add_object(o);
  const ShadingScene sc = pack_scene(s);
  SurfaceQuery q{};
  q.nz = 1;
  q.footprint = 0.001f;
  // On the dash of the centre line of the street along x (y = 0), mid-block.
  q.px = 37.5f;  // 37.5 mod 9 = 1.5: inside a 3 m dash
  q.py = 0.0f;
  EXPECT_NEAR(shade_surface(sc, q).vis, sc.marking_vis, 2e-3);  // float box integral over a 1 mm footprint
  q.py = 1.5f;
  EXPECT_LT(shade_surface(sc, q).vis, 0.2f);
  // Inside the intersection: no markings.
  q.px = 0.0f;
  q.py = 0.0f;
  EXPECT_LT(shade_surface(sc, q).vis, 0.2f);
}

uint32_t bits(float x) {
  uint32_t b;
  std::memcpy(&b, &x, sizeof b);
  return b;
}

// The SIMD batch shading is the scalar shading, bit for bit: random points on the city's
// triangles (facades, roofs, cars, trees, ...) and on its streets (markings), footprints from
// 0 to 5 m, batches of 1..16 lanes mixing objects, and batches of one object; every build
// (SSE2, and AVX2 / AVX-512 where the CPU has them).
TEST(Texture, BatchMatchesScalarShading) {
  SceneDesc scene;
  add_standard_materials(&scene);
  Bounds region;
  region.extend(Vec3(0, 0, 0));
  region.extend(Vec3(160, 160, 0));
  CityOptions co;
  co.margin_blocks = 1;
  generate_city(co, region, &scene);
  const ShadingScene sc = pack_scene(scene);
  ASSERT_GT(scene.grid_block_m, 0.0);
  const int asphalt = scene.find_material("asphalt");
  uint32_t ground = 0;
  for (uint32_t i = 0; i < scene.objects.size(); ++i)
    if (scene.objects[i].material == asphalt) ground = i;
  uint32_t ctr = 0;
  auto uni = [&] { return hash_unit(99, ctr++); };
  auto random_query = [&](int kind, uint32_t tri_hint) {
    SurfaceQuery q;
    const float wr = uni();
    q.footprint = wr < 0.05f ? 0.0f : std::exp(std::log(1e-4f) + wr * (std::log(5.0f) - std::log(1e-4f)));
    if (kind == 0) {
      // On the street grid: asphalt with markings, crossings, stop lines.
      q.px = -40.0f + 240.0f * uni();
      q.py = 80.0f * std::floor(3.0f * uni()) + 14.0f * (uni() - 0.5f);
      if (uni() < 0.5f) std::swap(q.px, q.py);
      q.pz = 0.0f;
      q.nx = q.ny = 0.0f;
      q.nz = 1.0f;
      q.object = ground;
      return q;
    }
    const uint32_t tri = tri_hint % scene.triangles.size();
    const auto& T = scene.triangles[tri];
    const Vec3f& a = scene.vertices[T[0]];
    const Vec3f& b = scene.vertices[T[1]];
    const Vec3f& c = scene.vertices[T[2]];
    float u = uni(), v = uni();
    if (u + v > 1) u = 1 - u, v = 1 - v;
    const Vec3f p = a + u * (b - a) + v * (c - a);
    Vec3f n = (b - a).cross(c - a);
    n.normalize();
    if (uni() < 0.5f) n = -n;
    q.px = p.x();
    q.py = p.y();
    q.pz = p.z();
    q.nx = n.x();
    q.ny = n.y();
    q.nz = n.z();
    q.object = scene.triangle_object[tri];
    return q;
  };
  int checked = 0;
  for (int trial = 0; trial < 6000; ++trial) {
    SurfaceBatch batch;
    batch.n = 1 + static_cast<int>(16 * uni()) % 16;
    const int mode = trial % 3;  // 0: streets, 1: one triangle per batch, 2: any triangles
    const uint32_t tri0 = hash_u32(trial);
    SurfaceQuery qs[SurfaceBatch::kMax];
    for (int l = 0; l < batch.n; ++l) {
      qs[l] = random_query(mode == 0 ? 0 : 1, mode == 1 ? tri0 : hash_u32(trial * 131 + l));
      batch.px[l] = qs[l].px;
      batch.py[l] = qs[l].py;
      batch.pz[l] = qs[l].pz;
      batch.nx[l] = qs[l].nx;
      batch.ny[l] = qs[l].ny;
      batch.nz[l] = qs[l].nz;
      batch.u[l] = qs[l].u;
      batch.v[l] = qs[l].v;
      batch.footprint[l] = qs[l].footprint;
      batch.object[l] = qs[l].object;
    }
    SurfaceBatch wide = batch, widest = batch;
    shade_surfaces_variant(sc, &batch, 0);
    shade_surfaces_variant(sc, &wide, 1);
    shade_surfaces_variant(sc, &widest, 2);
    for (int l = 0; l < batch.n; ++l) {
      const SurfaceSample r = shade_surface(sc, qs[l]);
      for (const SurfaceBatch* w : {&wide, &widest}) {
        ASSERT_EQ(bits(w->vis[l]), bits(r.vis)) << trial << " lane " << l << " object " << qs[l].object;
        ASSERT_EQ(bits(w->nir[l]), bits(r.nir)) << trial << " lane " << l;
        ASSERT_EQ(bits(w->emit_vis[l]), bits(r.emit_vis)) << trial << " lane " << l;
      }
      ASSERT_EQ(bits(batch.vis[l]), bits(r.vis)) << trial << " lane " << l << " object " << qs[l].object;
      ASSERT_EQ(bits(batch.nir[l]), bits(r.nir)) << trial << " lane " << l;
      ASSERT_EQ(bits(batch.emit_vis[l]), bits(r.emit_vis)) << trial << " lane " << l;
      ASSERT_EQ(bits(batch.emit_nir[l]), bits(r.emit_nir)) << trial << " lane " << l;
      ASSERT_EQ(batch.image[l], r.image);
      ++checked;
    }
  }
  EXPECT_GT(checked, 40000);
}

}  // namespace
}  // namespace mcvo::scenes
