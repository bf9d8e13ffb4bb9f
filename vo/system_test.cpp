#include "vo/system.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <memory>

#include "vo/synthetic.hpp"

namespace mcvo::vo {
namespace {

Rig small_rig(const std::string& preset = "surround-2x2") {
  RigOptions o;
  o.preset = preset;
  o.width = 320;
  o.height = 240;
  return make_rig(o);
}

double rel_err_t(const SE3& a0, const SE3& a1, const SE3& b0, const SE3& b1) {
  return ((a0.inverse() * a1).inverse() * (b0.inverse() * b1)).translation().norm();
}
double rel_err_r_deg(const SE3& a0, const SE3& a1, const SE3& b0, const SE3& b1) {
  return ((a0.inverse() * a1).inverse() * (b0.inverse() * b1)).rotation_angle() * 180 / M_PI;
}

// A drive at 10 m/s, 20 Hz with a gentle turn: every frame tracked, frame-to-frame motion
// recovered to centimetres, keyframes made, nothing lost.
TEST(VoSystem, TracksSyntheticDriveWithStereoDepth) {
  const Rig rig = small_rig();
  VoOptions o;
  o.mapper.enabled = false;  // the tracker with stereo-initialised depths alone
  VoSystem vo(rig, o);
  SyntheticStream stream(rig, make_box_scene(4), 16, 10.0, 10.0);
  MultiFrame f;
  std::vector<SE3> truth;
  int i = 0;
  while (stream.next(&f)) {
    truth.push_back(stream.pose(i++));
    vo.process(f);
  }
  vo.finish();
  const auto& st = vo.statuses();
  ASSERT_EQ(st.size(), truth.size());
  EXPECT_EQ(vo.num_resets(), 0);
  EXPECT_EQ(vo.num_segments(), 1);
  EXPECT_GE(vo.num_keyframes(), 2);
  std::vector<double> et, er;
  for (size_t k = 0; k < st.size(); ++k) {
    EXPECT_TRUE(st[k].has_pose) << "frame " << k << ": " << st[k].failure;
    if (k == 0 || !st[k].has_pose || !st[k - 1].has_pose) continue;
    et.push_back(rel_err_t(truth[k - 1], truth[k], st[k - 1].T_world_body, st[k].T_world_body));
    er.push_back(rel_err_r_deg(truth[k - 1], truth[k], st[k - 1].T_world_body, st[k].T_world_body));
  }
  ASSERT_FALSE(et.empty());
  std::sort(et.begin(), et.end());
  std::sort(er.begin(), er.end());
  EXPECT_LT(et[et.size() / 2], 0.02);
  EXPECT_LT(er[er.size() / 2], 0.1);
  // Over the whole drive the end point is within a few percent of the distance travelled.
  const double dist = (truth.front().inverse() * truth.back()).translation().norm();
  const double end_err = rel_err_t(truth.front(), truth.back(), st.front().T_world_body, st.back().T_world_body);
  EXPECT_LT(end_err, 0.03 * dist);
}

// Black frames are lost (no pose), the system re-initialises at the next good frame with the
// reset counted and a new segment, and the trajectory omits the lost frames.
// Every frame of the stream through the VO, frames 3 and 4 rendered black (the sensor covered).
std::vector<FrameStatus> drive_with_frames_3_and_4_black(VoSystem* vo, SyntheticStream* stream,
                                                         const SyntheticScene& scene, const Rig& rig) {
  std::vector<FrameStatus> st;
  MultiFrame f;
  for (int k = 0; stream->next(&f); ++k) {
    if (k == 3 || k == 4) {
      SyntheticRenderOptions ro;
      ro.black = true;
      f = render_synthetic_frame(scene, rig, stream->pose(k), f.t_ns, ro);
    }
    st.push_back(vo->process(f));
  }
  return st;
}

TEST(VoSystem, BlackFramesAreLostThenReinitialised) {
  const Rig rig = small_rig("stereo");
  VoOptions o;
  o.mapper.enabled = false;
  VoSystem vo(rig, o);
  const SyntheticScene scene = make_box_scene(9);
  SyntheticStream stream(rig, scene, 8, 5.0);
  const std::vector<FrameStatus> st = drive_with_frames_3_and_4_black(&vo, &stream, scene, rig);
  ASSERT_EQ(st.size(), 8u);
  for (int k = 0; k < 8; ++k) {
    const FrameStatus& s = st[k];
    if (k == 3 || k == 4) {
      EXPECT_EQ(s.quality, Quality::kLost) << "frame " << k;
      EXPECT_FALSE(s.has_pose);
    } else {
      EXPECT_TRUE(s.has_pose) << "frame " << k << ": " << s.failure;
    }
    if (k == 5) {
      EXPECT_EQ(s.stage, Stage::kRelocalising);
      EXPECT_TRUE(s.is_keyframe);
    }
  }
  EXPECT_EQ(vo.num_resets(), 1);
  EXPECT_EQ(vo.num_segments(), 2);
  EXPECT_EQ(vo.trajectory().size(), 6u);
  EXPECT_EQ(vo.segment_trajectory(1).size(), 3u);
}

// After a short gap the new segment starts where the velocity before the loss predicts (the rig
// drives on while frames are lost) and keeps that velocity; with tracker.restart_prediction_max_s
// = 0 it starts at the last pose. A turning drive: the prediction carries the rotation too.
TEST(VoSystem, RestartAfterShortGapStartsAtThePredictedPose) {
  const Rig rig = small_rig("stereo");
  const SyntheticScene scene = make_box_scene(9);
  for (const double max_gap_s : {0.5, 0.0}) {
    VoOptions o;
    o.mapper.enabled = false;
    o.tracker.restart_prediction_max_s = max_gap_s;
    VoSystem vo(rig, o);
    SyntheticStream stream(rig, scene, 8, 5.0, 20.0);
    const std::vector<FrameStatus> st = drive_with_frames_3_and_4_black(&vo, &stream, scene, rig);
    ASSERT_EQ(st.size(), 8u);
    ASSERT_TRUE(st[2].has_pose && st[5].has_pose && st[6].has_pose);
    EXPECT_EQ(st[5].stage, Stage::kRelocalising);
    EXPECT_EQ(vo.num_segments(), 2);
    // Frames 2 -> 5: 3 x 0.25 m and 3 x 1 deg of yaw.
    const double moved = (stream.pose(2).inverse() * stream.pose(5)).translation().norm();
    const double start_err_t = rel_err_t(stream.pose(2), stream.pose(5), st[2].T_world_body, st[5].T_world_body);
    const double start_err_r =
        rel_err_r_deg(stream.pose(2), stream.pose(5), st[2].T_world_body, st[5].T_world_body);
    if (max_gap_s > 0) {
      // Constant velocity over 0.15 s of a constant-velocity drive: the tracking error only.
      EXPECT_LT(start_err_t, 0.1 * moved) << "moved " << moved;
      EXPECT_LT(start_err_r, 0.3);
    } else {
      EXPECT_NEAR(start_err_t, moved, 0.02);
      EXPECT_NEAR(start_err_r, 3.0, 0.3);
    }
    // The frame after the restart is tracked relative to the new segment as before.
    EXPECT_LT(rel_err_t(stream.pose(5), stream.pose(6), st[5].T_world_body, st[6].T_world_body), 0.02);
  }
}

TEST(VoSystem, AllBlackNeverGivesAPose) {
  const Rig rig = small_rig("stereo");
  VoOptions o;
  VoSystem vo(rig, o);
  SyntheticRenderOptions ro;
  ro.black = true;
  const SyntheticScene scene = make_box_scene(1);
  for (int k = 0; k < 4; ++k) {
    const FrameStatus s = vo.process(render_synthetic_frame(scene, rig, SE3(), k * 50'000'000, ro));
    EXPECT_EQ(s.quality, Quality::kLost);
    EXPECT_FALSE(s.has_pose);
    EXPECT_EQ(s.stage, Stage::kInitialising);
  }
  EXPECT_TRUE(vo.trajectory().empty());
}

}  // namespace
}  // namespace mcvo::vo

