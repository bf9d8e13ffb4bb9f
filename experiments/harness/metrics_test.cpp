#include "experiments/harness/metrics.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "core/test_support.hpp"

namespace mcvo::harness {
namespace {

std::vector<SE3> straight(int n, double step) {
  std::vector<SE3> p;
  for (int i = 0; i < n; ++i) p.emplace_back(Quat::Identity(), Vec3(step * i, 0, 0));
  return p;
}

TEST(Metrics, StatsAreNumpyStyle) {
  const Stats s = compute_stats({1, 2, 3, 4});
  EXPECT_DOUBLE_EQ(s.mean, 2.5);
  EXPECT_DOUBLE_EQ(s.median, 2.5);
  EXPECT_DOUBLE_EQ(s.rmse, std::sqrt(7.5));
  EXPECT_DOUBLE_EQ(s.std, std::sqrt(1.25));  // population std (np.std)
  EXPECT_DOUBLE_EQ(s.min, 1);
  EXPECT_DOUBLE_EQ(s.max, 4);
  EXPECT_DOUBLE_EQ(compute_stats({3, 1, 2}).median, 2);
}

TEST(Metrics, AteRotationIsGeodesicAngle) {
  std::vector<SE3> gt = {SE3()}, est = {SE3(Mat3(Eigen::AngleAxisd(0.1, Vec3::UnitY())), Vec3(3, 4, 0))};
  const AteResult a = compute_ate(gt, est);
  EXPECT_NEAR(a.trans_m.rmse, 5.0, 1e-12);
  EXPECT_NEAR(a.rot_deg.rmse, 0.1 * 180 / M_PI, 1e-9);
}

TEST(Metrics, RpeFramesAndMetersKnownScaleError) {
  const auto gt = straight(101, 1.0);
  const auto est = straight(101, 1.1);  // 10 % long steps
  RpeOptions o;
  RpeResult r = compute_rpe(gt, est, o);
  EXPECT_EQ(r.pairs.size(), 100u);
  EXPECT_NEAR(r.trans_m.rmse, 0.1, 1e-9);
  EXPECT_NEAR(r.rot_deg.max, 0.0, 1e-9);
  o.delta = 2;
  r = compute_rpe(gt, est, o);
  EXPECT_EQ(r.pairs.size(), 50u);  // consecutive: 0-2, 2-4, ...
  o.all_pairs = true;
  r = compute_rpe(gt, est, o);
  EXPECT_EQ(r.pairs.size(), 99u);  // all: (i, i+2)
  EXPECT_NEAR(r.trans_m.mean, 0.2, 1e-9);
  o = RpeOptions{};
  o.unit = DeltaUnit::kMeters;
  o.delta = 10;
  r = compute_rpe(gt, est, o);
  // evo marks frames 10, 20, ..., 100 -> 9 consecutive pairs of 10 m.
  EXPECT_EQ(r.pairs.size(), 9u);
  EXPECT_NEAR(r.trans_m.mean, 1.0, 1e-9);
  o.all_pairs = true;
  r = compute_rpe(gt, est, o);
  // i = 0..90 have a frame exactly 10 m ahead; i = 91 pairs with 100 (9 m, at evo's tolerance
  // 0.1 * delta = 1 m, accepted since evo rejects only |d - delta| > tol).
  EXPECT_EQ(r.pairs.size(), 92u);
}

TEST(Metrics, RpeOfRotationOnlyError) {
  // E_ij = (Q_i^-1 Q_j)^-1 (P_i^-1 P_j): a constant offset on every estimate pose cancels.
  const auto gt = straight(20, 1.0);
  std::vector<SE3> est;
  const SE3 off(Mat3(Eigen::AngleAxisd(0.5, Vec3::UnitZ())), Vec3(1, 2, 3));
  for (const auto& g : gt) est.push_back(off * g);
  const RpeResult r = compute_rpe(gt, est, RpeOptions{});
  EXPECT_LT(r.trans_m.max, 1e-9);
  EXPECT_LT(r.rot_deg.max, 1e-6);
}

TEST(Metrics, KittiConstantScaleDriftGivesKnownTErr) {
  // 1000 m straight at 0.1 m per frame; the estimate is 1 % too long everywhere.
  const auto gt = straight(10001, 0.1);
  const auto est = straight(10001, 0.101);
  const KittiResult k = compute_kitti_drift(gt, est, KittiOptions{});
  ASSERT_TRUE(k.valid);
  EXPECT_FALSE(k.used_percent_fallback);
  // The devkit's segment ends at the first frame *beyond* the length, so a segment is up to one
  // step (0.1 m) longer than nominal: t_err is within 0.1 m / 100 m (0.1 %) of 1 %, i.e. 1e-3 points.
  EXPECT_NEAR(k.t_err_pct, 1.0, 1e-3);
  EXPECT_GE(k.t_err_pct, 1.0 - 1e-12);
  EXPECT_NEAR(k.r_err_deg_per_m, 0.0, 1e-9);
  // Segments start every 10 frames; a 800 m segment needs 8000 m... frames 0..1999 start one.
  size_t n800 = 0;
  for (const auto& s : k.segments) n800 += s.length_m == 800;
  EXPECT_EQ(n800, 200u);
}

TEST(Metrics, KittiConstantYawDriftGivesKnownRErr) {
  const auto gt = straight(10001, 0.1);
  std::vector<SE3> est;
  const double eps = 1e-4;  // rad per metre
  for (size_t i = 0; i < gt.size(); ++i) {
    est.emplace_back(Mat3(Eigen::AngleAxisd(eps * 0.1 * i, Vec3::UnitZ())), gt[i].translation());
  }
  const KittiResult k = compute_kitti_drift(gt, est, KittiOptions{});
  ASSERT_TRUE(k.valid);
  EXPECT_NEAR(k.r_err_deg_per_m, eps * 180 / M_PI, eps * 180 / M_PI * 1e-3);
}

TEST(Metrics, KittiShortPathFallsBackToPercentages) {
  const auto gt = straight(501, 0.1);  // 50 m
  const auto est = straight(501, 0.102);
  const KittiResult k = compute_kitti_drift(gt, est, KittiOptions{});
  ASSERT_TRUE(k.valid);
  EXPECT_TRUE(k.used_percent_fallback);
  EXPECT_NEAR(k.lengths_m.front(), 5.0, 1e-9);
  EXPECT_NEAR(k.t_err_pct, 2.0, 2.0 * 0.1 / 5.0 + 1e-9);  // overshoot <= one step of 5 m
  const KittiOptions pct = parse_kitti_segments("10%,50%");
  EXPECT_EQ(pct.percents.size(), 2u);
  const KittiOptions m = parse_kitti_segments("5,10");
  EXPECT_EQ(m.lengths_m.size(), 2u);
  EXPECT_TRUE(compute_kitti_drift(gt, est, m).valid);
  test::expect_input_error([] { parse_kitti_segments("10%,100"); }, {"--segments"});
  test::expect_input_error([] { parse_kitti_segments("abc"); }, {"abc"});
}

TEST(Metrics, EndpointDrift) {
  const auto gt = straight(101, 1.0);
  auto est = gt;
  est.back() = SE3(Quat::Identity(), Vec3(100, 1, 0));
  const EndpointDrift d = compute_endpoint_drift(gt, est);
  EXPECT_NEAR(d.path_m, 100, 1e-12);
  EXPECT_NEAR(d.pct, 1.0, 1e-12);
}

// The contract of core/tracking_contract.hpp: a frame has a pose unless lost (the first frame,
// a keyframe with a pose in stage initialising, counts as tracked); a segment is a run of posed
// frames; a reset is a lost frame right after a posed one.
TEST(Metrics, TrackingFromFramesCountsSegmentsResetsAndLostIntervals) {
  Table t({"timestamp_ns", "quality", "stage", "num_observations"});
  const char* q[] = {"good", "good", "good", "bad", "lost", "lost", "good", "good", "lost", "good"};
  const char* s[] = {"initialising", "tracking", "tracking", "tracking", "tracking",
                     "relocalising", "relocalising", "tracking", "tracking", "relocalising"};
  for (int i = 0; i < 10; ++i) t.add_row({std::to_string(i * 100), q[i], s[i], "5"}, i + 2);
  const TrackingStats st = tracking_from_frames(t);
  EXPECT_EQ(st.frames, 10u);
  EXPECT_EQ(st.valid, 7u);  // frames 0, 1, 2, 3, 6, 7, 9
  EXPECT_EQ(st.lost, 3u);
  EXPECT_DOUBLE_EQ(st.success_rate, 0.7);
  EXPECT_EQ(st.segments, 3);  // 0-3, 6-7, 9
  EXPECT_EQ(st.resets, 2);    // at frames 4 and 8
  EXPECT_EQ(st.relocalisations, 2);
  EXPECT_TRUE(st.warnings.empty());
  ASSERT_EQ(st.lost_intervals_ns.size(), 2u);
  EXPECT_EQ(st.lost_intervals_ns[0].first, 400);
  EXPECT_EQ(st.lost_intervals_ns[0].second, 500);
  EXPECT_EQ(st.lost_intervals_ns[1].first, 800);
  EXPECT_EQ(st.lost_intervals_ns[1].second, 800);
  Table bad({"timestamp_ns", "quality"});
  bad.add_row({"0", "great"}, 2);
  test::expect_input_error([&] { tracking_from_frames(bad); }, {"quality", "great"});
}

// Every frame tracked: success is exactly 1 (it used to top out at (N-1)/N).
TEST(Metrics, TrackingAllFramesTrackedIsFullSuccess) {
  Table t({"timestamp_ns", "quality", "stage"});
  t.add_row({"0", "good", "initialising"}, 2);
  for (int i = 1; i < 5; ++i) t.add_row({std::to_string(i), "good", "tracking"}, i + 2);
  const TrackingStats st = tracking_from_frames(t);
  EXPECT_EQ(st.valid, 5u);
  EXPECT_DOUBLE_EQ(st.success_rate, 1.0);
  EXPECT_EQ(st.segments, 1);
  EXPECT_EQ(st.resets, 0);
}

// Lost frames before the first pose (initialisation failed) are lost but no reset; a segment
// that starts in stage tracking breaks the contract and is reported.
TEST(Metrics, TrackingFailedStartIsNoResetAndContractBreaksWarn) {
  Table t({"timestamp_ns", "quality", "stage", "segment"});
  t.add_row({"0", "lost", "initialising", "-1"}, 2);
  t.add_row({"1", "good", "initialising", "0"}, 3);
  t.add_row({"2", "lost", "tracking", "0"}, 4);
  t.add_row({"3", "good", "tracking", "0"}, 5);  // a new run of poses in stage tracking, old segment id
  const TrackingStats st = tracking_from_frames(t);
  EXPECT_EQ(st.lost, 2u);
  EXPECT_EQ(st.resets, 1);
  EXPECT_EQ(st.segments, 2);
  EXPECT_EQ(st.relocalisations, 0);
  ASSERT_EQ(st.warnings.size(), 2u);
  EXPECT_NE(st.warnings[0].find("stage contract"), std::string::npos);
  EXPECT_NE(st.warnings[1].find("segment contract"), std::string::npos);
  ASSERT_EQ(st.lost_intervals_ns.size(), 2u);
  EXPECT_EQ(st.lost_intervals_ns[0], std::make_pair(int64_t{0}, int64_t{0}));
}

TEST(Metrics, TrackingFromCounts) {
  std::vector<int64_t> gt, est;
  for (int i = 0; i <= 2000; ++i) gt.push_back(i * 5'000'000LL);  // 200 Hz over 10 s
  for (int i = 0; i < 80; ++i) est.push_back(i * 100'000'000LL);   // 10 Hz, 8 s of 10
  const TrackingStats st = tracking_from_counts(gt, est, 80);
  EXPECT_EQ(st.frames, 101u);
  EXPECT_NEAR(st.success_rate, 80.0 / 101.0, 1e-12);
}

}  // namespace
}  // namespace mcvo::harness
