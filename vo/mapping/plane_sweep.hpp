#pragma once
// Plane-sweep stereo between a host camera and a partner camera: depth initialisation of new
// points. Planes are spheres of constant inverse distance rho along the host pixel's unit bearing
// (fronto-parallel in the bearing sense, valid for fisheye beyond 90 degrees). Each hypothesis is
// scored by ZNCC (gain and offset invariant) of a square host patch against the partner image,
// warped by the local affine map of the plane induced homography (one projection per plane: its
// Jacobian times the rotated bearing derivatives gives the warp's axes).
//
// Coarse to fine: every plane is scored on pyramid level `coarse_level` (2x2 means, every
// 2^level-th plane of the full-resolution set, so the step along the epipolar curve stays
// max_step_px in that level's pixels); the best `coarse_peaks` peaks (distinct basins) are then
// re-scored at full resolution on every plane around them, and the winner is refined between its
// neighbours. Uniqueness compares the winner with the best other re-scored peak, as the
// single-level sweep compared it with the best score outside the winner's basin.
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "core/camera.hpp"
#include "core/se3.hpp"

namespace mcvo::vo {

struct PlaneSweepOptions {
  double rho_min = 0.005;       // inverse distance range (1/m)
  double rho_max = 2.0;
  int num_planes = 128;         // hypotheses of the coarse sweep (at least)
  double max_step_px = 1.5;     // uniform spacing: more planes until a step moves <= this along
                                // the epipolar curve (0: exactly num_planes)
  int max_planes = 512;         // cap of the adaptive plane count
  int coarse_stride = 2;        // coarse sweep scores every stride-th patch pixel
  std::string spacing = "uniform";  // uniform | geometric (in rho)
  int refine_steps = 8;         // sub-steps between the best plane's neighbours, then a parabola
  int patch_radius = 3;         // square (2r+1)^2 ZNCC patch
  double min_zncc = 0.85;       // best score needed
  double uniqueness_ratio = 0.5;  // (1 - best) <= ratio * (1 - second-best peak elsewhere)
  double min_patch_std = 2.0;   // host patch standard deviation below this: textureless
  bool left_right_check = true; // reverse sweep from the partner must land back
  double left_right_px = 1.0;   // within this distance (pixels)
  int coarse_level = 1;         // pyramid level of the coarse sweep (0: all planes at full size)
  int coarse_peaks = 3;         // coarse peaks re-scored at full resolution
  int num_threads = 2;          // candidates in parallel (1: serial); the output does not change
  std::string check() const;    // empty if usable, else the field and bound
};

enum class SweepStatus {
  kAccepted = 0,
  kOutsideImage,      // unproject failed or the patch leaves the host image
  kTextureless,       // host patch std below min_patch_std
  kNoValidPlane,      // no hypothesis projects into the partner image
  kLowScore,          // best ZNCC below min_zncc
  kNotUnique,         // second-best peak too close to the best
  kAtRangeBoundary,   // best at rho_min or rho_max (depth outside the range)
  kLeftRightMismatch  // reverse sweep disagrees
};
const char* to_string(SweepStatus status);

struct PlaneSweepResult {
  SweepStatus status = SweepStatus::kOutsideImage;
  double rho = 0.0;          // inverse distance along the host pixel's unit bearing (1/m)
  double score = -1.0;       // best ZNCC
  double second_score = -1.0;  // best ZNCC of another peak (-1 if none)
  Vec2 partner_uv{0, 0};     // the match in the partner image
  bool accepted() const { return status == SweepStatus::kAccepted; }
};

// host_image and partner_image are single-channel CV_32F. T_partner_host maps host camera
// coordinates into partner camera coordinates. One result per host pixel, in order, the same for
// any num_threads. host_levels / partner_levels: the images' pyramids (level l = level l-1 halved
// by 2x2 means, as vo/pyramid builds them) when the caller has them; the levels missing there are
// made here.
std::vector<PlaneSweepResult> plane_sweep(const cv::Mat& host_image, const Camera& host_camera,
                                          const cv::Mat& partner_image,
                                          const Camera& partner_camera,
                                          const SE3& T_partner_host,
                                          const std::vector<Vec2>& host_pixels,
                                          const PlaneSweepOptions& options,
                                          const std::vector<cv::Mat>* host_levels = nullptr,
                                          const std::vector<cv::Mat>* partner_levels = nullptr);

}  // namespace mcvo::vo
