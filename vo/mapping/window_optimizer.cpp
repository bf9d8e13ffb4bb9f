#include "vo/mapping/window_optimizer.hpp"

#include <ceres/ceres.h>

#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>
#include <stdexcept>

#include "vo/mapping/se3_manifold.hpp"
#include "vo/mapping/window_internal.hpp"

namespace mcvo::vo {

std::string WindowOptions::check() const {
  if (max_iterations < 1 || max_iterations > 1000) return "window.max_iterations must be in [1, 1000]";
  if (num_threads < 1 || num_threads > 64) return "window.num_threads must be in [1, 64]";
  if (linear_solver != "dense_schur" && linear_solver != "sparse_schur")
    return "window.linear_solver must be dense_schur or sparse_schur";
  if (!(huber > 0)) return "window.huber must be > 0";
  if (!(gradient_c > 0)) return "window.gradient_c must be > 0";
  if (!(outlier_threshold > 0)) return "window.outlier_threshold must be > 0";
  if (max_points_per_camera < 1) return "window.max_points_per_camera must be >= 1";
  if (!(image_margin >= kPatternRadius + 1)) return "window.image_margin must be >= 3";
  if (!(affine_a_sigma > 0)) return "window.affine_a_sigma must be > 0";
  if (!(affine_b_sigma > 0)) return "window.affine_b_sigma must be > 0";
  if (!(min_rho >= 0)) return "window.min_rho must be >= 0";
  if (!(gauge_sigma > 0)) return "window.gauge_sigma must be > 0";
  if (!(eigen_floor > 0 && eigen_floor < 1e-3)) return "window.eigen_floor must be in (0, 1e-3)";
  if (solver != "native" && solver != "ceres") return "window.solver must be native or ceres";
  if (!(function_tolerance > 0 && function_tolerance < 1)) return "window.function_tolerance must be in (0, 1)";
  return {};
}

// ---------------------------------------------------------------------------------------------
// Photometric term

bool PhotometricTerm::init(const cv::Mat& host_image, const cv::Mat* host_vignetting, const Camera& host_camera,
                           const Vec2& uv, double c) {
  if (!host_camera.unproject(uv, &bearing)) return false;
  PatternVignetting vh;
  if (!sample_vignetting(host_vignetting, uv.x(), uv.y(), &vh)) return false;
  for (int k = 0; k < kPatternSize; ++k) host_inverse_vignetting[k] = 1.0 / vh.v[k];
  for (int k = 0; k < kPatternSize; ++k) {
    float v, du, dv;
    if (!sample_bilinear(host_image, uv.x() + kPattern[k][0], uv.y() + kPattern[k][1], &v, &du, &dv))
      return false;
    host_intensity[k] = v;
    sqrt_weight[k] = std::sqrt(c * c / (c * c + double(du) * du + double(dv) * dv));
  }
  return true;
}

bool PhotometricTerm::evaluate(const Vec3& X, double rho, const double* ab_h, const double* ab_t,
                               double* residuals, double* d_r_d_X, double* d_r_d_rho, double* d_r_d_ab_host,
                               double* d_r_d_ab_target) const {
  Vec2 uv;
  Mat23 d_uv_d_X;
  if (!target_camera->project(X, &uv, &d_uv_d_X) || !target_camera->in_image(uv, margin))
    return false;
  const double s = exposure_ratio * std::exp(ab_t[0] - ab_h[0]);
  // The rig's own light: with its lamps known, g = E_t / E_h of the lamps' irradiance at the
  // point (normal unknown: cosines 1), which depends on the metric point, i.e. on X and rho;
  // without them a lamp at the camera centre, irradiance ~ 1/d^2, so g = (d_host/d_target)^2 =
  // 1/|X|^2 (X is rho times the point).
  double g = 1.0, d_g_d_rho = 0.0;
  Eigen::RowVector3d d_g_d_X = Eigen::RowVector3d::Zero();
  if (active_illumination && target_lamps && !target_lamps->empty() && host_lamps) {
    if (!(rho > 0)) return false;
    Eigen::RowVector3d d_Et_d_P, d_Eh_d_P;
    const Vec3 P_h = bearing / rho;
    const double E_h = lamp_irradiance(*host_lamps, P_h, Vec3::Zero(), &d_Eh_d_P);
    if (!(E_h > 0)) return false;
    const double E_t = lamp_irradiance(*target_lamps, X / rho, Vec3::Zero(), &d_Et_d_P);
    g = E_t / E_h;
    d_g_d_X = d_Et_d_P / (rho * E_h);
    // P_t = X / rho and P_h = f / rho: d/d rho = -P / rho.
    d_g_d_rho = (-d_Et_d_P.dot(X / rho) / rho - g * (-d_Eh_d_P.dot(P_h) / rho)) / E_h;
  } else if (active_illumination) {
    const double n2 = X.squaredNorm();
    g = 1.0 / n2;
    d_g_d_X = -2.0 * X.transpose() / (n2 * n2);
  }
  // Vignetting: (I_t - b_t) / V_t = s g (I_h - b_h) / V_h.
  PatternVignetting vt;
  if (!sample_vignetting_linear(target_vignetting, uv.x(), uv.y(), &vt)) return false;
  PatternSamples target;
  if (!sample_pattern(*target_image, uv.x(), uv.y(), &target, d_r_d_X != nullptr)) return false;
  for (int k = 0; k < kPatternSize; ++k) {
    const float v = target.v[k], du = target.du[k], dv = target.dv[k];
    const double w = sqrt_weight[k];
    const double radiance = (host_intensity[k] - ab_h[1]) * host_inverse_vignetting[k];
    const double h = radiance * vt.v[k];
    // The sensor clips at the white level, and so does the prediction: beyond it the residual
    // no longer depends on the brightness model (only on where the point lands).
    const bool clipped = ab_t[1] + s * g * h > white_level;
    residuals[k] = w * (v - (clipped ? white_level : ab_t[1] + s * g * h));
    const double m = clipped ? 0.0 : 1.0;
    if (d_r_d_X) {
      const Eigen::RowVector2d d_r_d_uv(du - m * s * g * radiance * vt.d_v_du[k],
                                        dv - m * s * g * radiance * vt.d_v_dv[k]);
      const Eigen::RowVector3d row = w * (d_r_d_uv * d_uv_d_X - m * s * h * d_g_d_X);
      d_r_d_X[3 * k] = row(0);
      d_r_d_X[3 * k + 1] = row(1);
      d_r_d_X[3 * k + 2] = row(2);
    }
    if (d_r_d_rho) d_r_d_rho[k] = -m * w * s * h * d_g_d_rho;
    if (d_r_d_ab_host) {
      d_r_d_ab_host[2 * k] = m * w * s * g * h;
      d_r_d_ab_host[2 * k + 1] = m * w * s * g * host_inverse_vignetting[k] * vt.v[k];
    }
    if (d_r_d_ab_target) {
      d_r_d_ab_target[2 * k] = -m * w * s * g * h;
      d_r_d_ab_target[2 * k + 1] = -m * w;
    }
  }
  return true;
}


namespace detail {

WindowState::WindowState(const std::vector<WindowKeyframe>& kfs, const std::vector<WindowPoint>& pts, int C)
    : K_(static_cast<int>(kfs.size())), C_(C), blocks_(static_cast<size_t>(K_) * (7 + 2 * C), 0.0) {
  for (int k = 0; k < K_; ++k) {
    if (!index.emplace(kfs[k].id, k).second)
      throw std::invalid_argument("window: duplicate keyframe id " + std::to_string(kfs[k].id));
    if (static_cast<int>(kfs[k].images.size()) != C)
      throw std::invalid_argument("window: keyframe " + std::to_string(kfs[k].id) +
                                  " needs one image per rig camera");
    pose_to_params(kfs[k].T_world_body, pose(k));
    for (int c = 0; c < C && c < static_cast<int>(kfs[k].affine.size()); ++c) {
      affine(k, c)[0] = kfs[k].affine[c].a;
      affine(k, c)[1] = kfs[k].affine[c].b;
    }
  }
  rho.reserve(pts.size());
  for (const WindowPoint& p : pts) rho.push_back(p.rho);
}

double exposure_ratio(const WindowKeyframe& host, int hc, const WindowKeyframe& target, int tc,
                      bool use) {
  if (!use) return 1.0;
  const double th = hc < static_cast<int>(host.exposure_s.size()) ? host.exposure_s[hc] : 0.0;
  const double tt = tc < static_cast<int>(target.exposure_s.size()) ? target.exposure_s[tc] : 0.0;
  return th > 0 && tt > 0 ? tt / th : 1.0;
}

const cv::Mat* vignetting_of(const WindowKeyframe& kf, int cam) {
  return cam < static_cast<int>(kf.vignetting.size()) && !kf.vignetting[cam].empty() ? &kf.vignetting[cam] : nullptr;
}

// Builds the targets of a point at the current estimate (only targets it projects into).
std::vector<PointTarget> build_point_targets(const Rig& rig, const WindowOptions& o,
                                             const std::vector<std::vector<CameraLamp>>& lamps,
                                             const std::vector<WindowKeyframe>& kfs, const WindowState& st, int h,
                                             int i, const Vec2& uv, double rho) {
  std::vector<PointTarget> out;
  PhotometricTerm base;
  base.margin = kPatternRadius + 1.0;  // evaluation only needs the pattern sampleable
  base.active_illumination = o.active_illumination;
  base.white_level = o.white_level;
  base.host_lamps = &lamps[i];
  const Camera& host_cam = rig.cameras[i].camera;
  if (!host_cam.in_image(uv, o.image_margin)) return out;
  if (!base.init(kfs[h].images[i], vignetting_of(kfs[h], i), host_cam, uv, o.gradient_c)) return out;
  if (!(rho > 0) || !std::isfinite(rho)) return out;
  const SE3 T_wh = pose_from_params(st.pose(h));
  for (size_t t = 0; t < kfs.size(); ++t) {
    for (int j = 0; j < rig.size(); ++j) {
      if (static_cast<int>(t) == h && j == i) continue;
      const bool stereo = static_cast<int>(t) == h;
      if (stereo && !o.use_static_stereo) continue;
      if (kfs[t].images[j].empty()) continue;
      PhotometricTerm term = base;
      term.target_image = &kfs[t].images[j];
      term.target_vignetting = vignetting_of(kfs[t], j);
      term.target_camera = &rig.cameras[j].camera;
      term.target_lamps = &lamps[j];
      term.exposure_ratio = exposure_ratio(kfs[h], i, kfs[t], j, o.use_exposure);
      // Keep only targets the point projects into now.
      const SE3 T_wt = pose_from_params(st.pose(t));
      const SE3 T_ct_ch = rig.cameras[j].T_body_cam.inverse() * T_wt.inverse() * T_wh *
                          rig.cameras[i].T_body_cam;
      const Vec3 X = T_ct_ch.rotation() * base.bearing + T_ct_ch.translation() * rho;
      Vec2 q;
      if (!term.target_camera->project_to_image(X, &q, o.image_margin)) continue;
      double r[kPatternSize];
      if (!term.evaluate(X, rho, st.affine(h, i), st.affine(t, j), r, nullptr, nullptr, nullptr, nullptr))
        continue;
      PointTarget pt;
      pt.target_kf = static_cast<int>(t);
      pt.target_cam = j;
      pt.stereo = stereo;
      pt.term = term;
      out.push_back(std::move(pt));
    }
  }
  return out;
}

// Points inside the per-camera budget, not outliers, hosted in the window. The budget is shared
// fairly between host keyframes (round robin in input order), so a new keyframe's points are not
// starved by older ones.
std::vector<int> select_points(const WindowOptions& o, const WindowState& st,
                               const std::vector<WindowPoint>& pts, int C) {
  const int K = st.num_keyframes();
  std::vector<std::vector<std::vector<int>>> cand(C, std::vector<std::vector<int>>(K));
  for (size_t p = 0; p < pts.size(); ++p) {
    const WindowPoint& wp = pts[p];
    if (wp.outlier || wp.host_camera < 0 || wp.host_camera >= C) continue;
    const auto it = st.index.find(wp.host_keyframe_id);
    if (it == st.index.end()) continue;
    cand[wp.host_camera][it->second].push_back(static_cast<int>(p));
  }
  // Each host's list runs over its image in selection (raster-of-cells) order, so a plain prefix
  // would keep only the top rows once the budget binds. Take them in golden-ratio order instead:
  // every prefix is spread over the whole list, hence over the image (deterministic).
  for (auto& per_cam : cand)
    for (auto& v : per_cam) {
      const size_t n = v.size();
      if (n < 3) continue;
      std::vector<std::pair<double, int>> key(n);
      for (size_t i = 0; i < n; ++i) {
        const double g = static_cast<double>(i + 1) * 0.6180339887498949;
        key[i] = {g - std::floor(g), v[i]};
      }
      std::sort(key.begin(), key.end());
      for (size_t i = 0; i < n; ++i) v[i] = key[i].second;
    }
  std::vector<int> out;
  for (int c = 0; c < C; ++c) {
    int taken = 0;
    for (size_t round = 0; taken < o.max_points_per_camera; ++round) {
      bool any = false;
      for (int k = 0; k < K && taken < o.max_points_per_camera; ++k) {
        if (round >= cand[c][k].size()) continue;
        out.push_back(cand[c][k][round]);
        ++taken;
        any = true;
      }
      if (!any) break;
    }
  }
  std::sort(out.begin(), out.end());
  return out;
}


bool linearize_temporal(const PhotometricTerm& term, const SE3& T_world_host, const SE3& T_world_target,
                        const SE3& T_body_cam_host, const SE3& T_cam_body_target, const double* ab_h,
                        const double* ab_t, double rho, bool want_jacobians, TemporalLinearization* out) {
  const SE3 T_world_ch = T_world_host * T_body_cam_host;
  const SE3 T_ct_world = T_cam_body_target * T_world_target.inverse();
  const Mat3 R_cw = T_ct_world.rotation();
  const Vec3 Xw = T_world_ch.rotation() * term.bearing + T_world_ch.translation() * rho;  // rho * p_w
  const Vec3 X = R_cw * Xw + T_ct_world.translation() * rho;
  if (!want_jacobians) return term.evaluate(X, rho, ab_h, ab_t, out->r.data(), nullptr, nullptr, nullptr, nullptr);
  Mat83 d_r_d_X;
  Vec8 d_r_d_rho;
  if (!term.evaluate(X, rho, ab_h, ab_t, out->r.data(), d_r_d_X.data(), d_r_d_rho.data(), out->J_ab_host.data(),
                     out->J_ab_target.data()))
    return false;
  Eigen::Matrix<double, 3, 6> d_Xw_d_delta;
  d_Xw_d_delta << rho * Mat3::Identity(), -hat(Xw);
  const Eigen::Matrix<double, 3, 6> d_X_d_host = R_cw * d_Xw_d_delta;
  // Fixed 8-row products: coefficient-based (Eigen would route them through its GEMM kernel).
  out->J_host = d_r_d_X.lazyProduct(d_X_d_host);
  out->J_target = -out->J_host;
  // d X / d rho = translation of T_ct_ch = R_cw t_wch + t_ctw.
  out->J_rho = d_r_d_X.lazyProduct(R_cw * T_world_ch.translation() + T_ct_world.translation()) + d_r_d_rho;
  return true;
}

}  // namespace detail

using namespace detail;

namespace {

template <typename M, typename E>
void store(double* dst, const E& value) {
  Eigen::Map<M> out(dst);
  out = value;
}

// Weak prior on one keyframe-camera's affine parameters: a ~ N(0, sa^2), b ~ N(0, sb^2).
class AffinePriorCost final : public ceres::SizedCostFunction<2, 2> {
 public:
  AffinePriorCost(double sa, double sb) : ia_(1.0 / sa), ib_(1.0 / sb) {}
  bool Evaluate(double const* const* p, double* r, double** J) const override {
    r[0] = ia_ * p[0][0];
    r[1] = ib_ * p[0][1];
    if (J && J[0]) {
      J[0][0] = ia_; J[0][1] = 0;
      J[0][2] = 0; J[0][3] = ib_;
    }
    return true;
  }

