#include "experiments/harness/association.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "core/test_support.hpp"

namespace mcvo::harness {
namespace {

// Constant velocity along x and constant yaw rate: the exact pose at any time.
SE3 motion(double t) { return SE3(Mat3(Eigen::AngleAxisd(0.3 * t, Vec3::UnitZ())), Vec3(2.0 * t, 0.5, 0.0)); }

Trajectory sample(double t0, double t1, double dt) {
  Trajectory tr;
  for (double t = t0; t <= t1 + 1e-12; t += dt) tr.push_back({s_to_ns(t), motion(t)});
  return tr;
}

TEST(Association, NearestWithinMaxDiff) {
  const Trajectory gt = sample(0.0, 10.0, 0.01);
  Trajectory est = sample(0.003, 9.0, 0.1);
  AssociationOptions o;
  const Association a = associate(gt, est, o);
  EXPECT_EQ(a.method, "nearest");
  ASSERT_EQ(a.size(), est.size());
  for (size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a.est_index[i], i);
    EXPECT_LT((a.T_world_gt[i].translation() - motion(ns_to_s(est[i].t_ns) - 0.003).translation()).norm(), 1e-9);
  }
  o.max_diff_s = 0.002;
  test::expect_input_error([&] { associate(gt, est, o, "gt.txt", "est.txt"); }, {"est.txt", "overlap"});
}

TEST(Association, OffsetIsAddedToEstimateStamps) {
  const Trajectory gt = sample(0.0, 5.0, 0.05);
  Trajectory est = sample(0.0, 4.0, 0.1);
  for (auto& s : est) s.t_ns -= s_to_ns(0.2);  // estimate clock runs 0.2 s behind
  AssociationOptions o;
  o.offset_s = 0.2;
  const Association a = associate(gt, est, o);
  ASSERT_EQ(a.size(), est.size());
  for (size_t i = 0; i < a.size(); ++i) {
    EXPECT_LT((a.T_world_gt[i].translation() - a.T_world_est[i].translation()).norm(), 1e-9);
  }
}

TEST(Association, OneToOneUsesEachStampOnce) {
  Trajectory gt = {{0, SE3()}, {100'000'000, SE3()}};
  Trajectory est = {{1'000'000, SE3()}, {2'000'000, SE3()}};
  AssociationOptions o;
  o.max_diff_s = 0.05;
  EXPECT_EQ(associate(gt, est, o).size(), 2u);  // evo: both estimates take gt stamp 0
  o.one_to_one = true;
  const Association a = associate(gt, est, o);
  EXPECT_EQ(a.method, "nearest-one-to-one");
  ASSERT_EQ(a.size(), 1u);
  EXPECT_EQ(a.t_ns[0], 1'000'000);  // the closest pair wins
}

// Repeated stamps, as evo (np.argmin): a repeated ground-truth stamp pairs with its first row;
// repeated estimate rows are each paired on their own; when the estimate is the longer trajectory
// one estimate pose may serve two ground-truth stamps (no pair is dropped).
TEST(Association, RepeatedStampsPairAsEvo) {
  const SE3 a(Quat::Identity(), Vec3(1, 0, 0)), b(Quat::Identity(), Vec3(2, 0, 0));
  Trajectory gt = {{0, SE3()}, {100'000'000, a}, {100'000'000, b}, {200'000'000, SE3()}};
  Trajectory est = {{100'000'000, SE3()}, {100'000'000, SE3()}, {101'000'000, SE3()}, {200'000'000, SE3()}};
  AssociationOptions o;
  Association r = associate(gt, est, o);
  ASSERT_EQ(r.size(), 4u);
  EXPECT_EQ(r.T_world_gt[0].translation(), a.translation());  // the first row of the repeated stamp
  EXPECT_EQ(r.T_world_gt[1].translation(), a.translation());
  EXPECT_EQ(r.T_world_gt[2].translation(), a.translation());  // 1 ms after it: still the first row
  EXPECT_EQ(r.est_index[1], 1u);
  Trajectory sparse = {{0, SE3()}, {300'000'000, SE3()}};  // 2 gt poses, 4 estimate poses
  Trajectory dense = {{0, SE3()}, {1'000'000, SE3()}, {2'000'000, SE3()}, {295'000'000, SE3()}};
  o.max_diff_s = 0.01;
  r = associate(sparse, dense, o);
  ASSERT_EQ(r.size(), 2u);
  EXPECT_EQ(r.est_index[0], 0u);
  EXPECT_EQ(r.est_index[1], 3u);
  Trajectory one = {{0, SE3()}, {5'000'000, SE3()}};  // two gt stamps, both nearest to est 0
  Trajectory est2 = {{2'000'000, SE3()}, {50'000'000, SE3()}, {60'000'000, SE3()}};
  r = associate(one, est2, o);
  ASSERT_EQ(r.size(), 2u);  // evo keeps both pairs (the estimate pose is used twice)
  EXPECT_EQ(r.est_index[0], 0u);
  EXPECT_EQ(r.est_index[1], 0u);
}

TEST(Association, InterpolationMatchesExactMotionAndRespectsGap) {
  Trajectory gt = sample(0.0, 10.0, 0.01);
  // A 0.5 s dropout in the ground truth.
  Trajectory holed;
  for (const auto& s : gt) if (s.t_ns < s_to_ns(4.0) || s.t_ns > s_to_ns(4.5)) holed.push_back(s);
  const Trajectory est = sample(0.0037, 9.9, 0.1);
  AssociationOptions o;
  o.method = AssocMethod::kInterp;
  o.max_gap_s = 0.02;
  const Association a = associate(holed, est, o);
  EXPECT_EQ(a.method, "interp");
  size_t in_gap = 0;
  // Kept gt samples around the hole: 3.99 s and 4.51 s; estimates between them have no bracket.
  for (const auto& s : est) in_gap += (s.t_ns > s_to_ns(3.99) && s.t_ns < s_to_ns(4.51));
  EXPECT_GT(in_gap, 0u);
  EXPECT_EQ(a.size(), est.size() - in_gap);
  for (size_t i = 0; i < a.size(); ++i) {
    const SE3 exact = motion(ns_to_s(a.t_ns[i]));
    // Constant-velocity motion: lerp/slerp is exact up to rounding.
    EXPECT_LT((a.T_world_gt[i].translation() - exact.translation()).norm(), 1e-9);
    EXPECT_LT((a.T_world_gt[i].inverse() * exact).rotation_angle(), 1e-9);
  }
}

TEST(Association, RejectsBadOptions) {
  AssociationOptions o;
  o.max_diff_s = -1;
  EXPECT_NE(o.check(), "");
  test::expect_input_error([] { parse_assoc_method("closest"); }, {"closest"});
}

}  // namespace
}  // namespace mcvo::harness
