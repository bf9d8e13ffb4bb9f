#include "renderer/stream.hpp"

#include <gtest/gtest.h>

#include "core/test_support.hpp"

namespace mcvo::renderer {
namespace {

Scenario small(const std::vector<std::string>& extra = {}) {
  std::vector<std::string> o = {"rig.width=96", "rig.height=72", "duration_s=0.15", "scene.margin_blocks=1"};
  o.insert(o.end(), extra.begin(), extra.end());
  return load_scenario("", o);
}

TEST(RenderedStream, RendersEveryCameraWithExposureAndDepth) {
  RenderedStream stream(small({"dataset.write_depth=true"}));
  ASSERT_EQ(stream.num_frames(), static_cast<int>(stream.frame_times_ns().size()));
  ASSERT_GE(stream.num_frames(), 2);
  MultiFrame f;
  int n = 0;
  while (stream.next(&f)) {
    ASSERT_EQ(f.cameras.size(), static_cast<size_t>(stream.rig().size()));
    for (const CameraImage& c : f.cameras) {
      EXPECT_EQ(c.image.width, 96);
      EXPECT_GT(c.exposure_s, 0.0);
      ASSERT_TRUE(c.depth_m.has_value());
      const double m = mean_fraction(c.image);
      EXPECT_GT(m, 0.1);  // a day frame, auto-exposed
      EXPECT_LT(m, 0.8);
    }
    EXPECT_EQ(f.t_ns, stream.ground_truth()[n].t_ns);
    ++n;
  }
  EXPECT_EQ(n, stream.num_frames());
}

// The rig handed out carries the sensor's photometric calibration, so a VO (and a dataset
// written from the stream) can undo what the sensor did.
TEST(RenderedStream, RigCarriesTheSensorsPhotometricCalibration) {
  RenderedStream stream(small({"sensor.vignetting=0.6", "sensor.gamma=1.8"}));
  for (const RigCamera& c : stream.rig().cameras) {
    EXPECT_EQ(c.photometric.vignetting, 0.6);
    EXPECT_EQ(c.photometric.gamma, 1.8);
  }
  // The renderer's relative illumination is that calibration's V at every pixel.
  const RigCamera& c = stream.rig().cameras[1];
  const std::vector<float>& v = stream.renderer().vignette(1);
  for (int y = 0; y < 72; y += 11)
    for (int x = 0; x < 96; x += 13) {
      Vec3 b;
      ASSERT_TRUE(c.camera.unproject(Vec2(x, y), &b));
      EXPECT_FLOAT_EQ(v[static_cast<size_t>(y) * 96 + x], static_cast<float>(vignetting_factor(0.6, b)));
    }
}

TEST(RenderedStream, NightFramesRunIntoTheExposureLimits) {
  RenderedStream stream(small({"lighting=unlit"}));
  MultiFrame f;
  ASSERT_TRUE(stream.next(&f));
  const SensorOptions so;
  bool at_limit = false;
  for (const CameraImage& c : f.cameras) at_limit |= c.exposure_s >= so.ae_max_exposure_s - 1e-12;
  EXPECT_TRUE(at_limit);
}

TEST(RenderedStream, BadRendererKeysFailBeforeRendering) {
  test::expect_input_error([] { RenderedStream s(small({"render.bogus=1"})); }, {"render.bogus"});
  test::expect_input_error([] { RenderedStream s(small({"lights.nir.intensity_w_sr=-4"})); },
                           {"lights.nir.intensity_w_sr"});
  test::expect_input_error([] { RenderedStream s(small({"scene.objects=[{type: mesh, file: /nonexistent.obj}]"})); },
                           {"nonexistent.obj"});
}

TEST(RenderedStream, RejectsACameraInsideAWallAtTheStart) {
  // A box around the start of the trajectory.
  const Vec3 p0 = ScriptedTrajectory(small().trajectory).T_world_body(0).translation();
  const std::string box = "scene.objects=[{type: box, min: [" + std::to_string(p0.x() - 5) + ", " +
                          std::to_string(p0.y() - 5) + ", 0], max: [" + std::to_string(p0.x() + 5) + ", " +
                          std::to_string(p0.y() + 5) + ", 5], material: brick}]";
  test::expect_input_error([&] { RenderedStream s(small({box})); }, {"rig", "inside"});
}

TEST(RenderedStream, RejectsACameraThatEntersAWallLaterNamingTheTime) {
  // A box on the path ahead, clear of the start: the drive runs into it after t = 0.
  const Scenario sc = small({"duration_s=2"});
  const ScriptedTrajectory traj(sc.trajectory);
  const Vec3 p0 = traj.T_world_body(0).translation(), p1 = traj.T_world_body(s_to_ns(1.5)).translation();
  const double half = 0.3 * (p1 - p0).norm();
  ASSERT_GT(half, 0.5);
  const std::string box = "scene.objects=[{type: box, min: [" + std::to_string(p1.x() - half) + ", " +
                          std::to_string(p1.y() - half) + ", 0], max: [" + std::to_string(p1.x() + half) + ", " +
                          std::to_string(p1.y() + half) + ", 5], material: brick}]";
  test::expect_input_error([&] { RenderedStream s(small({"duration_s=2", box})); },
                           {"trajectory", "at t = ", "inside a solid"});
}

}  // namespace
}  // namespace mcvo::renderer
