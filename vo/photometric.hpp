#pragma once
// Shared photometric primitives of the tracker and the window optimizer.
#include <array>
#include <cmath>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "core/rig.hpp"
#include "core/se3.hpp"

namespace mcvo::vo {

// The next pyramid level of a CV_32F image: each pixel the mean of a 2x2 block (an odd last row or
// column is dropped). One definition for the VO's pyramids and the plane sweep's coarse levels.
inline cv::Mat half_resolution(const cv::Mat& im) {
  const int w = im.cols / 2, h = im.rows / 2;
  cv::Mat out(h, w, CV_32F);
  for (int y = 0; y < h; ++y) {
    const float* r0 = im.ptr<float>(2 * y);
    const float* r1 = im.ptr<float>(2 * y + 1);
    float* o = out.ptr<float>(y);
    for (int x = 0; x < w; ++x) o[x] = 0.25f * (r0[2 * x] + r0[2 * x + 1] + r1[2 * x] + r1[2 * x + 1]);
  }
  return out;
}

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

// The 8 pattern pixels around (u, v), each sampled as sample_bilinear does. The offsets are whole
// pixels, so all eight share one pair of bilinear weights and one bounds check (the pattern's
// support); gradients only if du is non-null. False if any support leaves the image.
struct PatternSamples {
  std::array<float, kPatternSize> v{}, du{}, dv{};
};
inline bool sample_pattern(const cv::Mat& image, double u, double v, PatternSamples* out, bool gradients) {
  const int x0 = static_cast<int>(std::floor(u));
  const int y0 = static_cast<int>(std::floor(v));
  if (x0 - kPatternRadius < 0 || y0 - kPatternRadius < 0 || x0 + kPatternRadius + 1 >= image.cols ||
      y0 + kPatternRadius + 1 >= image.rows)
    return false;
  const float fx = static_cast<float>(u - x0), fy = static_cast<float>(v - y0);
  for (int k = 0; k < kPatternSize; ++k) {
    const float* r0 = image.ptr<float>(y0 + kPattern[k][1]) + x0 + kPattern[k][0];
    const float* r1 = r0 + image.step1();
    const float dx0 = r0[1] - r0[0], dx1 = r1[1] - r1[0];
    const float top = r0[0] + fx * dx0;
    const float bottom = r1[0] + fx * dx1;
    out->v[k] = top + fy * (bottom - top);
    if (gradients) {
      out->du[k] = (1.f - fy) * dx0 + fy * dx1;
      out->dv[k] = bottom - top;
    }
  }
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
  PatternSamples s;
  if (!sample_pattern(*map, u, v, &s, true)) return false;
  for (int k = 0; k < kPatternSize; ++k) {
    out->v[k] = s.v[k];
    out->d_v_du[k] = s.du[k];
    out->d_v_dv[k] = s.dv[k];
  }
  return true;
}

// As sample_vignetting, from one bilinear sample at (u, v) extended to the pattern to first order:
// V(u + o) = V(u) + grad V(u) . o. Vignetting is smooth (a cos^4-like fall-off has |V''| ~ 4 / f^2
// per px^2, f the focal length in pixels), so over the pattern's 2 px the error stays below
// 12 / f^2 of V (1.2e-4 at f = 320 px: 0.03 grey levels), far under the image noise, at an
// eighth of the sampling cost.
inline bool sample_vignetting_linear(const cv::Mat* map, double u, double v, PatternVignetting* out) {
  if (!map) return sample_vignetting(nullptr, u, v, out);
  const int x0 = static_cast<int>(std::floor(u)), y0 = static_cast<int>(std::floor(v));
  if (x0 - kPatternRadius < 0 || y0 - kPatternRadius < 0 || x0 + kPatternRadius + 1 >= map->cols ||
      y0 + kPatternRadius + 1 >= map->rows)
    return false;  // where sample_vignetting fails too
  float c = 1.f, du = 0.f, dv = 0.f;
  if (!sample_bilinear(*map, u, v, &c, &du, &dv)) return false;  // cannot fail inside the check above
  for (int k = 0; k < kPatternSize; ++k) {
    out->v[k] = c + double(du) * kPattern[k][0] + double(dv) * kPattern[k][1];
    out->d_v_du[k] = du;
    out->d_v_dv[k] = dv;
  }
  return true;
}

// The rig's lamps seen from one camera (positions and axes in that camera's frame).
struct CameraLamp {
  Vec3 position = Vec3::Zero(), axis = Vec3::UnitZ();
  double intensity = 1.0, cos_inner = -1.0, cos_outer = -1.0;
};
inline std::vector<CameraLamp> lamps_in_camera(const std::vector<Illuminator>& lamps, const SE3& T_cam_body) {
  std::vector<CameraLamp> out;
  for (const Illuminator& l : lamps)
    out.push_back({T_cam_body * l.position_body, T_cam_body.rotation() * l.axis_body, l.intensity_w_sr, l.cos_inner,
                   l.cos_outer});
  return out;
}

// Irradiance of the rig's lamps at a surface point P with unit normal n (camera frame; the
// renderer's model without shadows): E = sum_k I_k cone_k(-a_k . u_k) max(0, n . u_k) / d_k^2,
// u_k = (L_k - P) / d_k. n = 0 (normal unknown) takes every cosine as 1. The radiance a camera
// sees is albedo / pi * E, so the ratio E_target / E_host carries a point's brightness from the
// host keyframe to the target frame. Derivatives by P and n if asked.
inline double lamp_irradiance(const std::vector<CameraLamp>& lamps, const Vec3& P, const Vec3& n,
                              Eigen::RowVector3d* d_E_d_P = nullptr, Eigen::RowVector3d* d_E_d_n = nullptr) {
  const bool known_normal = n.squaredNorm() > 0;
  double E = 0;
  if (d_E_d_P) d_E_d_P->setZero();
  if (d_E_d_n) d_E_d_n->setZero();
  for (const CameraLamp& l : lamps) {
    const Vec3 v = l.position - P;
    const double d2 = v.squaredNorm();
    if (!(d2 > 1e-12)) continue;
    const double d = std::sqrt(d2);
    const Vec3 u = v / d;
    const double m = known_normal ? n.dot(u) : 1.0;
    if (m <= 0) continue;  // the lamp is behind the surface
    double dc = 0;
    const double c = spot_cone_factor(-l.axis.dot(u), l.cos_inner, l.cos_outer, &dc);
    if (c <= 0 && dc == 0) continue;
    const double Ek = l.intensity * c * m / d2;
    E += Ek;
    if (d_E_d_P) {
      // du/dP = -(I - u u^T) / d; d(1/d^2)/dP = 2 u^T / d^3.
      const Mat3 d_u_d_P = -(Mat3::Identity() - u * u.transpose()) / d;
      Eigen::RowVector3d g = (l.intensity * m / d2 * dc) * (-l.axis.transpose() * d_u_d_P);
      if (known_normal) g += (l.intensity * c / d2) * (n.transpose() * d_u_d_P);
      g += (2.0 * Ek / d) * u.transpose();
      *d_E_d_P += g;
    }
    if (d_E_d_n && known_normal) *d_E_d_n += (l.intensity * c / d2) * u.transpose();
  }
  return E;
}

}  // namespace mcvo::vo
