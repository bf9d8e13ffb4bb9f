#pragma once
// A rig of N cameras (1..16) rigidly mounted on the body.
// Body frame: x forward, y left, z up; origin on the ground below the rig centre.
#include <algorithm>
#include <string>
#include <vector>

#include "core/camera.hpp"
#include "core/se3.hpp"

namespace mcvo {

// Photometric calibration of one camera (DSO's model): the 8-bit value of a pixel is
//   I = 255 * (g * V(x) * L)^(1/gamma)
// with L the scene radiance, g the exposure gain, V the vignetting. The defaults are "unknown /
// none": a linear response and no fall-off, as for real data without a calibration.
struct PhotometricCalibration {
  double vignetting = 0.0;  // share s of the natural cos^4 fall-off: V = (1 - s) + s cos^4(theta)
  double gamma = 1.0;       // response exponent (1 = linear)
  bool is_identity() const { return vignetting == 0.0 && gamma == 1.0; }
};

// V for a unit bearing (theta = angle to the optical axis); cos(theta) is floored at 0.05 so
// that fisheye rays beyond 90 degrees keep a finite correction. The renderer exposes with
// this V and the VO divides by it: one function for both.
inline double vignetting_factor(double share, const Vec3& unit_bearing) {
  const double c = std::max(unit_bearing.z(), 0.05);
  return (1.0 - share) + share * c * c * c * c;
}

// Spot profile of a lamp: 1 inside cos_inner, smoothstep down to 0 at cos_outer, 1 everywhere
// for a point lamp (cos_outer <= -1). d (optional) receives d factor / d cos_angle. One
// definition for the renderer (float) and the VO's illumination model (double).
template <typename T>
T spot_cone_factor(T cos_angle, T cos_inner, T cos_outer, T* d = nullptr) {
  if (d) *d = T(0);
  if (cos_outer <= T(-1) || cos_angle >= cos_inner) return T(1);
  if (cos_angle <= cos_outer) return T(0);
  const T w = T(1) / (cos_inner - cos_outer);
  const T x = (cos_angle - cos_outer) * w;
  if (d) *d = T(6) * x * (T(1) - x) * w;
  return x * x * (T(3) - T(2) * x);
}

// A lamp mounted on the body (active illumination, e.g. the NIR lamps): radiant intensity
// intensity_w_sr * spot_cone_factor(cos of the angle to its axis). Part of the rig's
// calibration like the cameras' extrinsics.
struct Illuminator {
  Vec3 position_body = Vec3::Zero();
  Vec3 axis_body = Vec3::UnitX();  // unit
  double intensity_w_sr = 1.0;
  double cos_inner = -1.0, cos_outer = -1.0;  // point lamp: both -1
};

struct RigCamera {
  std::string name;          // "cam0", ...
  Camera camera;
  SE3 T_body_cam;
  int stereo_partner = -1;   // index of the partner camera, -1 if none
  PhotometricCalibration photometric;
};

struct Rig {
  std::vector<RigCamera> cameras;
  std::vector<Illuminator> illuminators;  // lamps on the rig; empty when there are none (or unknown)
  double rate_hz = 20.0;

  int size() const { return static_cast<int>(cameras.size()); }
  // An empty string if the rig is usable, else what is wrong (names the camera).
  std::string check() const;
  // A rig of the chosen cameras, in the given order; stereo partners not chosen become -1.
  Rig subset(const std::vector<int>& indices) const;
};

// Rig presets (scenario key rig.*).
struct RigOptions {
  std::string preset = "surround-2x2";  // stereo | surround-Kx2 (K=1..5) | ring-N (N=1..16)
  std::string model = "pinhole";        // pinhole | kannala-brandt
  int width = 640;
  int height = 480;
  double hfov_deg = 90.0;               // horizontal field of view
  double baseline_m = 0.5;              // stereo baseline
  double mount_height_m = 1.6;          // height of the optical centres above the ground
  double mount_radius_m = 0.3;          // distance of each pair's centre from the rig axis
  double pitch_deg = 0.0;               // positive tilts cameras down
  double rate_hz = 20.0;
  std::vector<double> kb_coeffs = {0.0, 0.0, 0.0, 0.0};  // k1..k4 for kannala-brandt

  std::string check() const;
};

// Builds the rig for a preset; throws std::invalid_argument naming the field if options are bad.
Rig make_rig(const RigOptions& options);

}  // namespace mcvo
