// The VO writes frames.csv and the harness reads it: both follow core/tracking_contract.hpp.
// The VO runs a synthetic drive with two black (lost) frames; its own frames.csv, written by
// vo::frames_csv and read back from disk, must give the harness the VO's own counts.
#include <gtest/gtest.h>

#include "core/test_support.hpp"
#include "experiments/harness/evaluation.hpp"
#include "vo/run_output.hpp"
#include "vo/synthetic.hpp"
#include "vo/system.hpp"

namespace mcvo {
namespace {

TEST(TrackingContract, VoFramesCsvScoredByTheHarness) {
  RigOptions ro;
  ro.preset = "stereo";
  ro.width = 320;
  ro.height = 240;
  const Rig rig = make_rig(ro);
  vo::VoOptions o;
  o.mapper.enabled = false;
  vo::VoSystem system(rig, o);
  const vo::SyntheticScene scene = vo::make_box_scene(9);
  const int n = 10;
  vo::SyntheticStream stream(rig, scene, n, 5.0);
  Trajectory gt;
  MultiFrame f;
  for (int k = 0; k < n; ++k) {
    ASSERT_TRUE(stream.next(&f));
    gt.push_back({f.t_ns, stream.pose(k)});
    if (k == 4 || k == 5) {  // sensor covered: forced loss
      vo::SyntheticRenderOptions black;
      black.black = true;
      f = vo::render_synthetic_frame(scene, rig, stream.pose(k), f.t_ns, black);
    }
    system.process(f);
  }
  system.finish();
  // The VO's own view: one reset, two segments, the two black frames lost.
  ASSERT_EQ(system.num_resets(), 1);
  ASSERT_EQ(system.num_segments(), 2);
  ASSERT_EQ(system.trajectory().size(), static_cast<size_t>(n - 2));

  test::TempDir dir("mcvo-contract");
  const auto path = dir.path() / "frames.csv";
  test::write_text(path, vo::frames_csv(system.statuses(), rig.size()));
  const harness::Table frames = harness::Table::read_csv(path.string());
  // Indicators only where the tracker gave a pose: nan (missing to the harness) on the first
  // frame, the lost frames and the relocalisation keyframe.
  const size_t obs = frames.col("num_observations"), rmse = frames.col("photometric_rmse");
  for (int k : {0, 4, 5, 6}) {
    EXPECT_EQ(frames.cell(k, obs), "nan") << "row " << k;
    EXPECT_FALSE(frames.number(k, rmse).has_value()) << "row " << k;
  }
  for (int k : {1, 2, 3, 7, 8, 9}) EXPECT_GT(*frames.number(k, obs), 0) << "row " << k;
  const harness::TrackingStats st = harness::tracking_from_frames(frames);
  EXPECT_EQ(st.frames, static_cast<size_t>(n));
  EXPECT_EQ(st.valid, static_cast<size_t>(n - 2));
  EXPECT_EQ(st.lost, 2u);
  EXPECT_EQ(st.resets, system.num_resets());
  EXPECT_EQ(st.segments, system.num_segments());
  EXPECT_EQ(st.relocalisations, 1);
  EXPECT_DOUBLE_EQ(st.success_rate, double(n - 2) / n);
  EXPECT_TRUE(st.warnings.empty()) << st.warnings.front();
  ASSERT_EQ(st.lost_intervals_ns.size(), 1u);
  EXPECT_EQ(st.lost_intervals_ns[0].first, gt[4].t_ns);
  EXPECT_EQ(st.lost_intervals_ns[0].second, gt[5].t_ns);

  // The same through evaluate() (what `mcvo eval --frames` reports), first segment aligned.
  harness::EvalOptions eo;
  eo.align.method = harness::AlignMethod::kFirst;
  const harness::EvalResult r = harness::evaluate(gt, system.trajectory(), eo, &frames);
  const nlohmann::json j = harness::to_json(r);
  EXPECT_EQ(j["resets"], 1);
  EXPECT_EQ(j["segments"], 2);
  EXPECT_EQ(j["lost_frames"], 2);
  EXPECT_EQ(j["valid_frames"], n - 2);
  EXPECT_EQ(j["matched"], n - 2);
}

// An undisturbed drive: every frame, the first (initialising) one included, is tracked.
TEST(TrackingContract, UndisturbedDriveIsFullSuccess) {
  RigOptions ro;
  ro.preset = "stereo";
  ro.width = 320;
  ro.height = 240;
  const Rig rig = make_rig(ro);
  vo::VoOptions o;
  o.mapper.enabled = false;
  vo::VoSystem system(rig, o);
  vo::SyntheticStream stream(rig, vo::make_box_scene(9), 6, 5.0);
  MultiFrame f;
  while (stream.next(&f)) system.process(f);
  system.finish();
  ASSERT_EQ(system.statuses().front().stage, vo::Stage::kInitialising);
  test::TempDir dir("mcvo-contract");
  const auto path = dir.path() / "frames.csv";
  test::write_text(path, vo::frames_csv(system.statuses(), rig.size()));
  const harness::TrackingStats st = harness::tracking_from_frames(harness::Table::read_csv(path.string()));
  EXPECT_EQ(st.valid, 6u);
  EXPECT_DOUBLE_EQ(st.success_rate, 1.0);
  EXPECT_EQ(st.segments, 1);
  EXPECT_EQ(st.resets, 0);
}

}  // namespace
}  // namespace mcvo
