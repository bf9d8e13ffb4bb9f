#include "core/rig_overlap.hpp"

#include <algorithm>
#include <stdexcept>

namespace mcvo {

std::string OverlapOptions::check() const {
  if (grid < 2 || grid > 1000) return "overlap.grid must be in [2, 1000]";
  if (!(min_distance_m > 0)) return "overlap.min_distance_m must be > 0";
  if (!(max_distance_m > min_distance_m)) return "overlap.max_distance_m must be > min_distance_m";
  if (distance_samples < 1 || distance_samples > 1000) return "overlap.distance_samples must be in [1, 1000]";
  if (!(margin_px >= 0)) return "overlap.margin_px must be >= 0";
  return {};
}

double view_overlap(const RigCamera& from, const RigCamera& to, const OverlapOptions& o) {
  if (const std::string e = o.check(); !e.empty()) throw std::invalid_argument(e);
  const SE3 T_to_from = to.T_body_cam.inverse() * from.T_body_cam;
  const Camera& a = from.camera;
  const double rho_near = 1.0 / o.min_distance_m, rho_far = 1.0 / o.max_distance_m;
  int total = 0, inside = 0;
  for (int gy = 0; gy < o.grid; ++gy)
    for (int gx = 0; gx < o.grid; ++gx) {
      // Cell centres, so that the lattice covers the image evenly.
      const Vec2 uv((gx + 0.5) * a.width() / o.grid - 0.5, (gy + 0.5) * a.height() / o.grid - 0.5);
      Vec3 f;
      if (!a.unproject(uv, &f)) continue;  // outside a fisheye's image circle
      for (int k = 0; k < o.distance_samples; ++k) {
        const double s = o.distance_samples == 1 ? 0.5 : double(k) / (o.distance_samples - 1);
        const double rho = rho_far + s * (rho_near - rho_far);
        Vec2 q;
        ++total;
        if (to.camera.project_to_image(T_to_from * (f / rho), &q, o.margin_px)) ++inside;
      }
    }
  return total ? double(inside) / total : 0.0;
}

std::vector<std::vector<StereoPartner>> stereo_partners(const Rig& rig, double min_overlap,
                                                        const OverlapOptions& o) {
  std::vector<std::vector<StereoPartner>> out(rig.size());
  for (int i = 0; i < rig.size(); ++i) {
    const int declared = rig.cameras[i].stereo_partner;
    if (declared >= 0) {
      out[i].push_back({declared, view_overlap(rig.cameras[i], rig.cameras[declared], o)});
      continue;
    }
    for (int j = 0; j < rig.size(); ++j) {
      if (j == i) continue;
      const double share = view_overlap(rig.cameras[i], rig.cameras[j], o);
      if (share >= min_overlap && share > 0) out[i].push_back({j, share});
    }
    std::stable_sort(out[i].begin(), out[i].end(),
                     [](const StereoPartner& x, const StereoPartner& y) { return x.overlap > y.overlap; });
  }
  return out;
}

}  // namespace mcvo
