#include "core/rig.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace mcvo {

std::string Rig::check() const {
  std::ostringstream s;
  if (cameras.empty()) return "the rig has no cameras (expected 1 to 16)";
  if (cameras.size() > 16) {
    s << "the rig has " << cameras.size() << " cameras (expected 1 to 16)";
    return s.str();
  }
  if (!(rate_hz > 0) || rate_hz > 1000) return "rate_hz must be in (0, 1000]";
  for (int i = 0; i < size(); ++i) {
    const RigCamera& c = cameras[i];
    std::string e = c.camera.check();
    if (e.empty()) e = check_rotation(c.T_body_cam.rotation(), 1e-6);
    if (e.empty() && !c.T_body_cam.translation().allFinite()) e = "T_body_cam translation is not finite";
    if (e.empty() && (c.stereo_partner < -1 || c.stereo_partner >= size() || c.stereo_partner == i))
      e = "stereo_partner " + std::to_string(c.stereo_partner) + " is not another camera of the rig";
    if (e.empty() && c.stereo_partner >= 0 && cameras[c.stereo_partner].stereo_partner != i)
      e = "stereo partners must name each other";
    if (e.empty() && !(c.photometric.vignetting >= 0 && c.photometric.vignetting <= 1))
      e = "photometric vignetting " + std::to_string(c.photometric.vignetting) + " is not in [0, 1]";
    if (e.empty() && !(c.photometric.gamma >= 0.2 && c.photometric.gamma <= 5))
      e = "photometric gamma " + std::to_string(c.photometric.gamma) + " is not in [0.2, 5]";
    if (!e.empty()) return "camera " + std::to_string(i) + " (" + c.name + "): " + e;
  }
  for (size_t k = 0; k < illuminators.size(); ++k) {
    const Illuminator& l = illuminators[k];
    std::string e;
    if (!l.position_body.allFinite()) e = "position is not finite";
    else if (!(std::abs(l.axis_body.norm() - 1.0) < 1e-6)) e = "axis is not a unit vector";
    else if (!(l.intensity_w_sr >= 0) || !std::isfinite(l.intensity_w_sr)) e = "intensity must be finite and >= 0";
    else if (!(l.cos_outer >= -1 && l.cos_inner <= 1 && (l.cos_outer <= -1 || l.cos_outer < l.cos_inner)))
      e = "expected -1 <= cos_outer < cos_inner <= 1 (or both -1 for a point lamp)";
    if (!e.empty()) return "illuminator " + std::to_string(k) + ": " + e;
  }
  return "";
}

Rig Rig::subset(const std::vector<int>& indices) const {
  Rig out;
  out.rate_hz = rate_hz;
  out.illuminators = illuminators;  // the lamps stay on the body whichever cameras are used
  for (int idx : indices) {
    if (idx < 0 || idx >= size())
      throw std::invalid_argument("camera index " + std::to_string(idx) + " not in the rig of " +
                                  std::to_string(size()));
    out.cameras.push_back(cameras[idx]);
  }
  for (size_t k = 0; k < out.cameras.size(); ++k) {
    const int partner = out.cameras[k].stereo_partner;
    int mapped = -1;
    for (size_t m = 0; m < indices.size(); ++m)
      if (indices[m] == partner) mapped = static_cast<int>(m);
    out.cameras[k].stereo_partner = mapped;
  }
  return out;
}

std::string RigOptions::check() const {
  std::ostringstream s;
  if (width < 8 || width > 8192) return "rig.width must be in [8, 8192]";
  if (height < 8 || height > 8192) return "rig.height must be in [8, 8192]";
  if (!(hfov_deg >= 10 && hfov_deg <= (model == "pinhole" ? 160.0 : 360.0)))
    return "rig.hfov_deg must be in [10, 160] for pinhole, [10, 360] for kannala-brandt";
  if (!(baseline_m > 0 && baseline_m <= 5)) return "rig.baseline_m must be in (0, 5]";
  if (!(mount_height_m >= 0 && mount_height_m <= 10)) return "rig.mount_height_m must be in [0, 10]";
  if (!(mount_radius_m >= 0 && mount_radius_m <= 5)) return "rig.mount_radius_m must be in [0, 5]";
  if (!(pitch_deg >= -45 && pitch_deg <= 45)) return "rig.pitch_deg must be in [-45, 45]";
  if (!(rate_hz > 0 && rate_hz <= 1000)) return "rig.rate_hz must be in (0, 1000]";
  if (model != "pinhole" && model != "kannala-brandt") return "rig.model must be pinhole or kannala-brandt";
  if (kb_coeffs.size() != 4) return "rig.kb_coeffs must have 4 entries (k1..k4)";
  if (preset == "stereo") return "";
  int n = 0;
  if (std::sscanf(preset.c_str(), "surround-%dx2", &n) == 1) {
    if (n < 1 || n > 5) return "rig.preset surround-Kx2 needs K in 1..5";
    return "";
  }
  if (std::sscanf(preset.c_str(), "ring-%d", &n) == 1) {
    if (n < 1 || n > 16) return "rig.preset ring-N needs N in 1..16";
    return "";
  }
  return "rig.preset must be stereo, surround-Kx2 (K = 1..5) or ring-N (N = 1..16)";
}

