// Agreement of the native window solver with the Ceres reference on the same windows: cost and
// gradient, the Gauss-Newton step, the converged state and the marginalisation prior, for flat and
// vignetted images and every illumination model; and the native result is the same for any
// thread count.
#include "vo/mapping/native_solver.hpp"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cstring>
#include <iostream>
#include <random>

#include "vo/mapping/se3_manifold.hpp"
#include "vo/mapping/window_test_support.hpp"

namespace mcvo::vo {
namespace {

using namespace mcvo::vo::testing;

enum class Light { kNone, kExposure, kLampAtCamera, kRigLamps };

struct Case {
  SyntheticWindow w;
  WindowOptions o;
  std::vector<WindowKeyframe> kfs;  // perturbed
  std::vector<WindowPoint> pts;
};

// A window of `num_keyframes`, perturbed (poses, rho, and the affine pairs of the later
// keyframes), with the illumination model of `light`.
Case make_case(Light light, bool vignetted, int num_keyframes = 3) {
  Case c;
  c.w = make_window(num_keyframes);
  if (vignetted) vignette(&c.w);
  c.o.max_points_per_camera = 400;
  c.o.use_exposure = light == Light::kExposure;
  c.o.active_illumination = light == Light::kLampAtCamera || light == Light::kRigLamps;
  if (light == Light::kExposure) {
    // Exposure times that differ per keyframe and camera; the images follow them.
    for (size_t k = 0; k < c.w.keyframes.size(); ++k)
      for (int cam = 0; cam < c.w.rig.size(); ++cam) {
        const double t = 0.01 * (1.0 + 0.15 * k - 0.1 * cam);
        c.w.keyframes[k].images[cam] *= t / c.w.keyframes[k].exposure_s[cam];
        c.w.keyframes[k].exposure_s[cam] = t;
      }
  }
  if (light == Light::kRigLamps)
    c.w.rig.illuminators = {
        {Vec3(0.2, 0.1, 0.3), Vec3(1, 0.2, -0.1).normalized(), 60, std::cos(0.2), std::cos(0.6)},
        {Vec3(0, 0, 1.0), Vec3::UnitX(), 10, -1, -1}};
  c.kfs = c.w.keyframes;
  c.pts = c.w.points;
  perturb(c.kfs, c.pts, 17);
  for (size_t k = 1; k < c.kfs.size(); ++k)
    for (AffineBrightness& ab : c.kfs[k].affine) ab = {0.01 * double(k), -0.5 * double(k)};
  return c;
}

WindowOptions with_solver(WindowOptions o, const std::string& solver) {
  o.solver = solver;
  return o;
}

// Infinity norms.
double inf(const Eigen::VectorXd& v) { return v.cwiseAbs().maxCoeff(); }

void expect_same_layout(const WindowLinearization& n, const WindowLinearization& c) {
  EXPECT_EQ(n.pose_blocks, c.pose_blocks);
  EXPECT_EQ(n.affine_blocks, c.affine_blocks);
  EXPECT_EQ(n.points, c.points);
  EXPECT_EQ(n.num_camera_coordinates, c.num_camera_coordinates);
  ASSERT_EQ(n.gradient.size(), c.gradient.size());
}

// Cost, gradient and Gauss-Newton step of both solvers at the same state. Tolerances: the two
// evaluate every block with the same code and differ only in the order of summation, so cost and
// gradient agree to rounding (double, ~1e4 summands: 1e-10 of the largest entry leaves a wide
// margin); the steps come from different factorisations (sparse LDL^T of the full J^T J vs. Schur
// + Cholesky), whose rounding is amplified by the condition number of J^T J (measured up to ~1e7
// here), so 1e-6 of the step's norm.
void expect_linearizations_agree(const WindowOptimizer& native, const WindowOptimizer& ceres,
                                 const std::vector<WindowKeyframe>& kfs, const std::vector<WindowPoint>& pts) {
  ASSERT_EQ(native.options().solver, "native");
  ASSERT_EQ(ceres.options().solver, "ceres");
  const WindowLinearization n = native.linearize(kfs, pts), c = ceres.linearize(kfs, pts);
  expect_same_layout(n, c);
  ASSERT_GT(c.points.size(), 50u);
  EXPECT_NEAR(n.cost, c.cost, 1e-10 * c.cost);
  const double g_err = inf(n.gradient - c.gradient) / inf(c.gradient);
  EXPECT_LT(g_err, 1e-10);
  ASSERT_EQ(n.gauss_newton_step.size(), c.gauss_newton_step.size());
  ASSERT_GT(c.gauss_newton_step.size(), 0);
  const int m = c.num_camera_coordinates;
  const double step_err = (n.gauss_newton_step - c.gauss_newton_step).norm() / c.gauss_newton_step.norm();
  const double cam_err = (n.gauss_newton_step.head(m) - c.gauss_newton_step.head(m)).norm() /
                         c.gauss_newton_step.head(m).norm();
  std::cout << "[measure] " << c.points.size() << " points, " << m << " camera coordinates: cost " << c.cost
            << " (native - ceres " << n.cost - c.cost << "), gradient rel. error " << g_err
            << ", Gauss-Newton step rel. error " << step_err << " (camera part " << cam_err << ")\n";
  EXPECT_LT(step_err, 1e-6);
  EXPECT_LT(cam_err, 1e-6);
}

class AgreementTest : public ::testing::TestWithParam<std::tuple<Light, bool>> {};

TEST_P(AgreementTest, CostGradientAndGaussNewtonStep) {
  const auto [light, vignetted] = GetParam();
  const Case c = make_case(light, vignetted);
  expect_linearizations_agree(WindowOptimizer(c.w.rig, with_solver(c.o, "native")),
                              WindowOptimizer(c.w.rig, with_solver(c.o, "ceres")), c.kfs, c.pts);
}

// Both solvers run to convergence from the same start. Each stops near a minimum; how near is
// what its Gauss-Newton step at the end (on the blocks of the solve) says, so the two states may
// differ by at most the sum of their remaining steps (a factor 2 for the linearisation) plus a
// floor at rounding, and their costs by the gains those steps predict. The window is first brought
// near its minimum (outliers flagged), then moved a little, so that LM converges within the
// iteration limit.
TEST_P(AgreementTest, ConvergedState) {
  const auto [light, vignetted] = GetParam();
  Case c = make_case(light, vignetted);
  WindowOptions o = c.o;
  o.max_iterations = 60;
  o.function_tolerance = 1e-14;
  ASSERT_TRUE(WindowOptimizer(c.w.rig, with_solver(o, "ceres")).optimize(c.kfs, c.pts).ok);
  std::mt19937 rng(3);
  std::normal_distribution<double> n01(0.0, 1.0);
  for (size_t k = 1; k < c.kfs.size(); ++k) {
    Vec6 d;
    for (int i = 0; i < 3; ++i) d(i) = 0.003 * n01(rng);
    for (int i = 3; i < 6; ++i) d(i) = 0.03 * M_PI / 180.0 * n01(rng);
    c.kfs[k].T_world_body = SE3::exp(d) * c.kfs[k].T_world_body;
  }
  for (WindowPoint& p : c.pts) p.rho *= 1.0 + 0.01 * n01(rng);
  std::vector<WindowKeyframe> kn = c.kfs, kc = c.kfs;
  std::vector<WindowPoint> pn = c.pts, pc = c.pts;
  WindowOptimizer native(c.w.rig, with_solver(o, "native")), ceres(c.w.rig, with_solver(o, "ceres"));
  const WindowSummary sn = native.optimize(kn, pn), sc = ceres.optimize(kc, pc);
  ASSERT_TRUE(sn.ok);
  ASSERT_TRUE(sc.ok);
  EXPECT_EQ(sn.active_points, sc.active_points);
  EXPECT_EQ(sn.temporal_blocks, sc.temporal_blocks);
  EXPECT_EQ(sn.stereo_blocks, sc.stereo_blocks);
  EXPECT_NEAR(sn.initial_cost, sc.initial_cost, 1e-10 * sc.initial_cost);
  // Outlier decisions follow from the same residuals.
  for (size_t p = 0; p < pn.size(); ++p) {
    EXPECT_EQ(pn[p].active, pc[p].active) << p;
    EXPECT_EQ(pn[p].num_residuals, pc[p].num_residuals) << p;
    EXPECT_EQ(pn[p].outlier, pc[p].outlier) << p;
  }
  // The remaining Gauss-Newton steps at the two solutions, on the blocks of the solve.
  const WindowOptimizer reference(c.w.rig, with_solver(o, "ceres"));
  const WindowLinearization ln = reference.linearize(c.kfs, c.pts, kn, pn);
  const WindowLinearization lc = reference.linearize(c.kfs, c.pts, kc, pc);
  ASSERT_EQ(ln.residual_blocks, sc.temporal_blocks + sc.stereo_blocks);
  ASSERT_EQ(lc.residual_blocks, sc.temporal_blocks + sc.stereo_blocks);
  ASSERT_EQ(ln.pose_blocks, lc.pose_blocks);
  ASSERT_EQ(ln.points, lc.points);
  double max_t = 0, max_r = 0, max_t_bound = 0, max_rho_rel = 0;
  for (size_t q = 0; q < lc.pose_blocks.size(); ++q) {
    const int k = lc.pose_blocks[q];
    const Vec6 d = (kn[k].T_world_body * kc[k].T_world_body.inverse()).log();
    const Vec6 bound = 2.0 * (ln.gauss_newton_step.segment<6>(6 * q).cwiseAbs() +
                              lc.gauss_newton_step.segment<6>(6 * q).cwiseAbs()) +
                       Vec6::Constant(1e-9);
    for (int i = 0; i < 6; ++i) EXPECT_LE(std::abs(d(i)), bound(i)) << "keyframe " << k << " coordinate " << i;
    max_t = std::max(max_t, d.head<3>().norm());
    max_r = std::max(max_r, d.tail<3>().norm());
    max_t_bound = std::max(max_t_bound, bound.head<3>().norm());
  }
  for (size_t q = 0; q < lc.affine_blocks.size(); ++q) {
    const auto [k, cam] = lc.affine_blocks[q];
    const int off = 6 * static_cast<int>(lc.pose_blocks.size()) + 2 * static_cast<int>(q);
    const double da = kn[k].affine[cam].a - kc[k].affine[cam].a, db = kn[k].affine[cam].b - kc[k].affine[cam].b;
    EXPECT_LE(std::abs(da), 2.0 * (std::abs(ln.gauss_newton_step(off)) + std::abs(lc.gauss_newton_step(off))) + 1e-9);
    EXPECT_LE(std::abs(db),
              2.0 * (std::abs(ln.gauss_newton_step(off + 1)) + std::abs(lc.gauss_newton_step(off + 1))) + 1e-9);
  }
  int rho_checked = 0;
  for (size_t q = 0; q < lc.points.size(); ++q) {
    const int p = lc.points[q];
    const int off = lc.num_camera_coordinates + static_cast<int>(q);
    const double d = pn[p].rho - pc[p].rho;
    EXPECT_LE(std::abs(d),
              2.0 * (std::abs(ln.gauss_newton_step(off)) + std::abs(lc.gauss_newton_step(off))) + 1e-9 * pc[p].rho)
        << "point " << p;
    max_rho_rel = std::max(max_rho_rel, std::abs(d) / pc[p].rho);
    ++rho_checked;
  }
  EXPECT_GT(rho_checked, 50);
  // The costs differ by at most what the remaining steps would still gain (the Gauss-Newton model's
  // decrease -g.d/2 at each state), plus rounding.
  const double gain = -0.5 * ln.gradient.dot(ln.gauss_newton_step) - 0.5 * lc.gradient.dot(lc.gauss_newton_step);
  EXPECT_NEAR(sn.final_cost, ln.cost, 1e-10 * ln.cost);
  EXPECT_LE(std::abs(sn.final_cost - sc.final_cost), 2.0 * gain + 1e-10 * sc.final_cost);
  std::cout << "[measure] converged: native " << sn.iterations << " iterations, cost " << sn.final_cost
            << "; ceres " << sc.iterations << ", cost " << sc.final_cost << "; max pose difference " << max_t
            << " m " << max_r * 180 / M_PI << " deg (bound " << max_t_bound << " m), max rho rel. difference "
            << max_rho_rel << "; cost difference " << sn.final_cost - sc.final_cost << " (remaining gain " << gain
            << ")\n"
            << sn.message << "\n"
            << sc.message << "\n";
}

INSTANTIATE_TEST_SUITE_P(Illumination, AgreementTest,
                         ::testing::Combine(::testing::Values(Light::kNone, Light::kExposure, Light::kLampAtCamera,
                                                              Light::kRigLamps),
                                            ::testing::Values(false, true)),
                         [](const auto& info) {
                           const Light l = std::get<0>(info.param);
                           return std::string(l == Light::kNone           ? "Passive"
                                              : l == Light::kExposure     ? "Exposure"
                                              : l == Light::kLampAtCamera ? "ActiveLamp"
                                                                          : "RigLamps") +
                                  (std::get<1>(info.param) ? "Vignetted" : "Flat");
                         });

// S = J^T J and g = J^T r0 of a prior (its square root is unique only up to a rotation).
std::pair<Eigen::MatrixXd, Eigen::VectorXd> information(const MarginalizationPrior& p) {
  return {p.J.transpose() * p.J, p.J.transpose() * p.r0};
}

void expect_priors_equal(const MarginalizationPrior& a, const MarginalizationPrior& b) {
  ASSERT_EQ(a.blocks.size(), b.blocks.size());
  for (size_t i = 0; i < a.blocks.size(); ++i) {
    EXPECT_EQ(a.blocks[i].kind, b.blocks[i].kind);
    EXPECT_EQ(a.blocks[i].keyframe_id, b.blocks[i].keyframe_id);
    EXPECT_EQ(a.blocks[i].camera, b.blocks[i].camera);
    EXPECT_EQ(a.blocks[i].x0, b.blocks[i].x0);
  }
  EXPECT_EQ(a.J.rows(), b.J.rows());
  const auto [Sa, ga] = information(a);
  const auto [Sb, gb] = information(b);
  // Same blocks accumulated in another order; the eigen-decomposition of the Schur complement and
  // the square root then see rounding-level differences: 1e-9 of the largest entry.
  const double s_err = (Sa - Sb).cwiseAbs().maxCoeff() / Sb.cwiseAbs().maxCoeff();
  const double g_err = (ga - gb).cwiseAbs().maxCoeff() / std::max(gb.cwiseAbs().maxCoeff(), 1e-300);
  std::cout << "[measure] prior " << a.J.rows() << "x" << a.J.cols() << ": information rel. difference " << s_err
            << ", gradient " << g_err << "\n";
  EXPECT_LT(s_err, 1e-9);
  EXPECT_LT(g_err, 1e-9);
}

class MarginalizationAgreementTest : public ::testing::TestWithParam<std::tuple<Light, bool>> {};

// Two marginalisations in a row on the native and the Ceres path, each from the same state and
// prior, give the same priors; with a prior present the linearisations agree as well.
TEST_P(MarginalizationAgreementTest, SamePriorsAndLinearizationWithPrior) {
  const auto [light, vignetted] = GetParam();
  Case c = make_case(light, vignetted, 4);
  WindowOptions o = c.o;
  o.max_iterations = 3;
  WindowOptimizer ceres(c.w.rig, with_solver(o, "ceres"));
  ASSERT_TRUE(ceres.optimize(c.kfs, c.pts).ok);
  auto native_copy = [&] {
    WindowOptimizer n = ceres;  // same prior
    n.set_solver("native");
    return n;
  };
  for (const int64_t leaving : {100, 101}) {
    WindowOptimizer native = native_copy();
    std::vector<WindowKeyframe> kn = c.kfs;
    std::vector<WindowPoint> pn = c.pts;
    const MarginalizationSummary mn = native.marginalize(leaving, kn, pn);
    const MarginalizationSummary mc = ceres.marginalize(leaving, c.kfs, c.pts);
    EXPECT_EQ(mn.removed_points, mc.removed_points);
    EXPECT_EQ(mn.dropped_residuals, mc.dropped_residuals);
    EXPECT_EQ(mn.prior_size, mc.prior_size);
    EXPECT_EQ(mn.prior_rank, mc.prior_rank);
    EXPECT_EQ(pn.size(), c.pts.size());
    expect_priors_equal(native.prior(), ceres.prior());
    // Away from the prior's linearisation point, with its terms in the cost.
    perturb(c.kfs, c.pts, 23 + static_cast<uint32_t>(leaving));
    expect_linearizations_agree(native_copy(), ceres, c.kfs, c.pts);
    ASSERT_TRUE(ceres.optimize(c.kfs, c.pts).ok);
  }
}

INSTANTIATE_TEST_SUITE_P(Illumination, MarginalizationAgreementTest,
                         ::testing::Combine(::testing::Values(Light::kNone, Light::kExposure, Light::kLampAtCamera,
                                                              Light::kRigLamps),
                                            ::testing::Values(false, true)),
                         [](const auto& info) {
                           const Light l = std::get<0>(info.param);
                           return std::string(l == Light::kNone           ? "Passive"
                                              : l == Light::kExposure     ? "Exposure"
                                              : l == Light::kLampAtCamera ? "ActiveLamp"
                                                                          : "RigLamps") +
                                  (std::get<1>(info.param) ? "Vignetted" : "Flat");
                         });

// Fixed chunks summed in a fixed order: one thread and two give the same bits, through an
// optimisation, a marginalisation and an optimisation with the prior.
TEST(NativeSolver, ThreadCountDoesNotChangeTheResult) {
  Case c = make_case(Light::kExposure, true, 4);
  c.o.max_points_per_camera = 2000;
  std::vector<WindowKeyframe> k1 = c.kfs, k2 = c.kfs;
  std::vector<WindowPoint> p1 = c.pts, p2 = c.pts;
  WindowOptions o1 = c.o, o2 = c.o;
  o1.num_threads = 1;
  o2.num_threads = 2;
  WindowOptimizer a(c.w.rig, o1), b(c.w.rig, o2);
  auto same_bits = [](double x, double y) { return std::memcmp(&x, &y, sizeof x) == 0; };
  auto expect_identical = [&](const WindowSummary& sa, const WindowSummary& sb) {
    EXPECT_TRUE(same_bits(sa.final_cost, sb.final_cost)) << sa.final_cost << " " << sb.final_cost;
    EXPECT_EQ(sa.iterations, sb.iterations);
    EXPECT_EQ(sa.new_outliers, sb.new_outliers);
    ASSERT_EQ(k1.size(), k2.size());
    for (size_t k = 0; k < k1.size(); ++k) {
      double x[7], y[7];
      pose_to_params(k1[k].T_world_body, x);
      pose_to_params(k2[k].T_world_body, y);
      EXPECT_EQ(std::memcmp(x, y, sizeof x), 0) << "keyframe " << k;
      for (size_t cam = 0; cam < k1[k].affine.size(); ++cam)
        EXPECT_TRUE(same_bits(k1[k].affine[cam].a, k2[k].affine[cam].a) &&
                    same_bits(k1[k].affine[cam].b, k2[k].affine[cam].b));
    }
    ASSERT_EQ(p1.size(), p2.size());
    int differ = 0;
    for (size_t p = 0; p < p1.size(); ++p)
      differ += !same_bits(p1[p].rho, p2[p].rho) || !same_bits(p1[p].rms, p2[p].rms) || p1[p].outlier != p2[p].outlier;
    EXPECT_EQ(differ, 0);
  };
  const WindowSummary s1 = a.optimize(k1, p1), s2 = b.optimize(k2, p2);
  ASSERT_TRUE(s1.ok);
  ASSERT_GT(s1.active_points, 10 * detail::NativeWindow::kChunkPoints);
  expect_identical(s1, s2);
  a.marginalize(100, k1, p1);
  b.marginalize(100, k2, p2);
  ASSERT_EQ(a.prior().J.size(), b.prior().J.size());
  EXPECT_EQ(std::memcmp(a.prior().J.data(), b.prior().J.data(), sizeof(double) * a.prior().J.size()), 0);
  EXPECT_EQ(std::memcmp(a.prior().r0.data(), b.prior().r0.data(), sizeof(double) * a.prior().r0.size()), 0);
  perturb(k1, p1, 31);
  perturb(k2, p2, 31);
  expect_identical(a.optimize(k1, p1), b.optimize(k2, p2));
}

}  // namespace
}  // namespace mcvo::vo
