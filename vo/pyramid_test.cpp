// The photometric model of the pyramid: inverse response and vignetting maps.
#include "vo/pyramid.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "core/rig.hpp"
#include "vo/photometric.hpp"

namespace mcvo::vo {
namespace {

Rig calibrated_rig(double vignetting, double gamma) {
  RigOptions o;
  o.preset = "stereo";
  o.width = 64, o.height = 48;
  Rig rig = make_rig(o);
  for (auto& c : rig.cameras) c.photometric = {vignetting, gamma};
  return rig;
}

// G^-1 undoes the sensor's response out = 255 (linear)^(1/gamma) up to the 8-bit rounding.
TEST(Photometric, InverseResponseUndoesTheGamma) {
  const Rig rig = calibrated_rig(0.0, 2.2);
  const PhotometricModel model(rig, 3);
  Image8 im(64, 48);
  for (int y = 0; y < 48; ++y)
    for (int x = 0; x < 64; ++x) {
      const double linear = (x + 64 * y) / (64.0 * 48.0);
      im.at(x, y) = static_cast<uint8_t>(std::lround(255.0 * std::pow(linear, 1.0 / 2.2)));
    }
  const cv::Mat lin = model.linearise(0, im);
  for (int y = 0; y < 48; y += 7)
    for (int x = 0; x < 64; x += 5) {
      const double linear = (x + 64 * y) / (64.0 * 48.0);
      // Rounding by half a code at slope d(linear)/d(code) = gamma * linear^(1 - 1/gamma) / 255.
      const double tol = 255.0 * 0.5 * 2.2 * std::pow(std::max(linear, 1e-3), 1.0 - 1.0 / 2.2) / 255.0 + 1e-4;
      EXPECT_NEAR(lin.at<float>(y, x), 255.0 * linear, tol) << x << " " << y;
    }
  EXPECT_EQ(model.vignetting(0), nullptr);  // no fall-off: no maps
}

// Level 0 holds V of each pixel's bearing; coarser levels are 2x2 means, like the images.
TEST(Photometric, VignettingMapsFollowTheBearingsAndThePyramid) {
  const Rig rig = calibrated_rig(1.0, 1.0);
  const PhotometricModel model(rig, 3);
  const auto maps = model.vignetting(1);
  ASSERT_NE(maps, nullptr);
  ASSERT_EQ(maps->size(), 3u);
  const Camera& cam = rig.cameras[1].camera;
  for (int y = 0; y < 48; y += 5)
    for (int x = 0; x < 64; x += 7) {
      Vec3 b;
      ASSERT_TRUE(cam.unproject(Vec2(x, y), &b));
      EXPECT_NEAR((*maps)[0].at<float>(y, x), vignetting_factor(1.0, b), 1e-6);
    }
  const cv::Mat& l0 = (*maps)[0];
  const cv::Mat& l1 = (*maps)[1];
  EXPECT_NEAR(l1.at<float>(3, 4), 0.25 * (l0.at<float>(6, 8) + l0.at<float>(6, 9) + l0.at<float>(7, 8) + l0.at<float>(7, 9)),
              1e-6);
  // The frame pyramid carries the maps; identity cameras (linear, no fall-off) keep raw values.
  MultiFrame f;
  for (int c = 0; c < 2; ++c) {
    CameraImage ci;
    ci.image = Image8(64, 48);
    std::fill(ci.image.data.begin(), ci.image.data.end(), uint8_t{100});
    f.cameras.push_back(ci);
  }
  const FramePyramids p = build_frame_pyramids(f, rig, 3, &model);
  ASSERT_NE(p.cams[1].vignetting_at(2), nullptr);
  EXPECT_EQ(p.cams[1].vignetting_at(3), nullptr);
  EXPECT_FLOAT_EQ(p.cams[1].image[0].at<float>(10, 10), 100.0f);
  // The pattern sampler reads the same map values as a plain bilinear sample.
  PatternVignetting pv;
  ASSERT_TRUE(sample_vignetting(&l0, 20.3, 30.6, &pv));
  float v;
  ASSERT_TRUE(sample_bilinear(l0, 20.3 + kPattern[1][0], 30.6 + kPattern[1][1], &v));
  EXPECT_DOUBLE_EQ(pv.v[1], v);
}

// The lamps' irradiance: inverse square and cosine law on the axis, zero behind the surface,
// and derivatives by P and n equal to central differences (in the cone's edge too).
TEST(Photometric, LampIrradianceAndItsDerivatives) {
  const std::vector<CameraLamp> one = {{Vec3::Zero(), Vec3::UnitZ(), 50.0, std::cos(0.3), std::cos(0.8)}};
  EXPECT_NEAR(lamp_irradiance(one, Vec3(0, 0, 5), Vec3(0, 0, -1)), 50.0 / 25.0, 1e-12);
  EXPECT_NEAR(lamp_irradiance(one, Vec3(0, 0, 5), Vec3(0, std::sin(0.5), -std::cos(0.5))), 2.0 * std::cos(0.5), 1e-12);
  EXPECT_EQ(lamp_irradiance(one, Vec3(0, 0, 5), Vec3(0, 0, 1)), 0.0);  // lit from behind
  EXPECT_EQ(lamp_irradiance(one, Vec3(5, 0, 1), Vec3(-1, 0, 0)), 0.0);  // outside the cone
  EXPECT_NEAR(lamp_irradiance(one, Vec3(0, 0, 5), Vec3::Zero()), 2.0, 1e-12);  // unknown normal: cosine 1
  const std::vector<CameraLamp> lamps = {{Vec3(0.1, 0.2, 0), Vec3(0.2, 0, 1).normalized(), 50.0, std::cos(0.3),
                                          std::cos(0.8)},
                                         {Vec3(-0.3, 0, 0.1), Vec3::UnitX(), 20.0, -1, -1}};
  for (const Vec3& P : {Vec3(1.5, 0.4, 4.0), Vec3(2.8, -0.5, 4.0), Vec3(-1.0, 1.0, 6.0)})
    for (const Vec3& n : {Vec3(-0.2, -0.1, -1).normalized(), Vec3(-0.7, 0.1, -0.7).normalized(), Vec3(Vec3::Zero())}) {
      Eigen::RowVector3d dP, dn;
      const double E = lamp_irradiance(lamps, P, n, &dP, &dn);
      ASSERT_GT(E, 0);
      for (int i = 0; i < 3; ++i) {
        const double h = 1e-6;
        const Vec3 e = Vec3::Unit(i) * h;
        EXPECT_NEAR((lamp_irradiance(lamps, P + e, n) - lamp_irradiance(lamps, P - e, n)) / (2 * h), dP(i),
                    1e-6 * std::max(1.0, std::abs(dP(i))))
            << P.transpose() << " | " << n.transpose() << " d/dP" << i;
        if (n.squaredNorm() > 0) {  // braces: EXPECT_NEAR expands to an if/else
          EXPECT_NEAR((lamp_irradiance(lamps, P, n + e) - lamp_irradiance(lamps, P, n - e)) / (2 * h), dn(i),
                      1e-6 * std::max(1.0, std::abs(dn(i))));
        }
      }
    }
}

}  // namespace
}  // namespace mcvo::vo