namespace mcvo::vo {
namespace {

std::vector<FrameStatus> drive_with_mapper(bool threaded, int frames, int threads_per_stage = 2) {
  const Rig rig = small_rig("stereo");
  VoOptions o;
  o.mapper.threaded = threaded;
  o.tracker.num_threads = o.depth.num_threads = o.mapper.num_threads = threads_per_stage;
  o.mapper.window = 4;
  o.selection.points_per_camera = 600;
  VoSystem vo(rig, o);
  SyntheticStream stream(rig, make_box_scene(6), frames, 10.0, 8.0);
  MultiFrame f;
  while (stream.next(&f)) vo.process(f);
  vo.finish();
  if (vo.mapper_optimizer_available()) {
    EXPECT_GT(vo.mapper_runs(), 0);
  }
  return vo.statuses();
}

// Inline mapping (the default) repeats bit for bit, also within one process, where the second
// run finds the heap in another state: Ceres orders parameter blocks by address, so the window's
// blocks must not depend on where the allocator put them (they differed in the last bits, then by
// centimetres through the keyframe decisions, before they shared one allocation). With the
// window optimizer in the loop the drive is still tracked to centimetres frame to frame.
TEST(VoSystem, InlineMapperRunsRepeatAndTrack) {
  const int n = 10;
  const auto a = drive_with_mapper(false, n);
  // Another heap layout for run b: holes of small sizes, reused last-freed first by malloc.
  std::vector<std::unique_ptr<std::vector<double>>> clutter;
  for (int i = 0; i < 2000; ++i) clutter.push_back(std::make_unique<std::vector<double>>(1 + i % 24));
  for (size_t i = 0; i < clutter.size(); i += 2) clutter[i].reset();
  const auto b = drive_with_mapper(false, n);
  ASSERT_EQ(a.size(), b.size());
  const Rig rig = small_rig("stereo");
  SyntheticStream truth(rig, make_box_scene(6), n, 10.0, 8.0);
  std::vector<double> et;
  for (size_t k = 0; k < a.size(); ++k) {
    ASSERT_TRUE(a[k].has_pose) << "frame " << k << ": " << a[k].failure;
    ASSERT_TRUE(b[k].has_pose);
    EXPECT_EQ(a[k].T_world_body.translation(), b[k].T_world_body.translation()) << "frame " << k;
    EXPECT_EQ(a[k].T_world_body.quat().coeffs(), b[k].T_world_body.quat().coeffs()) << "frame " << k;
    if (k > 0)
      et.push_back(rel_err_t(truth.pose(k - 1), truth.pose(k), a[k - 1].T_world_body, a[k].T_world_body));
  }
  std::sort(et.begin(), et.end());
  EXPECT_LT(et[et.size() / 2], 0.02);
}

// The tracker, the plane sweep and the native window solver each split their work into fixed
// chunks added in a fixed order, so the whole synchronous VO gives the same bits with one thread
// per stage as with two or three (the default is two).
TEST(VoSystem, ThreadCountsDoNotChangeTheTrajectory) {
  const int n = 10;
  const auto one = drive_with_mapper(false, n, 1);
  for (int threads : {2, 3}) {
    const auto many = drive_with_mapper(false, n, threads);
    ASSERT_EQ(one.size(), many.size());
    for (size_t k = 0; k < one.size(); ++k) {
      ASSERT_TRUE(one[k].has_pose) << "frame " << k << ": " << one[k].failure;
      ASSERT_EQ(one[k].has_pose, many[k].has_pose);
      EXPECT_EQ(one[k].is_keyframe, many[k].is_keyframe) << "frame " << k;
      EXPECT_EQ(one[k].T_world_body.translation(), many[k].T_world_body.translation())
          << "frame " << k << ", " << threads << " threads";
      EXPECT_EQ(one[k].T_world_body.quat().coeffs(), many[k].T_world_body.quat().coeffs()) << "frame " << k;
    }
  }
}

// The mapper in its own thread: every frame tracked and frame-to-frame motion as accurate as
// inline (median under 2 cm, as InlineMapperRunsRepeatAndTrack; drive_with_mapper checks that
// the mapper ran). Its timing may differ run to run, so no bit-identity here.
TEST(VoSystem, ThreadedMapperTracks) {
  const int n = 10;
  const auto a = drive_with_mapper(true, n);
  ASSERT_EQ(a.size(), static_cast<size_t>(n));
  const Rig rig = small_rig("stereo");
  SyntheticStream truth(rig, make_box_scene(6), n, 10.0, 8.0);
  std::vector<double> et;
  for (size_t k = 0; k < a.size(); ++k) {
    ASSERT_TRUE(a[k].has_pose) << "frame " << k << ": " << a[k].failure;
    if (k > 0) et.push_back(rel_err_t(truth.pose(k - 1), truth.pose(k), a[k - 1].T_world_body, a[k].T_world_body));
  }
  std::sort(et.begin(), et.end());
  EXPECT_LT(et[et.size() / 2], 0.02);
}

}  // namespace
}  // namespace mcvo::vo
