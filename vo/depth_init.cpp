#include "vo/depth_init.hpp"

#include <algorithm>
#include <cmath>

#include "vo/photometric.hpp"
#ifdef MCVO_VO_HAVE_PLANE_SWEEP
#include "vo/mapping/plane_sweep.hpp"
#endif

namespace mcvo::vo {
namespace {

double zncc(const std::array<float, 8>& a, const std::array<float, 8>& b) {
  double ma = 0, mb = 0;
  for (int k = 0; k < 8; ++k) {
    ma += a[k];
    mb += b[k];
  }
  ma /= 8;
  mb /= 8;
  double sab = 0, saa = 0, sbb = 0;
  for (int k = 0; k < 8; ++k) {
    const double da = a[k] - ma, db = b[k] - mb;
    sab += da * db;
    saa += da * da;
    sbb += db * db;
  }
  if (saa < 1e-6 || sbb < 1e-6) return -1;
  return sab / std::sqrt(saa * sbb);
}

bool sample_pattern(const cv::Mat& im, const Vec2& u, std::array<float, 8>* out) {
  for (int k = 0; k < kPatternSize; ++k)
    if (!sample_bilinear(im, u.x() + kPattern[k][0], u.y() + kPattern[k][1], &(*out)[k])) return false;
  return true;
}

}  // namespace

bool have_plane_sweep() {
#ifdef MCVO_VO_HAVE_PLANE_SWEEP
  return true;
#else
  return false;
#endif
}

std::vector<double> epipolar_search(const cv::Mat& host, const Camera& hc, const cv::Mat& partner,
                                    const Camera& pc, const SE3& T_ph, const std::vector<Vec2>& pixels,
                                    const DepthOptions& o) {
  std::vector<double> out(pixels.size(), 0.0);
  const Mat3 R = T_ph.rotation();
  const Vec3 t = T_ph.translation();
  std::vector<double> score;
  std::vector<double> rhos;
  for (size_t i = 0; i < pixels.size(); ++i) {
    Vec3 f;
    std::array<float, 8> hp{}, tp{};
    if (!hc.unproject(pixels[i], &f) || !sample_pattern(host, pixels[i], &hp)) continue;
    // Step in rho so that the projection moves about half a pixel per step.
    Vec2 a, b;
    const Vec3 Xa = R * f + t * o.rho_min, Xb = R * f + t * o.rho_max;
    double len = 64;
    if (pc.project(Xa, &a) && pc.project(Xb, &b)) len = std::min(2000.0, (a - b).norm());
    const int n = std::clamp(static_cast<int>(std::ceil(2.0 * len)), 8, 1024);
    score.assign(n, -2.0);
    rhos.resize(n);
    for (int s = 0; s < n; ++s) {
      const double rho = o.rho_min + (o.rho_max - o.rho_min) * s / (n - 1);
      rhos[s] = rho;
      Vec2 q;
      if (!pc.project_to_image(R * f + t * rho, &q, 3.0)) continue;
      if (!sample_pattern(partner, q, &tp)) continue;
      score[s] = zncc(hp, tp);
    }
    const int best = static_cast<int>(std::max_element(score.begin(), score.end()) - score.begin());
    if (score[best] < o.min_zncc || best == 0 || best == n - 1) continue;
    // Second best: the best score more than ~2 pixels (4 steps) away from the best.
    double second = -2.0;
    for (int s = 0; s < n; ++s)
      if (std::abs(s - best) > 4) second = std::max(second, score[s]);
    if (score[best] - second < o.min_margin) continue;
    // Parabola through the neighbours.
    const double l = score[best - 1], c = score[best], r = score[best + 1];
    double off = 0;
    const double den = l - 2 * c + r;
    if (l > -2 && r > -2 && den < -1e-12) off = std::clamp(0.5 * (l - r) / den, -0.5, 0.5);
    const double step = (o.rho_max - o.rho_min) / (n - 1);
    out[i] = rhos[best] + off * step;
  }
  return out;
}

std::vector<double> stereo_depths(const CameraPyramid& host, const Camera& hc, const CameraPyramid& partner,
                                  const Camera& pc, const SE3& T_ph, const std::vector<Vec2>& pixels,
                                  const DepthOptions& o) {
#ifdef MCVO_VO_HAVE_PLANE_SWEEP
  PlaneSweepOptions po;
  po.rho_min = o.rho_min;
  po.rho_max = o.rho_max;
  po.min_zncc = o.min_zncc;
  const auto res = plane_sweep(host.image[0], hc, partner.image[0], pc, T_ph, pixels, po);
  std::vector<double> out(pixels.size(), 0.0);
  for (size_t i = 0; i < res.size() && i < out.size(); ++i)
    if (res[i].accepted()) out[i] = res[i].rho;
  return out;
#else
  return epipolar_search(host.image[0], hc, partner.image[0], pc, T_ph, pixels, o);
#endif
}

std::vector<double> partner_stereo_depths(const FramePyramids& frame, const Rig& rig, int cam,
                                          const std::vector<Vec2>& pixels, const DepthOptions& options) {
  const int j = rig.cameras[cam].stereo_partner;
  if (j < 0) return std::vector<double>(pixels.size(), 0.0);
  const SE3 T_partner_host = rig.cameras[j].T_body_cam.inverse() * rig.cameras[cam].T_body_cam;
  return stereo_depths(frame.cams[cam], rig.cameras[cam].camera, frame.cams[j], rig.cameras[j].camera, T_partner_host,
                       pixels, options);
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
