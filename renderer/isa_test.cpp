// The ISA matrix: the same frames under every Embree ISA this CPU runs (forcing a lower one
// works everywhere, so an AVX-512 machine also checks the code paths of AVX2 and SSE machines),
// and our own shading dispatch bit-identical across its levels.
#include "renderer/isa.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>

#include "core/error.hpp"
#include "renderer/renderer.hpp"
#include "renderer/settings.hpp"
#include "scenes/city.hpp"
#include "scenes/texture.hpp"

namespace mcvo::renderer {
namespace {

// The environment overrides would collapse the matrix: each test runs in its own process
// (one ctest name per test), so clearing them here touches no other test.
void clear_isa_environment() {
  unsetenv("MCVO_EMBREE_ISA");
  unsetenv("MCVO_SHADING_ISA");
}

TEST(Isa, AutoResolvesToTheCpusBest) {
  const IsaChoice c = resolve_isa(RenderOptions{}, nullptr, nullptr);
  EXPECT_EQ(c.embree, cpu_best_isa());
  EXPECT_EQ(c.embree_source, "cpu");
  EXPECT_EQ(c.embree_config(), "");
  EXPECT_EQ(c.shading_level, scenes::shade_surfaces_level());
}

TEST(Isa, EnvironmentWinsOverTheSetting) {
  RenderOptions o;
  o.embree_isa = "sse4.2";
  o.shading_isa = "sse2";
  IsaChoice c = resolve_isa(o, nullptr, nullptr);
  EXPECT_EQ(c.embree, "sse4.2");
  EXPECT_EQ(c.embree_config(), "isa=sse4.2");
  EXPECT_EQ(c.embree_source, "render.embree_isa");
  EXPECT_EQ(c.shading, "sse2");
  c = resolve_isa(o, "sse2", "sse2");
  EXPECT_EQ(c.embree, "sse2");
  EXPECT_EQ(c.embree_source, "MCVO_EMBREE_ISA");
  EXPECT_EQ(c.shading_source, "MCVO_SHADING_ISA");
}

TEST(Isa, UnknownNamesAreInputErrorsNamingTheirSource) {
  try {
    resolve_isa(RenderOptions{}, "avx1024", nullptr);
    FAIL() << "accepted avx1024";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), "MCVO_EMBREE_ISA");
    EXPECT_NE(std::string(e.what()).find("avx1024"), std::string::npos) << e.what();
  }
  RenderOptions o;
  o.shading_isa = "neon";
  try {
    resolve_isa(o, nullptr, nullptr, "s.yaml");
    FAIL() << "accepted neon";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), "s.yaml");
    EXPECT_EQ(e.key(), "render.shading_isa");
  }
}

TEST(Isa, AnIsaAboveTheCpuIsRefused) {
  if (cpu_supports_isa("avx512")) GTEST_SKIP() << "this CPU runs every ISA the renderer knows";
  EXPECT_THROW(resolve_isa(RenderOptions{}, "avx512", nullptr), InputError);
}

TEST(Isa, SettingsReadAndRejectTheKeys) {
  YAML::Node n = YAML::Load("render: {embree_isa: avx2, shading_isa: sse2}");
  const RenderSettings s = read_render_settings(n, "s.yaml", "");
  EXPECT_EQ(s.render.embree_isa, "avx2");
  EXPECT_EQ(s.render.shading_isa, "sse2");
  EXPECT_THROW(read_render_settings(YAML::Load("render: {embree_isa: avx3}"), "s.yaml", ""), InputError);
}

// A street seen level from 1.6 m: sky above the roofs leaves lanes of many packets without a
// hit (the masked lanes of the shadow packets that crashed Embree on AVX2 machines).
struct Street {
  scenes::SceneDesc city;
  Rig rig;
  std::vector<SE3> poses;
};

Street street() {
  Street s;
  scenes::CityOptions co;
  co.margin_blocks = 0;
  scenes::Bounds region;
  region.extend(Vec3(0, 0, 0));
  region.extend(Vec3(80, 10, 0));
  scenes::generate_city(co, region, &s.city);
  Mat3 R;
  R.col(0) = Vec3(0, -1, 0);
  R.col(1) = Vec3(0, 0, -1);
  R.col(2) = Vec3(1, 0, 0);
  RigCamera c;
  c.name = "cam0";
  c.camera = Camera(Pinhole{120, 120, 95.5, 71.5}, 192, 144);
  c.T_body_cam = SE3(R, Vec3(0, 0, 1.6));
  s.rig.cameras.push_back(c);
  s.poses = {SE3(Quat::Identity(), Vec3(10, 0, 0)), SE3(Quat::Identity(), Vec3(10.2, 0, 0))};
  return s;
}