 private:
  double ia_, ib_;
};

// A block whose point leaves the target image contributes nothing (zero residual and Jacobian)
// instead of failing: one failing block would make Ceres reject the whole step.
void zero_block(const ceres::CostFunction& cost, double* residuals, double** jacobians) {
  const int nr = cost.num_residuals();
  std::fill(residuals, residuals + nr, 0.0);
  if (!jacobians) return;
  const auto& sizes = cost.parameter_block_sizes();
  for (size_t b = 0; b < sizes.size(); ++b)
    if (jacobians[b]) std::fill(jacobians[b], jacobians[b] + nr * sizes[b], 0.0);
}

// One residual of one point: which keyframe-camera it targets, and its cost function.
struct PointResidual {
  int target_kf = 0, target_cam = 0;
  bool stereo = false;
  std::unique_ptr<ceres::CostFunction> cost;
};

// The Ceres cost functions of a point's targets.
std::vector<PointResidual> build_point_residuals(const Rig& rig, const WindowOptions& o,
                                                 const std::vector<std::vector<CameraLamp>>& lamps,
                                                 const std::vector<WindowKeyframe>& kfs,
                                                 const WindowState& st, int h, int i,
                                                 const Vec2& uv, double rho) {
  std::vector<PointResidual> out;
  for (PointTarget& t : build_point_targets(rig, o, lamps, kfs, st, h, i, uv, rho)) {
    PointResidual pr;
    pr.target_kf = t.target_kf;
    pr.target_cam = t.target_cam;
    pr.stereo = t.stereo;
    const int j = t.target_cam;
    if (t.stereo)
      pr.cost = std::make_unique<StereoCost>(std::move(t.term),
                                             rig.cameras[j].T_body_cam.inverse() * rig.cameras[i].T_body_cam);
    else
      pr.cost = std::make_unique<TemporalCost>(std::move(t.term), rig.cameras[i].T_body_cam, rig.cameras[j].T_body_cam);
    out.push_back(std::move(pr));
  }
  return out;
}


}  // namespace

bool TemporalCost::Evaluate(double const* const* p, double* residuals, double** jacobians) const {
  TemporalLinearization lin;
  const bool want = jacobians != nullptr;
  if (!linearize_temporal(term_, pose_from_params(p[0]), pose_from_params(p[1]), T_body_cam_host_,
                          T_cam_body_target_, p[2], p[3], p[4][0], want, &lin)) {
    zero_block(*this, residuals, jacobians);
    return true;
  }
  store<Vec8>(residuals, lin.r);
  if (!want) return true;
  if (jacobians[0]) store<Mat87>(jacobians[0], lin.J_host * se3_minus_jacobian(p[0]));
  if (jacobians[1]) store<Mat87>(jacobians[1], lin.J_target * se3_minus_jacobian(p[1]));
  if (jacobians[2]) store<Mat82>(jacobians[2], lin.J_ab_host);
  if (jacobians[3]) store<Mat82>(jacobians[3], lin.J_ab_target);
  if (jacobians[4]) store<Vec8>(jacobians[4], lin.J_rho);
  return true;
}

bool StereoCost::Evaluate(double const* const* p, double* residuals, double** jacobians) const {
  const double rho = p[2][0];
  const Vec3 X = T_target_host_.rotation() * term_.bearing + T_target_host_.translation() * rho;
  Mat83 d_r_d_X;
  Mat82 ab_h, ab_t;
  Vec8 d_r_d_rho;
  const bool want = jacobians != nullptr;
  if (!term_.evaluate(X, rho, p[0], p[1], residuals, want ? d_r_d_X.data() : nullptr,
                      want ? d_r_d_rho.data() : nullptr, want ? ab_h.data() : nullptr, want ? ab_t.data() : nullptr)) {
    zero_block(*this, residuals, jacobians);
    return true;
  }
  if (!want) return true;
  if (jacobians[0]) store<Mat82>(jacobians[0], ab_h);
  if (jacobians[1]) store<Mat82>(jacobians[1], ab_t);
  if (jacobians[2]) store<Vec8>(jacobians[2], d_r_d_X * T_target_host_.translation() + d_r_d_rho);
  return true;
}

// ---------------------------------------------------------------------------------------------
// Window optimizer


WindowOptimizer::WindowOptimizer(const Rig& rig, WindowOptions options)
    : rig_(rig), options_(std::move(options)) {
  if (const std::string e = options_.check(); !e.empty()) throw std::invalid_argument(e);
  if (rig_.size() < 1) throw std::invalid_argument("window: rig has no cameras");
  for (const RigCamera& c : rig_.cameras)
    lamps_.push_back(options_.active_illumination ? lamps_in_camera(rig_.illuminators, c.T_body_cam.inverse())
                                                  : std::vector<CameraLamp>{});
}

WindowOptimizer::~WindowOptimizer() = default;

void WindowOptimizer::set_solver(const std::string& solver) {
  WindowOptions o = options_;
  o.solver = solver;
  if (const std::string e = o.check(); !e.empty()) throw std::invalid_argument(e);
  options_ = o;
}

namespace {

// The Ceres problem of one window: the residual blocks of the budgeted points, the affine priors,
// the marginalisation prior, and the gauge (first keyframe constant until a prior exists).
struct CeresWindow {
  struct Block { int point; ceres::ResidualBlockId id; const ceres::CostFunction* cost; };
  static ceres::Problem::Options problem_options() {
    ceres::Problem::Options popt;
    popt.cost_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
    popt.loss_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
    popt.manifold_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
    return popt;
  }
  CeresWindow(const WindowOptions& o)
      : problem(problem_options()), huber(o.huber * std::sqrt(double(kPatternSize))),
        affine_prior(o.affine_a_sigma, o.affine_b_sigma) {}

