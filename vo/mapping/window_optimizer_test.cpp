#include "vo/mapping/window_optimizer.hpp"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <iostream>
#include <map>
#include <random>

#include "vo/mapping/se3_manifold.hpp"
#include "vo/mapping/test_scene.hpp"
#include "vo/mapping/window_test_support.hpp"

namespace mcvo::vo {
namespace {

using namespace mcvo::vo::testing;

// Central differences of a cost function; pose blocks (size 7) through the manifold's Plus.
void expect_jacobians_match(const ceres::CostFunction& cost, std::vector<std::vector<double>> params,
                            double tol) {
  const int nr = cost.num_residuals();
  const auto& sizes = cost.parameter_block_sizes();
  std::vector<const double*> ptrs;
  for (auto& p : params) ptrs.push_back(p.data());
  std::vector<std::vector<double>> jac(sizes.size());
  std::vector<double*> jptrs;
  for (size_t b = 0; b < sizes.size(); ++b) {
    jac[b].resize(nr * sizes[b]);
    jptrs.push_back(jac[b].data());
  }
  std::vector<double> r(nr);
  ASSERT_TRUE(cost.Evaluate(ptrs.data(), r.data(), jptrs.data()));
  SE3Manifold manifold;
  for (size_t b = 0; b < sizes.size(); ++b) {
    const bool pose = sizes[b] == 7;
    const int tangent = pose ? 6 : sizes[b];
    Eigen::MatrixXd analytic(nr, tangent), numeric(nr, tangent);
    const Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>> J(
        jac[b].data(), nr, sizes[b]);
    if (pose) analytic = J * se3_plus_jacobian(params[b].data());
    else analytic = J;
    const double h = pose ? 1e-5 : 1e-4;
    for (int i = 0; i < tangent; ++i) {
      std::vector<double> rp(nr), rm(nr);
      for (int sgn = -1; sgn <= 1; sgn += 2) {
        auto q = params;
        if (pose) {
          Vec6 d = Vec6::Zero();
          d(i) = sgn * h;
          manifold.Plus(params[b].data(), d.data(), q[b].data());
        } else {
          q[b][i] += sgn * h;
        }
        std::vector<const double*> qp;
        for (auto& p : q) qp.push_back(p.data());
        ASSERT_TRUE(cost.Evaluate(qp.data(), sgn > 0 ? rp.data() : rm.data(), nullptr));
      }
      for (int k = 0; k < nr; ++k) numeric(k, i) = (rp[k] - rm[k]) / (2 * h);
    }
    const double scale = 1.0 + analytic.cwiseAbs().maxCoeff();
    EXPECT_LT((analytic - numeric).cwiseAbs().maxCoeff() / scale, tol)
        << "block " << b << "\nanalytic\n" << analytic << "\nnumeric\n" << numeric;
  }
}

TEST(WindowOptimizer, OptionsCheckNamesField) {
  WindowOptions o;
  EXPECT_EQ(o.check(), "");
  o.linear_solver = "dense_qr";
  EXPECT_NE(o.check().find("linear_solver"), std::string::npos);
  EXPECT_THROW(WindowOptimizer(stereo_rig(), o), std::invalid_argument);
  o = WindowOptions{};
  EXPECT_EQ(o.solver, "native");
  o.solver = "gauss";
  EXPECT_NE(o.check().find("window.solver"), std::string::npos);
  WindowOptimizer opt(stereo_rig(), WindowOptions{});
  EXPECT_THROW(opt.set_solver("gauss"), std::invalid_argument);
  opt.set_solver("ceres");
  EXPECT_EQ(opt.options().solver, "ceres");
}

// Illumination of the Jacobian test: none, a lamp at each camera centre, the rig's own lamps.
enum class Light { kPassive, kLampAtCamera, kRigLamps };

// (illumination, vignetting)
class JacobianTest : public ::testing::TestWithParam<std::tuple<Light, bool>> {};

TEST_P(JacobianTest, TemporalAndStereoBlocksMatchCentralDifferences) {
  const auto [light, vignetting] = GetParam();
  const SyntheticWindow w = make_window(2);
  const WindowPoint& p = w.points[w.points.size() / 3];  // a kf-0 point of camera 0
  ASSERT_EQ(p.host_keyframe_id, 100);
  const Rig& rig = w.rig;
  PhotometricTerm term;
  term.active_illumination = light != Light::kPassive;
  term.margin = 3;
  // Rig lamps: a spot ahead whose cone edge crosses the view, and a point lamp above.
  const std::vector<Illuminator> lamps = {
      {Vec3(0.2, 0.1, 0.3), Vec3(1, 0.2, -0.1).normalized(), 60, std::cos(0.2), std::cos(0.6)},
      {Vec3(0, 0, 1.0), Vec3::UnitX(), 10, -1, -1}};
  std::vector<std::vector<CameraLamp>> cam_lamps;
  for (const auto& c : rig.cameras)
    cam_lamps.push_back(light == Light::kRigLamps ? lamps_in_camera(lamps, c.T_body_cam.inverse())
                                                  : std::vector<CameraLamp>{});
  term.host_lamps = &cam_lamps[p.host_camera];
  if (light == Light::kRigLamps) {
    Vec3 f;
    ASSERT_TRUE(rig.cameras[p.host_camera].camera.unproject(p.uv, &f));
    ASSERT_GT(lamp_irradiance(cam_lamps[p.host_camera], f / p.rho, Vec3::Zero()), 0.0);  // the point is lit
  }
  std::vector<cv::Mat> v;
  for (const auto& c : rig.cameras) v.push_back(vignetting ? cos4_vignetting(c.camera) : cv::Mat());
  const auto map = [&](int c) { return vignetting ? &v[c] : nullptr; };
  ASSERT_TRUE(term.init(w.keyframes[0].images[p.host_camera], map(p.host_camera), rig.cameras[p.host_camera].camera,
                        p.uv, 50));
  if (vignetting) {
    ASSERT_GT(term.host_inverse_vignetting[0], 1.0);  // the map is in use (V < 1 off the axis)
  }
  term.exposure_ratio = 1.3;
  // Temporal: host kf 0 cam i -> target kf 1 cam 1, at slightly wrong states.
  term.target_image = &w.keyframes[1].images[1];
  term.target_vignetting = map(1);
  term.target_lamps = &cam_lamps[1];
  term.target_camera = &rig.cameras[1].camera;
  TemporalCost temporal(term, rig.cameras[p.host_camera].T_body_cam, rig.cameras[1].T_body_cam);
  Vec6 dh, dt;
  dh << 0.01, -0.02, 0.005, 0.002, -0.003, 0.001;
  dt << -0.01, 0.01, 0.02, -0.001, 0.002, 0.003;
  std::vector<double> Th(7), Tt(7);
  pose_to_params(SE3::exp(dh) * w.keyframes[0].T_world_body, Th.data());
  pose_to_params(SE3::exp(dt) * w.keyframes[1].T_world_body, Tt.data());
  expect_jacobians_match(temporal, {Th, Tt, {0.05, 3.0}, {-0.1, -2.0}, {p.rho * 1.02}}, 2e-3);
  // Static stereo: same keyframe, other camera.
  const int j = 1 - p.host_camera;
  term.target_image = &w.keyframes[0].images[j];
  term.target_vignetting = map(j);
  term.target_lamps = &cam_lamps[j];
  term.target_camera = &rig.cameras[j].camera;
  StereoCost stereo(term, rig.cameras[j].T_body_cam.inverse() * rig.cameras[p.host_camera].T_body_cam);
  expect_jacobians_match(stereo, {{0.05, 3.0}, {-0.1, -2.0}, {p.rho * 0.98}}, 2e-3);
}

INSTANTIATE_TEST_SUITE_P(Illumination, JacobianTest,
                         ::testing::Combine(::testing::Values(Light::kPassive, Light::kLampAtCamera,
                                                              Light::kRigLamps),
                                            ::testing::Values(false, true)),
                         [](const auto& info) {
                           const Light l = std::get<0>(info.param);
                           return std::string(l == Light::kPassive        ? "Passive"
                                              : l == Light::kLampAtCamera ? "ActiveLamp"
                                                                          : "RigLamps") +
                                  (std::get<1>(info.param) ? "Vignetted" : "");
                         });

// (vignetted images, solver)
class ConvergenceTest : public ::testing::TestWithParam<std::tuple<bool, std::string>> {};

TEST_P(ConvergenceTest, ConvergesBackToGroundTruth) {
  SyntheticWindow w = make_window(4);
  if (std::get<0>(GetParam())) vignette(&w);
  std::vector<WindowKeyframe> kfs = w.keyframes;
  std::vector<WindowPoint> pts = w.points;
  perturb(kfs, pts, 5);
  const PoseErrors before = pose_errors(w.keyframes, kfs);
  WindowOptions o;
  o.solver = std::get<1>(GetParam());
  o.max_iterations = 15;
  o.max_points_per_camera = 2000;
  WindowOptimizer opt(w.rig, o);
  const WindowSummary s = opt.optimize(kfs, pts);
  const PoseErrors after = pose_errors(w.keyframes, kfs);
  std::cout << "[measure] points " << s.active_points << " temporal " << s.temporal_blocks
            << " stereo " << s.stereo_blocks << " iterations " << s.iterations << " "
            << s.solve_ms << " ms; pose error before " << before.max_translation_m << " m "
            << before.max_rotation_deg << " deg, after " << after.max_translation_m << " m "
            << after.max_rotation_deg << " deg; median rho error " << median_rho_error(w.points, pts)
            << "; new outliers " << s.new_outliers << "\n" << s.message << "\n";
  ASSERT_TRUE(s.ok);
  EXPECT_GT(s.stereo_blocks, 0);
  EXPECT_LT(after.max_translation_m, 0.005);
  EXPECT_LT(after.max_rotation_deg, 0.05);
  EXPECT_LT(median_rho_error(w.points, pts), 0.01);
  EXPECT_LT(s.new_outliers, static_cast<int>(pts.size() / 50));
}

INSTANTIATE_TEST_SUITE_P(Images, ConvergenceTest,
                         ::testing::Combine(::testing::Values(false, true), ::testing::Values("native", "ceres")),
                         [](const auto& info) {
                           return std::string(std::get<0>(info.param) ? "Vignetted" : "Flat") + "_" +
                                  std::get<1>(info.param);
                         });

// The window tests that hold for either solver.
class SolverTest : public ::testing::TestWithParam<std::string> {
 protected:
  WindowOptions options() const {
    WindowOptions o;
    o.solver = GetParam();
    return o;
  }
};

TEST_P(SolverTest, BudgetIsSharedByHostKeyframes) {
  SyntheticWindow w = make_window(3);
  std::vector<WindowKeyframe> kfs = w.keyframes;
  std::vector<WindowPoint> pts = w.points;
  WindowOptions o = options();
  o.max_iterations = 1;
  o.max_points_per_camera = 60;
  WindowOptimizer opt(w.rig, o);
  opt.optimize(kfs, pts);
  std::map<std::pair<int64_t, int>, int> active;
  for (const WindowPoint& p : pts) active[{p.host_keyframe_id, p.host_camera}] += p.active;
  // 20 budgeted per (keyframe, camera); a budgeted point without any visible target is inactive.
  for (const WindowKeyframe& kf : kfs)
    for (int c = 0; c < 2; ++c) {
      EXPECT_LE((active[{kf.id, c}]), 20) << kf.id << " cam " << c;
      EXPECT_GE((active[{kf.id, c}]), 17) << kf.id << " cam " << c;
    }
}

TEST_P(SolverTest, MarginalizedWindowStaysAtGroundTruth) {
  // Optimise, marginalise the oldest keyframe, perturb the rest again and re-optimise: the prior
  // must keep the gauge (nothing fixed any more) and must not pull the solution off.
  SyntheticWindow w = make_window(4);
  std::vector<WindowKeyframe> kfs = w.keyframes;
  std::vector<WindowPoint> pts = w.points;
  WindowOptions o = options();
  o.max_iterations = 10;
  o.max_points_per_camera = 2000;
  WindowOptimizer opt(w.rig, o);
  ASSERT_TRUE(opt.optimize(kfs, pts).ok);
  const MarginalizationSummary m = opt.marginalize(100, kfs, pts);
  ASSERT_TRUE(opt.has_prior());
  EXPECT_EQ(kfs.size(), 3u);
  EXPECT_GT(m.removed_points, 0);
  EXPECT_GT(m.dropped_residuals, 0);
  EXPECT_GE(m.prior_rank, 6);
  // The prior's information is positive semi-definite and constrains every kept pose.
  const Eigen::MatrixXd S = opt.prior().J.transpose() * opt.prior().J;
  EXPECT_GE(Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(S).eigenvalues().minCoeff(), -1e-6 * S.norm());
  for (const WindowKeyframe& kf : kfs) EXPECT_GE(opt.prior().find(PriorBlock::Kind::kPose, kf.id, -1), 0);
  std::vector<WindowKeyframe> truth(w.keyframes.begin() + 1, w.keyframes.end());
  // Perturb every remaining keyframe, including the new first one (no longer held fixed).
  std::mt19937 rng(9);
  std::normal_distribution<double> n(0.0, 1.0);
  for (WindowKeyframe& kf : kfs) {
    Vec6 d;
    for (int i = 0; i < 3; ++i) d(i) = 0.02 * n(rng);
    for (int i = 3; i < 6; ++i) d(i) = 0.3 * M_PI / 180.0 * n(rng);
    kf.T_world_body = SE3::exp(d) * kf.T_world_body;
  }
  const WindowSummary s = opt.optimize(kfs, pts);
  const PoseErrors after = pose_errors(truth, kfs);
  std::cout << "[measure] after marginalisation: prior rank " << m.prior_rank << "/" << m.prior_size
            << ", pose error " << after.max_translation_m << " m " << after.max_rotation_deg << " deg\n";
  ASSERT_TRUE(s.ok);
  EXPECT_LT(after.max_translation_m, 0.005);
  EXPECT_LT(after.max_rotation_deg, 0.05);
}

TEST_P(SolverTest, SecondMarginalizationKeepsFirstEstimates) {
  // Two marginalisations in a row: states already in the prior keep their linearisation point
  // (first estimate) while the window moves on, and the window still converges to the truth.
  SyntheticWindow w = make_window(4);
  std::vector<WindowKeyframe> kfs = w.keyframes;
  std::vector<WindowPoint> pts = w.points;
  WindowOptions o = options();
  o.max_iterations = 8;
  o.max_points_per_camera = 2000;
  WindowOptimizer opt(w.rig, o);
  ASSERT_TRUE(opt.optimize(kfs, pts).ok);
  opt.marginalize(100, kfs, pts);
  const MarginalizationPrior first = opt.prior();
  const int i102 = first.find(PriorBlock::Kind::kPose, 102, -1);
  ASSERT_GE(i102, 0);
  // Move kf 102 a little so the current estimate differs from its first estimate.
  Vec6 d;
  d << 0.004, -0.003, 0.002, 0.0005, 0.0003, -0.0004;
  kfs[1].T_world_body = SE3::exp(d) * kfs[1].T_world_body;
  ASSERT_EQ(kfs[1].id, 102);
  ASSERT_TRUE(opt.optimize(kfs, pts).ok);
  opt.marginalize(101, kfs, pts);
  const MarginalizationPrior& second = opt.prior();
  ASSERT_EQ(opt.prior().find(PriorBlock::Kind::kPose, 101, -1), -1);
  const int j102 = second.find(PriorBlock::Kind::kPose, 102, -1);
  ASSERT_GE(j102, 0);
  EXPECT_EQ(second.blocks[j102].x0, first.blocks[i102].x0);
  // kf 103 (seen by the points of both marginalised keyframes) stays in the prior.
  EXPECT_GE(second.find(PriorBlock::Kind::kPose, 103, -1), 0);
  std::vector<WindowKeyframe> truth(w.keyframes.begin() + 2, w.keyframes.end());
  const WindowSummary s = opt.optimize(kfs, pts);
  const PoseErrors after = pose_errors(truth, kfs);
  std::cout << "[measure] after two marginalisations: pose error " << after.max_translation_m << " m "
            << after.max_rotation_deg << " deg\n";
  ASSERT_TRUE(s.ok);
  EXPECT_LT(after.max_translation_m, 0.005);
  EXPECT_LT(after.max_rotation_deg, 0.05);
}

INSTANTIATE_TEST_SUITE_P(Solver, SolverTest, ::testing::Values("native", "ceres"),
                         [](const auto& info) { return info.param; });

}  // namespace
}  // namespace mcvo::vo
