#include "vo/depth_init.hpp"

#include <algorithm>
#include <cmath>

#include "vo/photometric.hpp"
#include "vo/mapping/plane_sweep.hpp"
#include "vo/rig_stereo.hpp"

namespace mcvo::vo {

std::vector<double> stereo_depths(const CameraPyramid& host, const Camera& hc, const CameraPyramid& partner,
                                  const Camera& pc, const SE3& T_ph, const std::vector<Vec2>& pixels,
                                  const DepthOptions& o) {
  PlaneSweepOptions po;
  po.rho_min = o.rho_min;
  po.rho_max = o.rho_max;
  po.min_zncc = o.min_zncc;
  po.uniqueness_ratio = o.uniqueness_ratio;
  po.num_threads = o.num_threads;
  // The pyramids' own levels feed the coarse sweep.
  const auto res =
      plane_sweep(host.image[0], hc, partner.image[0], pc, T_ph, pixels, po, &host.image, &partner.image);
  std::vector<double> out(pixels.size(), 0.0);
  for (size_t i = 0; i < res.size() && i < out.size(); ++i)
    if (res[i].accepted()) out[i] = res[i].rho;
  return out;
}

double inverse_depth_parallax_px(const Vec3& f, double rho, const SE3& T_oh, const Camera& other) {
  // Central difference over +-1 % of rho: the projection is smooth there and the ratio is exact
  // to second order.
  constexpr double kEps = 0.01;
  const Vec3 Rf = T_oh.rotation() * f;
  Vec2 lo, hi;
  if (!other.project(Vec3(Rf + rho * (1 - kEps) * T_oh.translation()), &lo) ||
      !other.project(Vec3(Rf + rho * (1 + kEps) * T_oh.translation()), &hi))
    return 0.0;
  return (hi - lo).norm() / (2 * kEps);
}

std::vector<double> temporal_stereo_depths(const CameraPyramid& host, const Camera& hc, const CameraPyramid& older,
                                           const Camera& oc, const SE3& T_oh, const std::vector<Vec2>& pixels,
                                           const DepthOptions& o) {
  std::vector<double> rho = stereo_depths(host, hc, older, oc, T_oh, pixels, o);
  for (size_t i = 0; i < rho.size(); ++i) {
    Vec3 f;
    if (rho[i] > 0 && (!hc.unproject(pixels[i], &f) ||
                       inverse_depth_parallax_px(f, rho[i], T_oh, oc) < o.temporal_min_parallax_px))
      rho[i] = 0.0;
  }
  return rho;
}

std::vector<double> partner_stereo_depths(const FramePyramids& frame, const Rig& rig, int cam,
                                          const std::vector<Vec2>& pixels, const DepthOptions& options) {
  const int j = rig.cameras[cam].stereo_partner;
  const std::vector<StereoPartner> partner =
      j < 0 ? std::vector<StereoPartner>{} : std::vector<StereoPartner>{{j, 0.0}};
  return rig_stereo_depths(frame, rig, cam, partner, pixels, options);
}

std::vector<double> groundtruth_depths(const ImageF& depth, const Camera& cam, const std::vector<Vec2>& pixels) {
  std::vector<double> out(pixels.size(), 0.0);
  for (size_t i = 0; i < pixels.size(); ++i) {
    const int x = static_cast<int>(std::lround(pixels[i].x())), y = static_cast<int>(std::lround(pixels[i].y()));
    if (x < 0 || y < 0 || x >= depth.width || y >= depth.height) continue;
    const double z = depth.at(x, y);
    Vec3 f;
    if (!(z > 0) || !std::isfinite(z) || !cam.unproject(pixels[i], &f) || !(f.z() > 1e-9)) continue;
    // At a depth discontinuity the pattern mixes two surfaces: no single depth is true there.
    bool smooth = true;
    for (int dy = -2; dy <= 2 && smooth; ++dy)
      for (int dx = -2; dx <= 2 && smooth; ++dx) {
        const int xx = std::clamp(x + dx, 0, depth.width - 1), yy = std::clamp(y + dy, 0, depth.height - 1);
        const double zn = depth.at(xx, yy);
        smooth = zn > 0 && std::abs(zn - z) <= 0.05 * z * (std::abs(dx) + std::abs(dy));
      }
    if (!smooth) continue;
    // z-depth along the optical axis -> distance along the bearing: d = z / f_z.
    out[i] = f.z() / z;
  }
  return out;
}

std::vector<Vec3> groundtruth_normals(const ImageF& depth, const Camera& cam, const std::vector<Vec2>& pixels) {
  std::vector<Vec3> out(pixels.size(), Vec3::Zero());
  // The surface point seen at pixel (x, y): z-depth times the bearing scaled to z = 1.
  const auto point = [&](int x, int y, Vec3* p) {
    if (x < 0 || y < 0 || x >= depth.width || y >= depth.height) return false;
    const double z = depth.at(x, y);
    Vec3 f;
    if (!(z > 0) || !std::isfinite(z) || !cam.unproject(Vec2(x, y), &f) || !(f.z() > 1e-9)) return false;
    *p = f * (z / f.z());
    return true;
  };
  for (size_t i = 0; i < pixels.size(); ++i) {
    const int x = static_cast<int>(std::lround(pixels[i].x())), y = static_cast<int>(std::lround(pixels[i].y()));
    Vec3 c, l, r, u, d;
    if (!point(x, y, &c) || !point(x - 2, y, &l) || !point(x + 2, y, &r) || !point(x, y - 2, &u) ||
        !point(x, y + 2, &d))
      continue;
    Vec3 n = (r - l).cross(d - u);
    if (!(n.norm() > 1e-12)) continue;
    n.normalize();
    if (n.dot(c) > 0) n = -n;
    out[i] = n;
  }
  return out;
}

}  // namespace mcvo::vo