  ceres::Problem problem;
  SE3Manifold manifold;
  ceres::HuberLoss huber;
  AffinePriorCost affine_prior;
  std::unique_ptr<PriorCost> prior_cost;
  std::vector<std::unique_ptr<ceres::CostFunction>> owned;
  std::vector<Block> blocks;
  std::vector<char> active;  // per point

  // Sets the counts of sum and the active flags in `active`.
  void build(const Rig& rig, const WindowOptions& o, const std::vector<std::vector<CameraLamp>>& lamps,
             const std::vector<WindowKeyframe>& kfs, const std::vector<WindowPoint>& pts,
             const MarginalizationPrior& prior, WindowState& st, WindowSummary* sum) {
    const int C = rig.size();
    for (int k = 0; k < st.num_keyframes(); ++k) problem.AddParameterBlock(st.pose(k), 7, &manifold);
    std::vector<std::vector<char>> affine_used(kfs.size(), std::vector<char>(C, 0));
    active.assign(pts.size(), 0);
    for (int p : select_points(o, st, pts, C)) {
      const WindowPoint& wp = pts[p];
      const int h = st.index.at(wp.host_keyframe_id), i = wp.host_camera;
      auto res = build_point_residuals(rig, o, lamps, kfs, st, h, i, wp.uv, st.rho[p]);
      if (res.empty()) continue;
      for (PointResidual& r : res) {
        ceres::ResidualBlockId id;
        if (r.stereo) {
          id = problem.AddResidualBlock(r.cost.get(), &huber, st.affine(h, i),
                                        st.affine(r.target_kf, r.target_cam), &st.rho[p]);
          ++sum->stereo_blocks;
        } else {
          id = problem.AddResidualBlock(r.cost.get(), &huber, st.pose(h), st.pose(r.target_kf), st.affine(h, i),
                                        st.affine(r.target_kf, r.target_cam), &st.rho[p]);
          ++sum->temporal_blocks;
        }
        affine_used[h][i] = affine_used[r.target_kf][r.target_cam] = 1;
        blocks.push_back({p, id, r.cost.get()});
        owned.push_back(std::move(r.cost));
      }
      active[p] = 1;
      ++sum->active_points;
    }
    // Affine priors (also fix the common-gain gauge), and the marginalisation prior.
    for (size_t k = 0; k < kfs.size(); ++k)
      for (int c = 0; c < C; ++c) {
        if (!affine_used[k][c]) continue;
        problem.AddResidualBlock(&affine_prior, nullptr, st.affine(k, c));
        if (!o.optimize_affine) problem.SetParameterBlockConstant(st.affine(k, c));
      }
    if (!prior.empty()) {
      std::vector<double*> params;
      for (const PriorBlock& b : prior.blocks) {
        const auto it = st.index.find(b.keyframe_id);
        if (it == st.index.end())
          throw std::logic_error("window: the prior refers to keyframe " + std::to_string(b.keyframe_id) +
                                 " which left the window without marginalize()");
        double* x = b.kind == PriorBlock::Kind::kPose ? st.pose(it->second) : st.affine(it->second, b.camera);
        if (b.kind == PriorBlock::Kind::kAffine && !problem.HasParameterBlock(x)) problem.AddParameterBlock(x, 2);
        params.push_back(x);
      }
      prior_cost = std::make_unique<PriorCost>(prior);
      problem.AddResidualBlock(prior_cost.get(), nullptr, params);
    } else {
      problem.SetParameterBlockConstant(st.pose(0));
    }
  }
};

}  // namespace

WindowSummary WindowOptimizer::optimize(std::vector<WindowKeyframe>& kfs, std::vector<WindowPoint>& pts) {
  // What both solvers start from: the points' outputs cleared, nothing to do without keyframes.
  if (kfs.empty()) {
    WindowSummary sum;
    sum.message = "no keyframes";
    return sum;
  }
  for (WindowPoint& p : pts) {
    p.active = false;
    p.num_residuals = 0;
    p.rms = 0;
  }
  return options_.solver == "ceres" ? optimize_ceres(kfs, pts) : optimize_native(kfs, pts);
}

WindowLinearization WindowOptimizer::linearize(const std::vector<WindowKeyframe>& kfs,
                                               const std::vector<WindowPoint>& pts,
                                               const std::vector<WindowKeyframe>& at_kfs,
                                               const std::vector<WindowPoint>& at_pts) const {
  if (at_kfs.size() != kfs.size() || at_pts.size() != pts.size())
    throw std::invalid_argument("linearize: the evaluation state must have the same keyframes and points");
  return options_.solver == "ceres" ? linearize_ceres(kfs, pts, at_kfs, at_pts)
                                    : linearize_native(kfs, pts, at_kfs, at_pts);
}

WindowLinearization WindowOptimizer::linearize_ceres(const std::vector<WindowKeyframe>& kfs,
                                                     const std::vector<WindowPoint>& pts,
                                                     const std::vector<WindowKeyframe>& at_kfs,
                                                     const std::vector<WindowPoint>& at_pts) const {
  WindowLinearization out;
  if (kfs.empty()) return out;
  const int C = rig_.size();
  WindowState st(kfs, pts, C);
  CeresWindow cw(options_);
  WindowSummary sum;
  cw.build(rig_, options_, lamps_, kfs, pts, prior_, st, &sum);
  out.residual_blocks = sum.temporal_blocks + sum.stereo_blocks;
  {
    // The problem holds pointers into st: move its values to the evaluation state.
    const WindowState at(at_kfs, at_pts, C);
    for (int k = 0; k < st.num_keyframes(); ++k) {
      std::copy(at.pose(k), at.pose(k) + 7, st.pose(k));
      for (int c = 0; c < C; ++c) std::copy(at.affine(k, c), at.affine(k, c) + 2, st.affine(k, c));
    }
    st.rho = at.rho;
  }
  // The free blocks in the order of WindowLinearization.
  ceres::Problem::EvaluateOptions eo;
  for (int k = 0; k < st.num_keyframes(); ++k)
    if (!cw.problem.IsParameterBlockConstant(st.pose(k))) {
      eo.parameter_blocks.push_back(st.pose(k));
      out.pose_blocks.push_back(k);
    }
  for (int k = 0; k < st.num_keyframes(); ++k)
    for (int c = 0; c < C; ++c) {
      double* x = st.affine(k, c);
      if (cw.problem.HasParameterBlock(x) && !cw.problem.IsParameterBlockConstant(x)) {
        eo.parameter_blocks.push_back(x);
        out.affine_blocks.push_back({k, c});
      }
    }
  out.num_camera_coordinates = 6 * static_cast<int>(out.pose_blocks.size()) +
                               2 * static_cast<int>(out.affine_blocks.size());
  for (size_t p = 0; p < pts.size(); ++p)
    if (cw.active[p]) {
      eo.parameter_blocks.push_back(&st.rho[p]);
      out.points.push_back(static_cast<int>(p));
    }
  std::vector<double> gradient;
  ceres::CRSMatrix jac;
  cw.problem.Evaluate(eo, &out.cost, nullptr, &gradient, &jac);
  out.gradient = Eigen::Map<const Eigen::VectorXd>(gradient.data(), static_cast<int>(gradient.size()));
  // Gauss-Newton step on Ceres' own (robustified) Jacobian, by a sparse LDL^T of J^T J.
  std::vector<Eigen::Triplet<double>> trip;
  for (int r = 0; r < jac.num_rows; ++r)
    for (int q = jac.rows[r]; q < jac.rows[r + 1]; ++q) trip.emplace_back(r, jac.cols[q], jac.values[q]);
  Eigen::SparseMatrix<double> J(jac.num_rows, jac.num_cols);
  J.setFromTriplets(trip.begin(), trip.end());
  const Eigen::SparseMatrix<double> H = Eigen::SparseMatrix<double>(J.transpose()) * J;
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> ldlt(H);
  out.gauss_newton_step = ldlt.info() == Eigen::Success ? Eigen::VectorXd(-ldlt.solve(out.gradient))
                                                        : Eigen::VectorXd();
  return out;
}

WindowSummary WindowOptimizer::optimize_ceres(std::vector<WindowKeyframe>& kfs, std::vector<WindowPoint>& pts) {
  const auto t0 = std::chrono::steady_clock::now();
  WindowSummary sum;
  const int C = rig_.size();
  WindowState st(kfs, pts, C);
  CeresWindow cw(options_);
  cw.build(rig_, options_, lamps_, kfs, pts, prior_, st, &sum);
  for (size_t p = 0; p < pts.size(); ++p) pts[p].active = cw.active[p] != 0;
  ceres::Problem& problem = cw.problem;
  const auto& blocks = cw.blocks;
  if (blocks.empty()) {
    sum.message = "no residuals";
    sum.solve_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    return sum;
  }

  ceres::Solver::Options so;
  so.linear_solver_type = options_.linear_solver == "sparse_schur" ? ceres::SPARSE_SCHUR : ceres::DENSE_SCHUR;
  auto ordering = std::make_shared<ceres::ParameterBlockOrdering>();
  for (size_t p = 0; p < st.rho.size(); ++p)
    if (pts[p].active) ordering->AddElementToGroup(&st.rho[p], 0);
  for (int k = 0; k < st.num_keyframes(); ++k) {
    ordering->AddElementToGroup(st.pose(k), 1);
    for (int c = 0; c < C; ++c)
      if (problem.HasParameterBlock(st.affine(k, c))) ordering->AddElementToGroup(st.affine(k, c), 1);
  }
  so.linear_solver_ordering = ordering;
  so.max_num_iterations = options_.max_iterations;
  so.function_tolerance = options_.function_tolerance;
  so.num_threads = options_.num_threads;
  so.logging_type = ceres::SILENT;
  so.minimizer_progress_to_stdout = false;
  ceres::Solver::Summary cs;
  ceres::Solve(so, &problem, &cs);
  sum.ok = cs.IsSolutionUsable();
  sum.iterations = static_cast<int>(cs.iterations.size()) - 1;
  sum.initial_cost = cs.initial_cost;
  sum.final_cost = cs.final_cost;
  sum.message = cs.BriefReport();

  if (sum.ok) {
    for (size_t k = 0; k < kfs.size(); ++k) {
      kfs[k].T_world_body = pose_from_params(st.pose(k));
      kfs[k].affine.resize(C);
      for (int c = 0; c < C; ++c) kfs[k].affine[c] = {st.affine(k, c)[0], st.affine(k, c)[1]};
    }
    for (size_t p = 0; p < pts.size(); ++p)
      if (pts[p].active) pts[p].rho = st.rho[p];
  }
  // Per-point pattern RMS (weights divided out) over the blocks that still evaluate; no outlier
  // decisions on an unusable solution.
  std::vector<double> sum2(pts.size(), 0.0);
  for (const CeresWindow::Block& b : blocks) {
    if (!sum.ok) break;
    double r[kPatternSize];
    double cost = 0;
    if (!problem.EvaluateResidualBlock(b.id, false, &cost, r, nullptr)) continue;
    if (std::all_of(r, r + kPatternSize, [](double v) { return v == 0.0; })) continue;  // left the image
    const auto* term = dynamic_cast<const TemporalCost*>(b.cost)
                           ? &static_cast<const TemporalCost*>(b.cost)->term()
                           : &static_cast<const StereoCost*>(b.cost)->term();
    for (int k = 0; k < kPatternSize; ++k) {
      const double u = r[k] / term->sqrt_weight[k];
      sum2[b.point] += u * u;
    }
    ++pts[b.point].num_residuals;
  }
  for (size_t p = 0; p < pts.size() && sum.ok; ++p) {
    WindowPoint& wp = pts[p];
    if (!wp.active) continue;
    wp.rms = wp.num_residuals ? std::sqrt(sum2[p] / (kPatternSize * wp.num_residuals)) : 0.0;
    if (wp.num_residuals == 0 || wp.rms > options_.outlier_threshold || !(wp.rho >= options_.min_rho) ||
        !std::isfinite(wp.rho)) {
      wp.outlier = true;
      ++sum.new_outliers;
    }
  }
  sum.solve_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  return sum;
}

// ---------------------------------------------------------------------------------------------
// Marginalisation

// The reference path of marginalisation: the leaving keyframe's points through the cost
// functions (stereo) and the temporal linearisation, rho eliminated point by point.
void WindowOptimizer::marginalize_points_ceres(int L, const std::vector<WindowKeyframe>& kfs,
                                               const std::vector<WindowPoint>& pts, const WindowState& st,
                                               Eigen::MatrixXd* H_out, Eigen::VectorXd* b_out) const {
  // Points hosted by the leaving keyframe: accumulate each point's system and eliminate its rho.
  const int C = rig_.size();
  const int N = static_cast<int>(b_out->size());
  auto pose_off = [&](int k) { return k * (6 + 2 * C); };
  auto ab_off = [&](int k, int c) { return k * (6 + 2 * C) + 6 + 2 * c; };
  Eigen::MatrixXd& H = *H_out;
  Eigen::VectorXd& b = *b_out;
  std::vector<char> touched(N, 0);
  const double delta = options_.huber * std::sqrt(double(kPatternSize));
  const SE3 T_wh = pose_from_params(st.pose(L));
  std::vector<int> offs;
  std::vector<Eigen::MatrixXd> Js;
  for (int p : select_points(options_, st, pts, C)) {
    const WindowPoint& wp = pts[p];
    if (st.index.at(wp.host_keyframe_id) != L) continue;
    const int i = wp.host_camera;
    auto res = build_point_residuals(rig_, options_, lamps_, kfs, st, L, i, wp.uv, st.rho[p]);
    Eigen::VectorXd h_s_rho = Eigen::VectorXd::Zero(N);
    double h_rho_rho = 0, b_rho = 0;
    std::vector<int> nz;
    for (const PointResidual& r : res) {
      Vec8 rv, J_rho;
      offs.clear();
      Js.clear();
      if (r.stereo) {
        const auto* sc = static_cast<const StereoCost*>(r.cost.get());
        Mat82 Jh, Jt;
        const double* params[3] = {st.affine(L, i), st.affine(L, r.target_cam), &st.rho[p]};
        double* jac[3] = {Jh.data(), Jt.data(), J_rho.data()};
        if (!sc->Evaluate(params, rv.data(), jac)) continue;
        offs = {ab_off(L, i), ab_off(L, r.target_cam)};
        Js = {Jh, Jt};
      } else {
        const auto* tc = static_cast<const TemporalCost*>(r.cost.get());
        TemporalLinearization lin;
        if (!linearize_temporal(tc->term(), T_wh, pose_from_params(st.pose(r.target_kf)),
                                rig_.cameras[i].T_body_cam, rig_.cameras[r.target_cam].T_body_cam.inverse(),
                                st.affine(L, i), st.affine(r.target_kf, r.target_cam),
                                st.rho[p], true, &lin))
          continue;
        rv = lin.r;
        J_rho = lin.J_rho;
        offs = {pose_off(L), pose_off(r.target_kf), ab_off(L, i), ab_off(r.target_kf, r.target_cam)};
        Js = {lin.J_host, lin.J_target, lin.J_ab_host, lin.J_ab_target};
      }
      // Huber as an iteratively reweighted block weight (Ceres' first-order correction).
      const double s2 = rv.squaredNorm();
      const double sw = s2 <= delta * delta ? 1.0 : std::sqrt(delta / std::sqrt(s2));
      rv *= sw;
      J_rho *= sw;
      for (auto& J : Js) J *= sw;
      for (size_t a = 0; a < offs.size(); ++a) {
        const int na = static_cast<int>(Js[a].cols());
        for (size_t c = 0; c < offs.size(); ++c)
          H.block(offs[a], offs[c], na, Js[c].cols()) += Js[a].transpose() * Js[c];
        b.segment(offs[a], na) += Js[a].transpose() * rv;
        h_s_rho.segment(offs[a], na) += Js[a].transpose() * J_rho;
        for (int q = 0; q < na; ++q) {
          if (!touched[offs[a] + q]) nz.push_back(offs[a] + q);
          touched[offs[a] + q] = 1;
        }
      }
      h_rho_rho += J_rho.squaredNorm();
      b_rho += J_rho.dot(rv);
    }
    if (h_rho_rho > 1e-12) {
      std::sort(nz.begin(), nz.end());
      nz.erase(std::unique(nz.begin(), nz.end()), nz.end());
      for (int a : nz) {
        for (int c : nz) H(a, c) -= h_s_rho(a) * h_s_rho(c) / h_rho_rho;
        b(a) -= h_s_rho(a) * b_rho / h_rho_rho;
      }
    }
    for (int a : nz) touched[a] = 0;
  }
}

MarginalizationSummary WindowOptimizer::marginalize(int64_t keyframe_id, std::vector<WindowKeyframe>& kfs,
                                                    std::vector<WindowPoint>& pts) {
  MarginalizationSummary sum;
  const int C = rig_.size();
  WindowState st(kfs, pts, C);
  const auto it = st.index.find(keyframe_id);
  if (it == st.index.end())
    throw std::invalid_argument("marginalize: keyframe " + std::to_string(keyframe_id) + " not in the window");
  const int L = it->second;
  const int K = static_cast<int>(kfs.size());

  // Dense state over all keyframe poses (6) and keyframe-camera affines (2).
  auto pose_off = [&](int k) { return k * (6 + 2 * C); };
  auto ab_off = [&](int k, int c) { return k * (6 + 2 * C) + 6 + 2 * c; };
  const int N = K * (6 + 2 * C);
  Eigen::MatrixXd H = Eigen::MatrixXd::Zero(N, N);
  Eigen::VectorXd b = Eigen::VectorXd::Zero(N);

  // Points hosted by the leaving keyframe: accumulate each point's system and eliminate its rho.
  if (options_.solver == "ceres")
    marginalize_points_ceres(L, kfs, pts, st, &H, &b);
  else
    marginalize_points_native(L, kfs, pts, st, &H, &b);
  const SE3 T_wh = pose_from_params(st.pose(L));

  // Points hosted elsewhere lose their residuals into the leaving keyframe.
  for (int p : select_points(options_, st, pts, C)) {
    const WindowPoint& wp = pts[p];
    const int h = st.index.at(wp.host_keyframe_id);
    if (h == L) continue;
    Vec3 f;
    if (!rig_.cameras[wp.host_camera].camera.unproject(wp.uv, &f)) continue;
    const SE3 T_w_ch = pose_from_params(st.pose(h)) * rig_.cameras[wp.host_camera].T_body_cam;
    for (int j = 0; j < C; ++j) {
      const SE3 T_cl_ch = rig_.cameras[j].T_body_cam.inverse() * T_wh.inverse() * T_w_ch;
      if (rig_.cameras[j].camera.project_to_image(T_cl_ch.rotation() * f + T_cl_ch.translation() * st.rho[p],
                                                  nullptr, options_.image_margin))
        ++sum.dropped_residuals;
    }
  }

  // The leaving keyframe's affine priors.
  for (int c = 0; c < C; ++c) {
    const double ia = 1.0 / options_.affine_a_sigma, ib = 1.0 / options_.affine_b_sigma;
    const int o = ab_off(L, c);
    H(o, o) += ia * ia;
    H(o + 1, o + 1) += ib * ib;
    b(o) += ia * ia * st.affine(L, c)[0];
    b(o + 1) += ib * ib * st.affine(L, c)[1];
  }
  // The previous prior (fixed Jacobians, residual at the current estimate).
  if (!prior_.empty()) {
    std::vector<const double*> x;
    std::vector<int> boffs;
    for (const PriorBlock& pb : prior_.blocks) {
      const auto k = st.index.find(pb.keyframe_id);
      if (k == st.index.end()) throw std::logic_error("marginalize: prior keyframe missing");
      x.push_back(pb.kind == PriorBlock::Kind::kPose ? st.pose(k->second)
                                                     : st.affine(k->second, pb.camera));
      boffs.push_back(pb.kind == PriorBlock::Kind::kPose ? pose_off(k->second) : ab_off(k->second, pb.camera));
    }
    const Eigen::VectorXd r = prior_.J * prior_.delta(x) + prior_.r0;
    for (size_t a = 0; a < prior_.blocks.size(); ++a) {
      const int na = prior_.blocks[a].tangent_size();
      const Eigen::MatrixXd Ja = prior_.J.middleCols(prior_.offset(static_cast<int>(a)), na);
      for (size_t c = 0; c < prior_.blocks.size(); ++c) {
        const int nc = prior_.blocks[c].tangent_size();
        H.block(boffs[a], boffs[c], na, nc) +=
            Ja.transpose() * prior_.J.middleCols(prior_.offset(static_cast<int>(c)), nc);
      }
      b.segment(boffs[a], na) += Ja.transpose() * r;
    }
  } else {
    // Gauge: the anchor (first keyframe, held fixed so far) becomes a strong prior.
    H.block<6, 6>(pose_off(0), pose_off(0)) += Mat6::Identity() / (options_.gauge_sigma * options_.gauge_sigma);
  }

  // Eliminate the leaving keyframe's pose and affines.
  std::vector<int> marg;
  for (int q = 0; q < 6 + 2 * C; ++q) marg.push_back(pose_off(L) + q);
  const SchurResult schur = schur_complement(H, b, marg, options_.eigen_floor);

  // Keep the blocks that carry information; x0 stays the first estimate of blocks already in the
  // prior, and is the current estimate for new ones.
  MarginalizationPrior next;
  std::vector<int> rows;  // indices into schur.kept order
  std::vector<const double*> xcur;
  for (int k = 0; k < K; ++k) {
    if (k == L) continue;
    auto add_block = [&](PriorBlock::Kind kind, int cam, int off, int n, const double* x) {
      bool info = false;
      for (int q = 0; q < n; ++q)
        for (size_t m = 0; m < schur.kept.size(); ++m)
          if (schur.kept[m] == off + q) info = info || schur.H.row(static_cast<int>(m)).cwiseAbs().maxCoeff() > 0;
      if (!info) return;
      PriorBlock pb;
      pb.kind = kind;
      pb.keyframe_id = kfs[k].id;
      pb.camera = cam;
      const int old = prior_.find(kind, kfs[k].id, cam);
      pb.x0 = old >= 0 ? prior_.blocks[old].x0 : std::vector<double>(x, x + pb.ambient_size());
      next.blocks.push_back(pb);
      xcur.push_back(x);
      for (int q = 0; q < n; ++q)
        for (size_t m = 0; m < schur.kept.size(); ++m)
          if (schur.kept[m] == off + q) rows.push_back(static_cast<int>(m));
    };
    add_block(PriorBlock::Kind::kPose, -1, pose_off(k), 6, st.pose(k));
    for (int c = 0; c < C; ++c) add_block(PriorBlock::Kind::kAffine, c, ab_off(k, c), 2, st.affine(k, c));
  }
  const int n = static_cast<int>(rows.size());
  Eigen::MatrixXd S(n, n);
  Eigen::VectorXd g(n);
  for (int a = 0; a < n; ++a) {
    g(a) = schur.b(rows[a]);
    for (int c = 0; c < n; ++c) S(a, c) = schur.H(rows[a], rows[c]);
  }
  if (n > 0) {
    const SqrtPrior sp = sqrt_prior(S, g, options_.eigen_floor);
    next.J = sp.J;
    // Linearised at the current estimate; re-expressed around x0: x [-] x_cur ~ (x [-] x0) - (x_cur [-] x0).
    next.r0 = sp.r0 - sp.J * next.delta(xcur);
    sum.prior_rank = static_cast<int>(sp.J.rows());
  }
  sum.prior_size = n;
  prior_ = std::move(next);

  // Erase the keyframe, its points and all outliers.
  const size_t before = pts.size();
  pts.erase(std::remove_if(pts.begin(), pts.end(),
                           [&](const WindowPoint& p) { return p.outlier || p.host_keyframe_id == keyframe_id; }),
            pts.end());
  sum.removed_points = static_cast<int>(before - pts.size());
  kfs.erase(kfs.begin() + L);
  return sum;
}

}  // namespace mcvo::vo
