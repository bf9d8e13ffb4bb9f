#include "vo/photometric.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace mcvo::vo {
namespace {

cv::Mat textured(int w, int h) {
  cv::Mat m(h, w, CV_32F);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) m.at<float>(y, x) = 128.f + 60.f * std::sin(0.7f * x) * std::cos(0.45f * y + 0.3f * x);
  return m;
}

// cos^4 fall-off of a pinhole with focal length f (pixels), centred in the image.
cv::Mat vignetting(int w, int h, double f) {
  cv::Mat m(h, w, CV_32F);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const double r2 = ((x - 0.5 * w) * (x - 0.5 * w) + (y - 0.5 * h) * (y - 0.5 * h)) / (f * f);
      m.at<float>(y, x) = static_cast<float>(1.0 / ((1 + r2) * (1 + r2)));
    }
  return m;
}

TEST(SamplePattern, EqualsOneBilinearSamplePerPatternPixel) {
  const cv::Mat im = textured(64, 48);
  for (const auto& [u, v] : {std::pair{10.25, 20.75}, {2.0, 2.0}, {60.9, 44.99}, {31.5, 7.125}}) {
    PatternSamples s;
    ASSERT_TRUE(sample_pattern(im, u, v, &s, true)) << u << " " << v;
    for (int k = 0; k < kPatternSize; ++k) {
      float value, du, dv;
      ASSERT_TRUE(sample_bilinear(im, u + kPattern[k][0], v + kPattern[k][1], &value, &du, &dv));
      EXPECT_EQ(s.v[k], value) << k;
      EXPECT_EQ(s.du[k], du) << k;
      EXPECT_EQ(s.dv[k], dv) << k;
    }
  }
}

TEST(SamplePattern, RefusesWhereAnyPatternPixelLeavesTheImage) {
  const cv::Mat im = textured(64, 48);
  PatternSamples s;
  EXPECT_FALSE(sample_pattern(im, 1.9, 20, &s, false));   // x - 2 < 0
  EXPECT_FALSE(sample_pattern(im, 61.0, 20, &s, false));  // x + 2 + 1 = 64: outside
  EXPECT_FALSE(sample_pattern(im, 30, 1.5, &s, false));
  EXPECT_FALSE(sample_pattern(im, 30, 45.0, &s, false));
  EXPECT_TRUE(sample_pattern(im, 60.99, 44.99, &s, false));
}

TEST(SampleVignettingLinear, WithinTheSecondOrderBoundOfTheExactSamples) {
  // f = 320 px at 640x480: |V''| <= 4 / f^2 per px^2. Over |o| <= 2 px the first-order
  // extension errs by 1/2 |V''| |o|^2 <= 8 / f^2, and the bilinear cell's constant gradient
  // differs from V' at the point by up to 1/2 |V''| (half a pixel), times |o|: 4 / f^2 more.
  // Bound 12 / f^2 = 1.17e-4.
  const cv::Mat map = vignetting(640, 480, 320.0);
  double worst = 0;
  for (double v = 3; v < 476; v += 17.3)
    for (double u = 3; u < 636; u += 23.7) {
      PatternVignetting exact, linear;
      ASSERT_TRUE(sample_vignetting(&map, u, v, &exact));
      ASSERT_TRUE(sample_vignetting_linear(&map, u, v, &linear));
      for (int k = 0; k < kPatternSize; ++k) worst = std::max(worst, std::abs(linear.v[k] - exact.v[k]));
    }
  EXPECT_LT(worst, 12.0 / (320.0 * 320.0));
  EXPECT_GT(worst, 0.0);  // it is an approximation: the map is curved
}

TEST(SampleVignettingLinear, FailsWhereTheExactSamplingFails) {
  const cv::Mat map = vignetting(64, 48, 40.0);
  PatternVignetting out;
  for (const auto& [u, v] : {std::pair{1.5, 20.0}, {61.2, 20.0}, {30.0, 1.0}, {30.0, 45.5}, {30.0, 20.0}})
    EXPECT_EQ(sample_vignetting_linear(&map, u, v, &out), sample_vignetting(&map, u, v, &out)) << u << " " << v;
}

}  // namespace
}  // namespace mcvo::vo