struct Frame {
  ImageF radiance, depth;
};

Frame render(const Street& s, Lighting lighting, RenderSettings rs, bool blur) {
  Renderer r(s.city, s.rig, lighting, rs);
  Frame f;
  if (blur) r.render(0, s.poses, s.poses[0], &f.radiance, &f.depth);
  else r.render(0, {s.poses[0]}, s.poses[0], &f.radiance, &f.depth);
  return f;
}

// Every Embree ISA the CPU runs renders the three lightings (1 spp, and 2 spp with motion blur)
// without a fault, and within a bound of the CPU's best: the kernels may order the triangle
// tests differently, which moves hit distances in the last bits and, rarely, picks the other of
// two triangles at a shared edge. Measured on an AVX-512 AMD EPYC, 192x144, against avx512: avx2
// gives the same radiance, sse2 / sse4.2 / avx (Embree's 4-wide BVH) differ by more than 0.1 %
// of the mean in at most 0.043 % of the pixels (12), and depths by at most 1.05e-6 relative.
// The bounds are about twice that.
TEST(Isa, EveryEmbreeIsaRendersTheSameFramesWithinABound) {
  clear_isa_environment();
  const Street s = street();
  for (Lighting lighting : {Lighting::kDay, Lighting::kNir, Lighting::kUnlit})
    for (bool blur : {false, true}) {
      RenderSettings rs;
      rs.render.spp = blur ? 2 : 1;
      const Frame ref = render(s, lighting, rs, blur);
      double mean_ref = 0;
      for (float v : ref.radiance.data) mean_ref += v;
      mean_ref /= ref.radiance.data.size();
      for (const std::string& isa : embree_isa_names()) {
        if (isa == "auto" || !cpu_supports_isa(isa)) continue;
        rs.render.embree_isa = isa;
        const Frame f = render(s, lighting, rs, blur);
        ASSERT_EQ(f.radiance.data.size(), ref.radiance.data.size());
        size_t differ = 0;
        double max_rel_depth = 0;
        for (size_t i = 0; i < ref.radiance.data.size(); ++i) {
          if (std::abs(f.radiance.data[i] - ref.radiance.data[i]) > 1e-3 * mean_ref) ++differ;
          const float a = f.depth.data[i], b = ref.depth.data[i];
          if (a > 0 && b > 0) max_rel_depth = std::max(max_rel_depth, std::abs(a - b) / static_cast<double>(b));
          else EXPECT_EQ(a > 0, b > 0) << isa << " pixel " << i;
        }
        const double share = static_cast<double>(differ) / ref.radiance.data.size();
        std::printf("embree %-6s %-5s %s: pixels differing > 0.1 %% of the mean %.4f %%, max relative depth difference %.2e\n",
                    isa.c_str(), lighting_name(lighting), blur ? "2spp+blur" : "1spp", 100 * share, max_rel_depth);
        EXPECT_LE(share, 0.001) << isa << " " << lighting_name(lighting);
        EXPECT_LE(max_rel_depth, 2e-6) << isa << " " << lighting_name(lighting);
      }
    }
}

// Our shading dispatch (sse2, avx2, avx512 builds of one kernel) gives the same bytes.
TEST(Isa, ShadingDispatchGivesTheSameBytesAtEveryLevel) {
  clear_isa_environment();
  const Street s = street();
  for (Lighting lighting : {Lighting::kDay, Lighting::kNir, Lighting::kUnlit}) {
    RenderSettings rs;
    rs.render.spp = 2;
    const Frame ref = render(s, lighting, rs, true);
    for (int level = 0; level <= scenes::shade_surfaces_level(); ++level) {
      rs.render.shading_isa = shading_isa_names()[level + 1];
      const Frame f = render(s, lighting, rs, true);
      EXPECT_TRUE(f.radiance.data == ref.radiance.data) << rs.render.shading_isa << " " << lighting_name(lighting);
      EXPECT_TRUE(f.depth.data == ref.depth.data) << rs.render.shading_isa;
    }
  }
}

}  // namespace
}  // namespace mcvo::renderer
