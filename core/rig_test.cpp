#include "core/rig.hpp"

#include <gtest/gtest.h>

namespace mcvo {
namespace {

TEST(Rig, StereoPresetIsAForwardPairWithTheBaseline) {
  RigOptions o;
  o.preset = "stereo";
  o.baseline_m = 0.54;
  const Rig rig = make_rig(o);
  ASSERT_EQ(rig.size(), 2);
  EXPECT_EQ(rig.check(), "");
  EXPECT_EQ(rig.cameras[0].stereo_partner, 1);
  EXPECT_EQ(rig.cameras[1].stereo_partner, 0);
  const Vec3 d = rig.cameras[0].T_body_cam.translation() - rig.cameras[1].T_body_cam.translation();
  EXPECT_NEAR(d.norm(), 0.54, 1e-12);
  // The left camera (cam0) sits at +y (body left); both look along body +x.
  EXPECT_GT(d.y(), 0.5);
  const Vec3 optical_axis_body = rig.cameras[0].T_body_cam.rotation() * Vec3::UnitZ();
  EXPECT_LT((optical_axis_body - Vec3::UnitX()).norm(), 1e-12);
  // Image x (right) maps to body -y, image y (down) to body -z.
  EXPECT_LT((rig.cameras[0].T_body_cam.rotation() * Vec3::UnitX() - (-Vec3::UnitY())).norm(), 1e-12);
  EXPECT_NEAR(rig.cameras[0].T_body_cam.translation().z(), o.mount_height_m, 1e-12);
}

TEST(Rig, SurroundPresetSpreadsPairsInYaw) {
  for (int k = 1; k <= 5; ++k) {
    RigOptions o;
    o.preset = "surround-" + std::to_string(k) + "x2";
    const Rig rig = make_rig(o);
    ASSERT_EQ(rig.size(), 2 * k);
    EXPECT_EQ(rig.check(), "");
    for (int p = 0; p < k; ++p) {
      const Vec3 axis = rig.cameras[2 * p].T_body_cam.rotation() * Vec3::UnitZ();
      const double yaw = std::atan2(axis.y(), axis.x());
      double expected = 2 * M_PI * p / k;
      if (expected > M_PI) expected -= 2 * M_PI;
      EXPECT_NEAR(yaw, expected, 1e-9);
      EXPECT_EQ(rig.cameras[2 * p].stereo_partner, 2 * p + 1);
    }
  }
}

TEST(Rig, RingPresetAndPitch) {
  RigOptions o;
  o.preset = "ring-6";
  o.pitch_deg = 10;
  const Rig rig = make_rig(o);
  ASSERT_EQ(rig.size(), 6);
  for (const auto& c : rig.cameras) EXPECT_EQ(c.stereo_partner, -1);
  const Vec3 axis = rig.cameras[0].T_body_cam.rotation() * Vec3::UnitZ();
  EXPECT_NEAR(std::asin(-axis.z()), 10 * M_PI / 180, 1e-12);  // tilted down by 10 degrees
}

TEST(Rig, FieldOfViewSetsTheFocalLength) {
  RigOptions o;
  o.hfov_deg = 90;
  o.width = 640;
  const Rig rig = make_rig(o);
  EXPECT_NEAR(rig.cameras[0].camera.intrinsics()[0], 320.0, 1e-9);
  o.model = "kannala-brandt";
  o.hfov_deg = 180;
  const Rig fish = make_rig(o);
  Vec2 uv;
  // A ray 89 degrees off axis lands just inside the image edge.
  ASSERT_TRUE(fish.cameras[0].camera.project(Vec3(std::sin(1.553), 0, std::cos(1.553)), &uv));
  EXPECT_LT(uv.x(), 640);
  EXPECT_GT(uv.x(), 620);
}

TEST(Rig, BadOptionsAndRigsAreRefused) {
  RigOptions o;
  o.preset = "surround-6x2";
  EXPECT_NE(o.check(), "");
  EXPECT_THROW(make_rig(o), std::invalid_argument);
  o.preset = "ring-0";
  EXPECT_NE(o.check(), "");
  o.preset = "hexapod";
  EXPECT_NE(o.check().find("rig.preset"), std::string::npos);
  Rig empty;
  EXPECT_NE(empty.check().find("no cameras"), std::string::npos);
  Rig r = make_rig(RigOptions{});
  r.cameras[0].stereo_partner = 3;
  EXPECT_NE(r.check().find("partner"), std::string::npos);
  r = make_rig(RigOptions{});
  r.cameras[2].photometric.vignetting = 1.2;
  EXPECT_NE(r.check().find("camera 2 (cam2): photometric vignetting"), std::string::npos) << r.check();
  r.cameras[2].photometric = {0.5, 0.1};
  EXPECT_NE(r.check().find("photometric gamma"), std::string::npos) << r.check();
}

// The natural fall-off: 1 on the axis, cos^4 at an angle, the share blends towards 1.
TEST(Rig, VignettingFactorIsCos4OfTheBearing) {
  EXPECT_DOUBLE_EQ(vignetting_factor(1.0, Vec3::UnitZ()), 1.0);
  const Vec3 b(std::sin(0.6), 0, std::cos(0.6));
  EXPECT_NEAR(vignetting_factor(1.0, b), std::pow(std::cos(0.6), 4), 1e-15);
  EXPECT_NEAR(vignetting_factor(0.5, b), 0.5 + 0.5 * std::pow(std::cos(0.6), 4), 1e-15);
  EXPECT_DOUBLE_EQ(vignetting_factor(0.0, b), 1.0);
  EXPECT_NEAR(vignetting_factor(1.0, Vec3(1, 0, -0.2).normalized()), std::pow(0.05, 4), 1e-18);  // floored
}

TEST(Rig, SubsetRemapsPartners) {
  RigOptions o;
  o.preset = "surround-2x2";
  const Rig rig = make_rig(o);
  const Rig back = rig.subset({2, 3});
  ASSERT_EQ(back.size(), 2);
  EXPECT_EQ(back.cameras[0].stereo_partner, 1);
  const Rig lone = rig.subset({0, 2});
  EXPECT_EQ(lone.cameras[0].stereo_partner, -1);
  EXPECT_EQ(lone.check(), "");
  EXPECT_THROW(rig.subset({7}), std::invalid_argument);
}

}  // namespace
}  // namespace mcvo
