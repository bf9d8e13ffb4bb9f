#pragma once
// Shared photometric primitives of the tracker and the window optimizer.
#include <array>
#include <cmath>

#include <opencv2/core.hpp>

namespace mcvo::vo {

// DSO's 8-pixel spread pattern around a point (dx, dy).
inline constexpr std::array<std::array<int, 2>, 8> kPattern = {{
    {0, -2}, {-1, -1}, {1, -1}, {-2, 0}, {0, 0}, {2, 0}, {-1, 1}, {0, 2}}};
inline constexpr int kPatternSize = 8;
inline constexpr int kPatternRadius = 2;

// Bilinear sample of a single-channel CV_32F image at (u, v) (pixel centres at integers),
// with the image gradient of the interpolant if du/dv are given. False if the 2x2 support
// leaves the image.
inline bool sample_bilinear(const cv::Mat& image, double u, double v, float* value,
                            float* du = nullptr, float* dv = nullptr) {
  const int x0 = static_cast<int>(std::floor(u));
  const int y0 = static_cast<int>(std::floor(v));
  if (x0 < 0 || y0 < 0 || x0 + 1 >= image.cols || y0 + 1 >= image.rows) return false;
  const float fx = static_cast<float>(u - x0), fy = static_cast<float>(v - y0);
  const float* r0 = image.ptr<float>(y0) + x0;
  const float* r1 = image.ptr<float>(y0 + 1) + x0;
  const float top = r0[0] + fx * (r0[1] - r0[0]);
  const float bottom = r1[0] + fx * (r1[1] - r1[0]);
  *value = top + fy * (bottom - top);
  if (du) *du = (1.f - fy) * (r0[1] - r0[0]) + fy * (r1[1] - r1[0]);
  if (dv) *dv = bottom - top;
  return true;
}

// Vignetting V at the pattern pixels around (u, v), from a per-level map (CV_32F; null: V = 1),
// with the gradient of the bilinear interpolant at each. False if the map cannot be sampled.
struct PatternVignetting {
  std::array<double, kPatternSize> v{}, d_v_du{}, d_v_dv{};
};
inline bool sample_vignetting(const cv::Mat* map, double u, double v, PatternVignetting* out) {
  if (!map) {
    out->v.fill(1.0);
    out->d_v_du.fill(0.0);
    out->d_v_dv.fill(0.0);
    return true;
  }
  for (int k = 0; k < kPatternSize; ++k) {
    float c, du, dv;
    if (!sample_bilinear(*map, u + kPattern[k][0], v + kPattern[k][1], &c, &du, &dv)) return false;
    out->v[k] = c;
    out->d_v_du[k] = du;
    out->d_v_dv[k] = dv;
  }
  return true;
}

}  // namespace mcvo::vo
