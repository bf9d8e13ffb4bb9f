#include "experiments/harness/alignment.hpp"

#include <gtest/gtest.h>

#include <random>

#include "core/test_support.hpp"
#include "experiments/harness/metrics.hpp"

namespace mcvo::harness {
namespace {

std::vector<SE3> wiggly_path(int n) {
  std::vector<SE3> p;
  for (int i = 0; i < n; ++i) {
    const double s = 0.1 * i;
    p.emplace_back(Mat3(Eigen::AngleAxisd(0.2 * s, Vec3::UnitZ()) * Eigen::AngleAxisd(0.05 * std::sin(s), Vec3::UnitX())),
                   Vec3(3 * std::cos(s), 2 * std::sin(1.3 * s), 0.3 * std::sin(0.7 * s)));
  }
  return p;
}

SE3 some_transform() {
  return SE3(Mat3(Eigen::AngleAxisd(1.1, Vec3(0.3, -0.5, 0.8).normalized())), Vec3(4, -2, 7));
}

TEST(Alignment, Se3RecoversRigidTransformToZeroError) {
  const auto gt = wiggly_path(200);
  const SE3 T = some_transform();
  std::vector<SE3> est;
  for (const auto& g : gt) est.push_back(T * g);
  AlignmentOptions o;
  o.method = AlignMethod::kSe3;
  const Alignment al = align(gt, est, o);
  std::vector<SE3> aligned;
  for (const auto& e : est) aligned.push_back(al.apply(e));
  const AteResult ate = compute_ate(gt, aligned);
  EXPECT_LT(ate.trans_m.max, 1e-9);
  EXPECT_LT(ate.rot_deg.max, 1e-6);
  EXPECT_DOUBLE_EQ(al.scale, 1.0);
  EXPECT_FALSE(al.near_rank_one);
  EXPECT_FALSE(al.reflection_corrected);
}

TEST(Alignment, Sim3RecoversSimilarityToZeroError) {
  const auto gt = wiggly_path(200);
  const SE3 T = some_transform();
  const double s = 0.37;  // monocular VO scale
  std::vector<SE3> est;
  for (const auto& g : gt) {
    const SE3 e = T * g;
    est.emplace_back(e.quat(), Vec3(s * e.translation()));
  }
  AlignmentOptions o;
  o.method = AlignMethod::kSim3;
  const Alignment al = align(gt, est, o);
  EXPECT_NEAR(al.scale, 1.0 / s, 1e-9);
  std::vector<SE3> aligned;
  for (const auto& e : est) aligned.push_back(al.apply(e));
  const AteResult ate = compute_ate(gt, aligned);
  EXPECT_LT(ate.trans_m.max, 1e-9);
  EXPECT_LT(ate.rot_deg.max, 1e-6);
}

TEST(Alignment, ReflectionIsCorrectedToAProperRotation) {
  std::vector<Vec3> src, dst;
  std::mt19937 rng(3);
  std::normal_distribution<double> n(0, 1);
  for (int i = 0; i < 50; ++i) {
    Vec3 p(n(rng), n(rng), 0.2 * n(rng));
    src.push_back(p);
    dst.emplace_back(p.x(), p.y(), -p.z());  // a mirror image: no rotation maps src onto it
  }
  const Alignment al = umeyama(src, dst, false);
  EXPECT_TRUE(al.reflection_corrected);
  EXPECT_NEAR(al.R.determinant(), 1.0, 1e-12);
  EXPECT_TRUE(check_rotation(al.R).empty());
}

TEST(Alignment, DegenerateInputIsRefused) {
  std::vector<Vec3> two = {Vec3(0, 0, 0), Vec3(1, 0, 0)};
  test::expect_input_error([&] { umeyama(two, two, false); }, {"at least 3"});
  std::vector<Vec3> same(10, Vec3(1, 2, 3));
  test::expect_input_error([&] { umeyama(same, same, true); }, {"same point"});
  std::vector<Vec3> bad = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, std::nan(""), 0)};
  test::expect_input_error([&] { umeyama(bad, bad, false); }, {"finite"});
}

TEST(Alignment, WarnsOnNearlyStraightPath) {
  std::vector<Vec3> line, curve;
  for (int i = 0; i < 100; ++i) {
    line.emplace_back(i, 1e-4 * std::sin(i), 0);  // 0.1 mm lateral wiggle over 100 m
    curve.emplace_back(i, 0.05 * i * i / 10.0, 0);
  }
  EXPECT_TRUE(umeyama(line, line, false).near_rank_one);
  EXPECT_FALSE(umeyama(curve, curve, false).near_rank_one);
}

