#pragma once
// Depth of newly sampled keyframe points from the stereo partner of the same multi-frame
// (static stereo) by the mapper's plane_sweep (vo/mapping). `groundtruth` reads
// CameraImage::depth_m (tests only).
#include <vector>

#include "core/image.hpp"
#include "core/rig.hpp"
#include "vo/options.hpp"
#include "vo/pyramid.hpp"

namespace mcvo::vo {

// Inverse distance per pixel (0 where no depth was found).
std::vector<double> stereo_depths(const CameraPyramid& host, const Camera& host_camera,
                                  const CameraPyramid& partner, const Camera& partner_camera,
                                  const SE3& T_partner_host, const std::vector<Vec2>& pixels,
                                  const DepthOptions& options);

// Temporal stereo: the same sweep against an older keyframe's image (the same camera or another)
// with the tracked relative pose as the baseline, plus a parallax bound. Near the epipole (the
// focus of expansion when driving forward) a pixel of error moves rho without bound, so a depth
// is kept only where inverse_depth_parallax_px >= options.temporal_min_parallax_px.
std::vector<double> temporal_stereo_depths(const CameraPyramid& host, const Camera& host_camera,
                                           const CameraPyramid& older, const Camera& older_camera,
                                           const SE3& T_older_host, const std::vector<Vec2>& pixels,
                                           const DepthOptions& options);

// rho |du/drho| (pixels) of the point at host bearing f and inverse distance rho seen from the
// other camera: how far its projection moves per unit of relative change of rho (u(rho) =
// project(R f + rho t), since projection ignores scale). 0 where it does not project.
double inverse_depth_parallax_px(const Vec3& bearing, double rho, const SE3& T_other_host, const Camera& other);

// The same for camera `cam` of a multi-frame against its declared rig partner (all zero without
// one): rig_stereo_depths with that partner alone, for tests and `mcvo bench stereo`.
std::vector<double> partner_stereo_depths(const FramePyramids& frame, const Rig& rig, int cam,
                                          const std::vector<Vec2>& pixels, const DepthOptions& options);

// Ground-truth inverse distance from a z-depth image, 0 where invalid or where the depth jumps
// within the pattern's 5x5 support (more than 5 % per pixel step).
std::vector<double> groundtruth_depths(const ImageF& depth_m, const Camera& camera,
                                       const std::vector<Vec2>& pixels);
// Ground-truth surface normals (camera frame, unit, facing the camera) from the same z-depth
// image: the cross product of the back-projected central differences 2 pixels either side;
// zero where any of them has no valid depth.
std::vector<Vec3> groundtruth_normals(const ImageF& depth_m, const Camera& camera, const std::vector<Vec2>& pixels);

}  // namespace mcvo::vo
