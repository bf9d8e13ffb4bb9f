#pragma once
// Files of a VO run: frames.csv (one row per input frame), trajectory.tum (tracked frames only;
// lost frames are omitted; segments concatenated, see frames.csv `segment`), overlays.
#include <string>
#include <vector>

#include "core/image.hpp"
#include "vo/system.hpp"

namespace mcvo::vo {

// Stages and qualities by core/tracking_contract.hpp; num_observations, inliers and
// photometric_rmse are `nan` on frames without a tracked pose (docs/harness.md).
std::string frames_csv(const std::vector<FrameStatus>& statuses, int num_cameras);

// The trajectory in a dataset's own camera convention, one pose per input frame, as the KITTI
// devkit reads poses.txt: T_w0_cam(k) = (T_world_body(f) T_body_cam)^-1 T_world_body(k) T_body_cam,
// with f the first frame that has a pose (world = that camera's frame, KITTI's "first left
// camera"). A frame without a pose (lost) repeats the last pose; frames before the first pose
// are the identity. Stamps are the frames' own.
Trajectory camera_trajectory_every_frame(const std::vector<FrameStatus>& statuses, const SE3& T_body_cam);

// Each camera's image with the reference keyframe's active points drawn where the tracker put
// them in this frame (at their own pixels on a keyframe), coloured by inverse depth (near red ..
// far blue), outliers as white crosses.
// Returns PNG bytes per camera.
std::vector<std::vector<unsigned char>> overlay_pngs(const VoSystem& vo, const MultiFrame& frame);

// Peak resident set size of this process in MiB.
double peak_rss_mib();

}  // namespace mcvo::vo