namespace {

// Camera axes (z forward, x right, y down) looking along body yaw `yaw` (rad, CCW from +x),
// pitched down by `pitch` (rad).
Mat3 R_body_cam_for(double yaw, double pitch) {
  // Forward-looking camera at yaw 0: cam z = body x, cam x = -body y, cam y = -body z.
  Mat3 R0;
  R0.col(0) = Vec3(0, -1, 0);
  R0.col(1) = Vec3(0, 0, -1);
  R0.col(2) = Vec3(1, 0, 0);
  const Mat3 Ryaw = Eigen::AngleAxisd(yaw, Vec3::UnitZ()).toRotationMatrix();
  // Pitch down about the camera's x axis (positive pitch tilts the optical axis down).
  const Mat3 Rpitch = Eigen::AngleAxisd(-pitch, Vec3::UnitX()).toRotationMatrix();
  return Ryaw * R0 * Rpitch;
}

Camera make_camera(const RigOptions& o) {
  const double hfov = o.hfov_deg * M_PI / 180.0;
  const double cx = (o.width - 1) / 2.0, cy = (o.height - 1) / 2.0;
  if (o.model == "pinhole") {
    const double f = (o.width / 2.0) / std::tan(hfov / 2.0);
    return Camera(Pinhole{f, f, cx, cy}, o.width, o.height);
  }
  KannalaBrandt kb;
  kb.k1 = o.kb_coeffs[0];
  kb.k2 = o.kb_coeffs[1];
  kb.k3 = o.kb_coeffs[2];
  kb.k4 = o.kb_coeffs[3];
  kb.max_theta = std::min(M_PI, hfov / 2.0 * 1.05);
  // Equidistant: the image half-width spans hfov/2.
  const double f = (o.width / 2.0) / kb.distort(hfov / 2.0);
  kb.fx = kb.fy = f;
  kb.cx = cx;
  kb.cy = cy;
  return Camera(kb, o.width, o.height);
}

}  // namespace

Rig make_rig(const RigOptions& o) {
  const std::string err = o.check();
  if (!err.empty()) throw std::invalid_argument(err);
  Rig rig;
  rig.rate_hz = o.rate_hz;
  const Camera cam = make_camera(o);
  const double pitch = o.pitch_deg * M_PI / 180.0;
  auto add = [&](double yaw, const Vec3& centre, int partner) {
    RigCamera rc;
    rc.name = "cam" + std::to_string(rig.cameras.size());
    rc.camera = cam;
    rc.T_body_cam = SE3(R_body_cam_for(yaw, pitch), centre);
    rc.stereo_partner = partner;
    rig.cameras.push_back(rc);
  };
  int n = 0;
  if (o.preset == "stereo" || std::sscanf(o.preset.c_str(), "surround-%dx2", &n) == 1) {
    if (o.preset == "stereo") n = 1;
    for (int k = 0; k < n; ++k) {
      const double yaw = 2 * M_PI * k / n;
      const Vec3 forward(std::cos(yaw), std::sin(yaw), 0), left(-std::sin(yaw), std::cos(yaw), 0);
      const Vec3 centre = o.mount_radius_m * forward + Vec3(0, 0, o.mount_height_m);
      const int first = static_cast<int>(rig.cameras.size());
      // Left camera first (cam 2k), right camera second (cam 2k+1), as in a stereo pair.
      add(yaw, centre + 0.5 * o.baseline_m * left, first + 1);
      add(yaw, centre - 0.5 * o.baseline_m * left, first);
    }
  } else if (std::sscanf(o.preset.c_str(), "ring-%d", &n) == 1) {
    for (int k = 0; k < n; ++k) {
      const double yaw = 2 * M_PI * k / n;
      const Vec3 forward(std::cos(yaw), std::sin(yaw), 0);
      add(yaw, o.mount_radius_m * forward + Vec3(0, 0, o.mount_height_m), -1);
    }
  }
  return rig;
}

}  // namespace mcvo