// A straight path (exactly collinear positions) seen in another frame with a known rotation
// offset, including a roll about the travel axis that positions cannot see: the orientations fix
// it, the alignment is exact and says it was degenerate.
TEST(Alignment, StraightPathWithKnownRotationOffsetIsRecoveredFromOrientations) {
  std::vector<SE3> gt, est;
  const SE3 T(Mat3(Eigen::AngleAxisd(0.7, Vec3::UnitZ()) * Eigen::AngleAxisd(0.9, Vec3::UnitX())), Vec3(5, -1, 2));
  for (int i = 0; i < 50; ++i) {
    // Heading along x, the body yawing and pitching a little (a car on a straight, bumpy road).
    const Mat3 R(Eigen::AngleAxisd(0.05 * std::sin(0.3 * i), Vec3::UnitZ()) *
                 Eigen::AngleAxisd(0.02 * std::cos(0.2 * i), Vec3::UnitY()));
    gt.emplace_back(R, Vec3(1.5 * i, 0, 0));
    est.push_back(T.inverse() * gt.back());
  }
  for (AlignMethod m : {AlignMethod::kSe3, AlignMethod::kSim3}) {
    AlignmentOptions o;
    o.method = m;
    const Alignment al = align(gt, est, o);
    EXPECT_TRUE(al.near_rank_one);
    EXPECT_EQ(al.roll_source, "orientation");
    EXPECT_LT((al.R - T.rotation()).norm(), 1e-9);
    EXPECT_LT((al.t - T.translation()).norm(), 1e-9);
    EXPECT_NEAR(al.scale, 1.0, 1e-12);
    std::vector<SE3> aligned;
    for (const auto& e : est) aligned.push_back(al.apply(e));
    const AteResult ate = compute_ate(gt, aligned);
    EXPECT_LT(ate.trans_m.max, 1e-9);
    EXPECT_LT(ate.rot_deg.max, 1e-6);
    o.degenerate_roll = DegenerateRoll::kFirstPose;
    EXPECT_LT((align(gt, est, o).R - T.rotation()).norm(), 1e-9);
  }
}

// A nearly straight path whose small lateral wiggle the estimate gets wrong (mirrored: the error
// is the same size as the wiggle), orientations exact: SE(3) Umeyama on positions rolls the
// estimate by 180 deg about the travel axis to fit the wiggle; the degenerate alignment keeps the
// orientations' roll (0) and the rotation error stays at its true value, 0.
TEST(Alignment, RankOnePathWhereUmeyamaFlipsIsKeptUpright) {
  std::vector<SE3> gt, est;
  for (int i = 0; i < 60; ++i) {
    // Symmetric about x = 0 with even wiggles: the travel axis is exactly x for both.
    const double x = i - 29.5, w = 0.05 * std::cos(0.5 * x), h = 0.03 * std::cos(0.37 * x);
    gt.emplace_back(Quat::Identity(), Vec3(x, w, h));
    est.emplace_back(Quat::Identity(), Vec3(x, -w, -h));
  }
  std::vector<Vec3> src, dst;
  for (size_t i = 0; i < gt.size(); ++i) {
    src.push_back(est[i].translation());
    dst.push_back(gt[i].translation());
  }
  const Alignment plain = umeyama(src, dst, false);
  EXPECT_NEAR(Eigen::AngleAxisd(plain.R).angle(), M_PI, 1e-6);  // the flip the issue saw
  AlignmentOptions o;
  const Alignment al = align(gt, est, o);
  EXPECT_TRUE(al.near_rank_one);
  EXPECT_LT(al.sv_ratio, 0.05);
  EXPECT_EQ(al.roll_source, "orientation");
  EXPECT_LT(Eigen::AngleAxisd(al.R).angle(), 1e-9);
  std::vector<SE3> aligned;
  for (const auto& e : est) aligned.push_back(al.apply(e));
  EXPECT_LT(compute_ate(gt, aligned).rot_deg.max, 1e-6);
  // Asking for evo's behaviour: the roll is undetermined and says so.
  o.degenerate_roll = DegenerateRoll::kPositions;
  const Alignment evo_like = align(gt, est, o);
  EXPECT_FALSE(evo_like.rotation_determined());
  EXPECT_NEAR(Eigen::AngleAxisd(evo_like.R).angle(), M_PI, 1e-6);
}

// Above the threshold (a curve) the alignment is Umeyama's, as evo's.
TEST(Alignment, CurvedPathIsNotDegenerate) {
  const auto gt = wiggly_path(200);
  std::vector<SE3> est;
  for (const auto& g : gt) est.push_back(some_transform() * g);
  const Alignment al = align(gt, est, AlignmentOptions{});
  EXPECT_FALSE(al.near_rank_one);
  EXPECT_EQ(al.roll_source, "positions");
  EXPECT_GT(al.sv_ratio, 0.05);
}

TEST(Alignment, FirstPoseAndFirstN) {
  const auto gt = wiggly_path(100);
  const SE3 T = some_transform();
  std::vector<SE3> est;
  for (size_t i = 0; i < gt.size(); ++i) {
    // Exact for the first 20 poses, then drifting off.
    const double drift = i < 20 ? 0.0 : 0.05 * (i - 20.0);
    est.push_back(T * SE3(gt[i].quat(), Vec3(gt[i].translation() + Vec3(drift, 0, 0))));
  }
  AlignmentOptions o;
  o.method = AlignMethod::kFirst;
  Alignment al = align(gt, est, o);
  EXPECT_LT((al.apply(est[0]).translation() - gt[0].translation()).norm(), 1e-9);
  EXPECT_LT((al.apply(est[10]).inverse() * gt[10]).log().norm(), 1e-9);
  o.method = AlignMethod::kSe3;
  o.first_n = 20;
  al = align(gt, est, o);
  EXPECT_EQ(al.pairs_used, 20);
  EXPECT_LT((al.apply(est[15]).translation() - gt[15].translation()).norm(), 1e-9);
  o.first_n = 0;
  al = align(gt, est, o);
  EXPECT_GT((al.apply(est[15]).translation() - gt[15].translation()).norm(), 1e-3);
}

}  // namespace
}  // namespace mcvo::harness
