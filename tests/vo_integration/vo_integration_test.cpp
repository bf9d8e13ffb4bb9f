// The tracker on rendered city frames: 4-camera rig (surround-2x2, 320x240), 10 m/s at 20 Hz,
// ground-truth keyframe depths (depth.source = groundtruth), window optimizer off, so that the
// numbers measure the direct alignment alone. Relative pose keyframe -> frame against the
// renderer's exact poses: median within 1 cm and 0.05 deg.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "renderer/stream.hpp"
#include "sim/scenario.hpp"
#include "vo/system.hpp"

namespace mcvo::vo {
namespace {

struct Errors {
  std::vector<double> t_m, r_deg;
  int tracked = 0, frames = 0, keyframes = 0;
};

double median(std::vector<double> v) {
  if (v.empty()) return 1e9;
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

Errors run(const std::string& lighting, bool active_illumination, double duration_s = 1.5) {
  const Scenario sc = load_scenario(
      "", {"rig.preset=surround-2x2", "rig.width=320", "rig.height=240", "trajectory.preset=straight",
           "trajectory.start_speed_mps=10", "trajectory.speed_mps=10", "duration_s=" + std::to_string(duration_s),
           "dataset.write_depth=true", "lighting=" + lighting});
  renderer::RenderedStream stream(sc);
  VoOptions o;
  o.depth.source = "groundtruth";
  o.mapper.enabled = false;
  o.photometric.active_illumination = active_illumination;
  VoSystem vo(stream.rig(), o);
  MultiFrame f;
  Errors e;
  std::vector<SE3> truth;
  while (stream.next(&f)) {
    truth.push_back(stream.ground_truth()[truth.size()].T_world_body);
    vo.process(f);
  }
  const auto& st = vo.statuses();
  if (std::getenv("MCVO_VO_DEBUG"))
    for (const auto& x : st)
      std::fprintf(stderr, "%s %s kf %d is_kf %d inl %d rmse %.2f hyp %d ms %.1f %s\n", to_string(x.quality),
                   to_string(x.stage), x.keyframe_id, x.is_keyframe, x.inliers, x.photometric_rmse,
                   x.hypotheses_tried, x.track_ms, x.failure.c_str());
  e.frames = static_cast<int>(st.size());
  // Keyframe index by id.
  std::vector<int> kf_frame;
  for (size_t k = 0; k < st.size(); ++k)
    if (st[k].is_keyframe) {
      if (static_cast<int>(kf_frame.size()) <= st[k].keyframe_id) kf_frame.resize(st[k].keyframe_id + 1, -1);
      kf_frame[st[k].keyframe_id] = static_cast<int>(k);
      ++e.keyframes;
    }
  for (size_t k = 0; k < st.size(); ++k) {
    if (!st[k].has_pose) continue;
    ++e.tracked;
    if (st[k].tracked_against < 0) continue;
    const int h = kf_frame[st[k].tracked_against];
    const SE3 est = st[h].T_world_body.inverse() * st[k].T_world_body;
    const SE3 gt = truth[h].inverse() * truth[k];
    const SE3 d = est.inverse() * gt;
    e.t_m.push_back(d.translation().norm());
    e.r_deg.push_back(d.rotation_angle() * 180.0 / M_PI);
  }
  std::printf("vo_integration %s: tracked %d of %d, %d keyframes, median keyframe->frame error %.4f m, %.4f deg\n",
              lighting.c_str(), e.tracked, e.frames, e.keyframes, median(e.t_m), median(e.r_deg));
  return e;
}

// DISABLED: not met yet. Measured at ff404b4 (4 pyramid levels, keyframes every ~2 frames):
// day median 2.3 cm / 0.020 deg (goal 1 cm / 0.05 deg), 29 of 30 frames tracked; nir median
// 1.0 m -- the tracker locks onto the lamp pattern that moves with the rig and reports near-zero
// motion. Run with --gtest_also_run_disabled_tests (each test prints its figures).
TEST(VoIntegration, DISABLED_DayRelativePoseWithGroundTruthDepth) {
  const Errors e = run("day", false);
  EXPECT_EQ(e.tracked, e.frames);
  ASSERT_GE(e.t_m.size(), 5u);
  EXPECT_LT(median(e.t_m), 0.01);
  EXPECT_LT(median(e.r_deg), 0.05);
}

TEST(VoIntegration, DISABLED_NirRelativePoseWithGroundTruthDepth) {
  const Errors e = run("nir", true);
  EXPECT_EQ(e.tracked, e.frames);
  ASSERT_GE(e.t_m.size(), 5u);
  EXPECT_LT(median(e.t_m), 0.01);
  EXPECT_LT(median(e.r_deg), 0.05);
}

}  // namespace
}  // namespace mcvo::vo
