#pragma once
// Points and keyframes. A point is hosted in one camera of one keyframe and stores its pixel u
// and inverse DISTANCE rho along the camera's unit bearing f = unproject(u): p_cam = f / rho,
// so fisheye bearings beyond 90 degrees work (VO-NOTES).
#include <array>
#include <vector>

#include "core/se3.hpp"
#include "vo/pyramid.hpp"

namespace mcvo::vo {

// Per-(frame, camera) affine brightness: image = e^a * radiance-ish + b (DSO convention).
struct AffineAB {
  double a = 0.0, b = 0.0;
};

struct MapPoint {
  int id = -1;
  Vec2 u = Vec2::Zero();      // level-0 pixel in the host camera
  Vec3 bearing = Vec3::UnitZ();
  double rho = 0.0;           // inverse distance (1/m); 0 = unknown
  Vec3 normal = Vec3::Zero(); // surface normal in the host camera (unit, towards the camera); 0 = unknown
  int selection_level = 0;
  bool active = false;        // has a depth and takes part in tracking
  bool outlier = false;       // marked by the last tracking (for overlays)
};

struct Keyframe {
  int id = -1;
  int64_t t_ns = 0;
  SE3 T_world_body;
  FramePyramids pyramids;
  std::vector<AffineAB> affine;                 // per camera, relative to the first keyframe
  std::vector<std::vector<MapPoint>> points;    // per camera

  int num_active(int cam) const {
    int n = 0;
    for (const auto& p : points[cam]) n += p.active ? 1 : 0;
    return n;
  }
};

}  // namespace mcvo::vo
