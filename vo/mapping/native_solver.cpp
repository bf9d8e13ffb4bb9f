#include "vo/mapping/native_solver.hpp"

#include <oneapi/tbb/blocked_range.h>
#include <oneapi/tbb/parallel_for.h>
#include <oneapi/tbb/task_arena.h>

#include <Eigen/Cholesky>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>
#include <sstream>
#include <stdexcept>

#include "vo/mapping/se3_manifold.hpp"

namespace mcvo::vo {
namespace detail {

template <typename F>
void NativeWindow::for_chunks(const F& fn) const {
  const int n = num_chunks();
  if (o_.num_threads <= 1 || n <= 1) {
    for (int c = 0; c < n; ++c) fn(c);
    return;
  }
  // Every chunk writes only its own outputs, so the schedule does not change any result.
  tbb::task_arena arena(o_.num_threads);
  arena.execute([&] {
    tbb::parallel_for(tbb::blocked_range<int>(0, n, 1),
                      [&](const tbb::blocked_range<int>& r) {
                        for (int c = r.begin(); c < r.end(); ++c) fn(c);
                      },
                      tbb::simple_partitioner());
  });
}

NativeWindow::NativeWindow(const Rig& rig, const WindowOptions& o, const std::vector<std::vector<CameraLamp>>& lamps,
                           const std::vector<WindowKeyframe>& kfs, const std::vector<WindowPoint>& pts,
                           const WindowState& st, const std::vector<int>& candidates, int host_only)
    : rig_(rig), o_(o), lamps_(lamps), kfs_(kfs), K_(st.num_keyframes()), C_(rig.size()),
      N_(K_ * (6 + 2 * C_)), delta_(o.huber * std::sqrt(double(kPatternSize))) {
  affine_used_.assign(static_cast<size_t>(K_) * C_, 0);
  x0_.T_world_body.resize(K_);
  x0_.ab.assign(static_cast<size_t>(K_) * C_ * 2, 0.0);
  for (int k = 0; k < K_; ++k) {
    x0_.T_world_body[k] = pose_from_params(st.pose(k));
    for (int c = 0; c < C_; ++c) {
      x0_.ab[(k * C_ + c) * 2] = st.affine(k, c)[0];
      x0_.ab[(k * C_ + c) * 2 + 1] = st.affine(k, c)[1];
    }
  }
  // The targets of each candidate, built in fixed chunks (in parallel), then kept in order.
  std::vector<int> cand;
  for (int p : candidates)
    if (host_only < 0 || st.index.at(pts[p].host_keyframe_id) == host_only) cand.push_back(p);
  std::vector<std::vector<PointTarget>> built(cand.size());
  const int n_chunks = (static_cast<int>(cand.size()) + kChunkPoints - 1) / kChunkPoints;
  auto build_chunk = [&](int c) {
    const int end = std::min<int>(static_cast<int>(cand.size()), (c + 1) * kChunkPoints);
    for (int q = c * kChunkPoints; q < end; ++q) {
      const WindowPoint& wp = pts[cand[q]];
      built[q] = build_point_targets(rig, o, lamps, kfs, st, st.index.at(wp.host_keyframe_id), wp.host_camera,
                                     wp.uv, st.rho[cand[q]]);
    }
  };
  if (o.num_threads <= 1 || n_chunks <= 1) {
    for (int c = 0; c < n_chunks; ++c) build_chunk(c);
  } else {
    tbb::task_arena arena(o.num_threads);
    arena.execute([&] {
      tbb::parallel_for(tbb::blocked_range<int>(0, n_chunks, 1),
                        [&](const tbb::blocked_range<int>& r) {
                          for (int c = r.begin(); c < r.end(); ++c) build_chunk(c);
                        },
                        tbb::simple_partitioner());
    });
  }
  for (size_t q = 0; q < cand.size(); ++q) {
    if (built[q].empty()) continue;
    const WindowPoint& wp = pts[cand[q]];
    Point P;
    P.index = cand[q];
    P.host_kf = st.index.at(wp.host_keyframe_id);
    P.host_cam = wp.host_camera;
    P.base = built[q].front().term;
    P.first_target = static_cast<int>(targets_.size());
    P.num_targets = static_cast<int>(built[q].size());
    for (const PointTarget& t : built[q]) {
      targets_.push_back({t.target_kf, t.target_cam, t.stereo, t.term.exposure_ratio});
      (t.stereo ? stereo_blocks_ : temporal_blocks_) += 1;
      affine_used_[P.host_kf * C_ + P.host_cam] = affine_used_[t.target_kf * C_ + t.target_cam] = 1;
    }
    points_.push_back(std::move(P));
    x0_.rho.push_back(st.rho[cand[q]]);
  }
}

bool NativeWindow::eval(const Point& P, const Target& T, const State& x, const std::vector<CameraFrame>& frames,
                        double rho, PhotometricTerm* term, bool jac, Lin* out) const {
  term->target_image = &kfs_[T.kf].images[T.cam];
  term->target_vignetting = vignetting_of(kfs_[T.kf], T.cam);
  term->target_camera = &rig_.cameras[T.cam].camera;
  term->target_lamps = &lamps_[T.cam];
  term->exposure_ratio = T.exposure_ratio;
  const double* ab_h = &x.ab[(P.host_kf * C_ + P.host_cam) * 2];
  const double* ab_t = &x.ab[(T.kf * C_ + T.cam) * 2];
  if (T.stereo) {
    // Same keyframe, other camera: the rig's extrinsics alone.
    const SE3 T_th = rig_.cameras[T.cam].T_body_cam.inverse() * rig_.cameras[P.host_cam].T_body_cam;
    const Vec3 X = T_th.rotation() * term->bearing + T_th.translation() * rho;
    if (!jac) return term->evaluate(X, rho, ab_h, ab_t, out->r.data(), nullptr, nullptr, nullptr, nullptr);
    Mat83 d_r_d_X;
    Vec8 d_r_d_rho;
    if (!term->evaluate(X, rho, ab_h, ab_t, out->r.data(), d_r_d_X.data(), d_r_d_rho.data(), out->J_ab_host.data(),
                        out->J_ab_target.data()))
      return false;
    out->J_rho = d_r_d_X.lazyProduct(T_th.translation()) + d_r_d_rho;
    return true;
  }
  // As linearize_temporal, with the camera frames of the state computed once.
  const CameraFrame& H = frames[P.host_kf * C_ + P.host_cam];
  const CameraFrame& F = frames[T.kf * C_ + T.cam];
  const Vec3 Xw = H.R_world_cam * term->bearing + H.t_world_cam * rho;  // rho * p_w
  const Vec3 X = F.R_cam_world * Xw + F.t_cam_world * rho;
  if (!jac) return term->evaluate(X, rho, ab_h, ab_t, out->r.data(), nullptr, nullptr, nullptr, nullptr);
  Mat83 d_r_d_X;
  Vec8 d_r_d_rho;
  if (!term->evaluate(X, rho, ab_h, ab_t, out->r.data(), d_r_d_X.data(), d_r_d_rho.data(), out->J_ab_host.data(),
                      out->J_ab_target.data()))
    return false;
  Eigen::Matrix<double, 3, 6> d_Xw_d_delta;
  d_Xw_d_delta << rho * Mat3::Identity(), -hat(Xw);
  const Eigen::Matrix<double, 3, 6> d_X_d_host = F.R_cam_world * d_Xw_d_delta;
  out->J_pose = d_r_d_X.lazyProduct(d_X_d_host);
  out->J_rho = d_r_d_X.lazyProduct(F.R_cam_world * H.t_world_cam + F.t_cam_world) + d_r_d_rho;
  return true;
}

std::vector<NativeWindow::CameraFrame> NativeWindow::camera_frames(const State& x) const {
  std::vector<CameraFrame> out(static_cast<size_t>(K_) * C_);
  for (int k = 0; k < K_; ++k) {
    const SE3 T_body_world = x.T_world_body[k].inverse();
    for (int c = 0; c < C_; ++c) {
      const SE3 T_wc = x.T_world_body[k] * rig_.cameras[c].T_body_cam;
      const SE3 T_cw = rig_.cameras[c].T_body_cam.inverse() * T_body_world;
      out[k * C_ + c] = {T_wc.rotation(), T_cw.rotation(), T_wc.translation(), T_cw.translation()};
    }
  }
  return out;
}

// The outlier test's share of one block: its unweighted squared residuals, unless it left the
// image (all zero, as a Ceres block that could not evaluate).
void add_outlier_statistics(const NativeWindow::Point& P, const Vec8& r, double* sum2, int* used) {
  if ((r.array() == 0.0).all()) return;
  for (int k = 0; k < kPatternSize; ++k) {
    const double u = r(k) / P.base.sqrt_weight[k];
    *sum2 += u * u;
  }
  ++*used;
}

void NativeWindow::linearize(const State& x, Linearization* out) const {
  const int P_count = static_cast<int>(points_.size());
  const int n_chunks = num_chunks();
  std::vector<Eigen::MatrixXd> chunk_H(n_chunks);
  std::vector<Eigen::VectorXd> chunk_b(n_chunks);
  std::vector<double> chunk_cost(n_chunks, 0.0);
  out->V.setZero(N_, P_count);
  out->h_rho.assign(P_count, 0.0);
  out->b_rho.assign(P_count, 0.0);
  out->sum2.assign(P_count, 0.0);
  out->used.assign(P_count, 0);
  const std::vector<CameraFrame> frames = camera_frames(x);
  for_chunks([&](int c) {
    Eigen::MatrixXd& H = chunk_H[c];
    Eigen::VectorXd& b = chunk_b[c];
    H.setZero(N_, N_);
    b.setZero(N_);
    double cost = 0;
    const int end = std::min(P_count, (c + 1) * kChunkPoints);
    Lin lin;
    for (int p = c * kChunkPoints; p < end; ++p) {
      const Point& P = points_[p];
      PhotometricTerm term = P.base;
      auto v = out->V.col(p);
      double hrr = 0, br = 0;
      const int ph = pose_offset(P.host_kf), ah = affine_offset(P.host_kf, P.host_cam);
      for (int t = 0; t < P.num_targets; ++t) {
        const Target& T = targets_[P.first_target + t];
        // A block that leaves the image contributes nothing (as the Ceres cost functions do).
        if (!eval(P, T, x, frames, x.rho[p], &term, true, &lin)) continue;
        add_outlier_statistics(P, lin.r, &out->sum2[p], &out->used[p]);
        const double s = lin.r.squaredNorm();
        cost += 0.5 * huber_rho(s, delta_);
        const double w = huber_weight(s, delta_);
        const int at = affine_offset(T.kf, T.cam);
        if (T.stereo) {
          Eigen::Matrix<double, kPatternSize, 5> J;
          J << lin.J_ab_host, lin.J_ab_target, lin.J_rho;
          const Eigen::Matrix<double, 5, 5> G = w * J.transpose().lazyProduct(J);
          const Eigen::Matrix<double, 5, 1> g = w * J.transpose().lazyProduct(lin.r);
          const int off[2] = {ah, at};
          for (int a = 0; a < 2; ++a) {
            for (int d = 0; d < 2; ++d) H.block<2, 2>(off[a], off[d]) += G.block<2, 2>(2 * a, 2 * d);
            b.segment<2>(off[a]) += g.segment<2>(2 * a);
            v.segment<2>(off[a]) += G.block<2, 1>(2 * a, 4);
          }
          hrr += G(4, 4);
          br += g(4);
        } else {
          // Columns: host pose (target pose = -host pose), host (a, b), target (a, b), rho.
          Eigen::Matrix<double, kPatternSize, 11> J;
          J << lin.J_pose, lin.J_ab_host, lin.J_ab_target, lin.J_rho;
          const Eigen::Matrix<double, 11, 11> G = w * J.transpose().lazyProduct(J);
          const Eigen::Matrix<double, 11, 1> g = w * J.transpose().lazyProduct(lin.r);
          const int pt = pose_offset(T.kf);
          const Eigen::Matrix<double, 6, 6> Gpp = G.block<6, 6>(0, 0);
          H.block<6, 6>(ph, ph) += Gpp;
          H.block<6, 6>(pt, pt) += Gpp;
          H.block<6, 6>(ph, pt) -= Gpp;
          H.block<6, 6>(pt, ph) -= Gpp;
          const int ab_off[2] = {ah, at};
          for (int a = 0; a < 2; ++a) {
            const Eigen::Matrix<double, 6, 2> Gpa = G.block<6, 2>(0, 6 + 2 * a);
            H.block<6, 2>(ph, ab_off[a]) += Gpa;
            H.block<6, 2>(pt, ab_off[a]) -= Gpa;
            H.block<2, 6>(ab_off[a], ph) += Gpa.transpose();
            H.block<2, 6>(ab_off[a], pt) -= Gpa.transpose();
            for (int d = 0; d < 2; ++d)
              H.block<2, 2>(ab_off[a], ab_off[d]) += G.block<2, 2>(6 + 2 * a, 6 + 2 * d);
            b.segment<2>(ab_off[a]) += g.segment<2>(6 + 2 * a);
            v.segment<2>(ab_off[a]) += G.block<2, 1>(6 + 2 * a, 10);
          }
          b.segment<6>(ph) += g.segment<6>(0);
          b.segment<6>(pt) -= g.segment<6>(0);
          v.segment<6>(ph) += G.block<6, 1>(0, 10);
          v.segment<6>(pt) -= G.block<6, 1>(0, 10);
          hrr += G(10, 10);
          br += g(10);
        }
      }
      out->h_rho[p] = hrr;
      out->b_rho[p] = br;
    }
    chunk_cost[c] = cost;
  });
  // Fixed reduction order: chunk 0, 1, ...
  out->H.setZero(N_, N_);
  out->b.setZero(N_);
  out->cost = 0;
  for (int c = 0; c < n_chunks; ++c) {
    out->H += chunk_H[c];
    out->b += chunk_b[c];
    out->cost += chunk_cost[c];
  }
}

double NativeWindow::cost(const State& x, std::vector<double>* sum2, std::vector<int>* used) const {
  const int P_count = static_cast<int>(points_.size());
  std::vector<double> chunk(num_chunks(), 0.0);
  if (sum2) sum2->assign(P_count, 0.0);
  if (used) used->assign(P_count, 0);
  const std::vector<CameraFrame> frames = camera_frames(x);
  for_chunks([&](int c) {
    double sum = 0;
    const int end = std::min(P_count, (c + 1) * kChunkPoints);
    Lin lin;
    for (int p = c * kChunkPoints; p < end; ++p) {
      const Point& P = points_[p];
      PhotometricTerm term = P.base;
      for (int t = 0; t < P.num_targets; ++t)
        if (eval(P, targets_[P.first_target + t], x, frames, x.rho[p], &term, false, &lin)) {
          sum += 0.5 * huber_rho(lin.r.squaredNorm(), delta_);
          if (sum2 && used) add_outlier_statistics(P, lin.r, &(*sum2)[p], &(*used)[p]);
        }
    }
    chunk[c] = sum;
  });
  double total = 0;
  for (double c : chunk) total += c;
  return total;
}

namespace {
// Levenberg-Marquardt damping of one coordinate as Ceres applies it: the diagonal of J^T J in
// Ceres' Jacobi-scaled coordinates (column scale 1 / (1 + |J_i|)) clamped to [1e-6, 1e32],
// mapped back to the unscaled coordinates.
double lm_diagonal(double h) {
  const double scale = 1.0 / (1.0 + std::sqrt(std::max(h, 0.0)));
  const double d = std::clamp(h * scale * scale, 1e-6, 1e32);
  return d / (scale * scale);
}
}  // namespace

void NativeWindow::point_schur(double lambda, double min_pivot, Eigen::MatrixXd* S, Eigen::VectorXd* bs,
                               std::vector<double>* s) const {
  const int P_count = static_cast<int>(points_.size());
  s->assign(P_count, 0.0);
  for (int p = 0; p < P_count; ++p) {
    const double pivot = lin_.h_rho[p] + (lambda > 0 ? lambda * lm_diagonal(lin_.h_rho[p]) : 0.0);
    (*s)[p] = pivot > min_pivot ? 1.0 / pivot : 0.0;
  }
  const int n_chunks = num_chunks();
  std::vector<Eigen::MatrixXd> cS(n_chunks);
  std::vector<Eigen::VectorXd> cb(n_chunks);
  for_chunks([&](int c) {
    const int p0 = c * kChunkPoints, n = std::min(P_count, p0 + kChunkPoints) - p0;
    Eigen::MatrixXd W = lin_.V.middleCols(p0, n);
    Eigen::VectorXd y(n);
    for (int q = 0; q < n; ++q) {
      W.col(q) *= std::sqrt((*s)[p0 + q]);
      y(q) = std::sqrt((*s)[p0 + q]) * lin_.b_rho[p0 + q];
    }
    cS[c].setZero(N_, N_);
    cS[c].selfadjointView<Eigen::Lower>().rankUpdate(W);
    cb[c] = W * y;
  });
  S->setZero(N_, N_);
  bs->setZero(N_);
  for (int c = 0; c < n_chunks; ++c) {
    *S += cS[c];
    *bs += cb[c];
  }
  *S = S->selfadjointView<Eigen::Lower>();
}

}  // namespace detail

using namespace detail;

namespace {

using Clock = std::chrono::steady_clock;

// The native problem of one optimize(): the photometric part (NativeWindow) with the affine priors,
// the marginalisation prior and the gauge, over the dense state.
struct NativeProblem {
  NativeWindow& w;
  const WindowOptions& o;
  const MarginalizationPrior& prior;
  std::vector<int> prior_kf;  // keyframe of each prior block
  std::vector<char> free;     // per dense coordinate
  std::vector<int> free_index;  // dense indices of the free coordinates, increasing

  NativeProblem(NativeWindow& window, const WindowOptions& options, const MarginalizationPrior& p,
                const std::map<int64_t, int>& index, int K, int C)
      : w(window), o(options), prior(p) {
    for (const PriorBlock& b : prior.blocks) {
      const auto it = index.find(b.keyframe_id);
      if (it == index.end())
        throw std::logic_error("window: the prior refers to keyframe " + std::to_string(b.keyframe_id) +
                               " which left the window without marginalize()");
      prior_kf.push_back(it->second);
    }
    free.assign(w.dimension(), 0);
    for (int k = 0; k < K; ++k) {
      if (!(prior.empty() && k == 0))  // the gauge until a prior exists
        for (int q = 0; q < 6; ++q) free[w.pose_offset(k) + q] = 1;
      for (int c = 0; c < C; ++c) {
        bool in_prior = false;
        for (size_t i = 0; i < prior.blocks.size(); ++i)
          in_prior = in_prior || (prior.blocks[i].kind == PriorBlock::Kind::kAffine && prior_kf[i] == k &&
                                  prior.blocks[i].camera == c);
        const bool used = w.affine_used(k, c);
        // As in the Ceres problem: a used pair is constant without optimize_affine; a pair only
        // the prior knows stays free.
        if ((used && o.optimize_affine) || (!used && in_prior))
          for (int q = 0; q < 2; ++q) free[w.affine_offset(k, c) + q] = 1;
      }
    }
    for (int i = 0; i < w.dimension(); ++i)
      if (free[i]) free_index.push_back(i);
  }

  int dense_offset(size_t prior_block) const {
    const PriorBlock& b = prior.blocks[prior_block];
    return b.kind == PriorBlock::Kind::kPose ? w.pose_offset(prior_kf[prior_block])
                                             : w.affine_offset(prior_kf[prior_block], b.camera);
  }

  std::vector<std::vector<double>> prior_params(const NativeWindow::State& x) const {
    std::vector<std::vector<double>> params;
    const int C = static_cast<int>(x.ab.size() / (2 * x.T_world_body.size()));
    for (size_t i = 0; i < prior.blocks.size(); ++i) {
      const PriorBlock& b = prior.blocks[i];
      std::vector<double> v(b.ambient_size());
      if (b.kind == PriorBlock::Kind::kPose)
        pose_to_params(x.T_world_body[prior_kf[i]], v.data());
      else
        v = {x.ab[(prior_kf[i] * C + b.camera) * 2], x.ab[(prior_kf[i] * C + b.camera) * 2 + 1]};
      params.push_back(std::move(v));
    }
    return params;
  }

  Eigen::VectorXd prior_residual(const NativeWindow::State& x) const {
    const auto params = prior_params(x);
    std::vector<const double*> ptr;
    for (const auto& v : params) ptr.push_back(v.data());
    return prior.J * prior.delta(ptr) + prior.r0;
  }

  // Cost of the affine priors and the marginalisation prior.
  double prior_cost(const NativeWindow::State& x, int K, int C) const {
    double cost = 0;
    const double ia = 1.0 / o.affine_a_sigma, ib = 1.0 / o.affine_b_sigma;
    for (int k = 0; k < K; ++k)
      for (int c = 0; c < C; ++c)
        if (w.affine_used(k, c)) {
          const double a = ia * x.ab[(k * C + c) * 2], b = ib * x.ab[(k * C + c) * 2 + 1];
          cost += 0.5 * (a * a + b * b);
        }
    if (!prior.empty()) cost += 0.5 * prior_residual(x).squaredNorm();
    return cost;
  }

  // H and b of the whole problem over the dense state (photometric part from w.linearize()).
  void add_priors(const NativeWindow::State& x, int K, int C, Eigen::MatrixXd* H, Eigen::VectorXd* b) const {
    const double ia = 1.0 / o.affine_a_sigma, ib = 1.0 / o.affine_b_sigma;
    for (int k = 0; k < K; ++k)
      for (int c = 0; c < C; ++c)
        if (w.affine_used(k, c)) {
          const int off = w.affine_offset(k, c);
          (*H)(off, off) += ia * ia;
          (*H)(off + 1, off + 1) += ib * ib;
          (*b)(off) += ia * ia * x.ab[(k * C + c) * 2];
          (*b)(off + 1) += ib * ib * x.ab[(k * C + c) * 2 + 1];
        }
    if (prior.empty()) return;
    // Fixed Jacobians (first estimates): tangent Jacobian = prior.J.
    const Eigen::VectorXd r = prior_residual(x);
    for (size_t a = 0; a < prior.blocks.size(); ++a) {
      const int na = prior.blocks[a].tangent_size();
      const auto Ja = prior.J.middleCols(prior.offset(static_cast<int>(a)), na);
      for (size_t c = 0; c < prior.blocks.size(); ++c) {
        const int nc = prior.blocks[c].tangent_size();
        H->block(dense_offset(a), dense_offset(c), na, nc) +=
            Ja.transpose() * prior.J.middleCols(prior.offset(static_cast<int>(c)), nc);
      }
      b->segment(dense_offset(a), na) += Ja.transpose() * r;
    }
  }
};

NativeWindow::State plus(const NativeWindow::State& x, const NativeWindow& w, const Eigen::VectorXd& dx,
                         const std::vector<double>& drho, int K, int C) {
  NativeWindow::State y = x;
  for (int k = 0; k < K; ++k) {
    const Vec6 d = dx.segment<6>(w.pose_offset(k));
    if (d.squaredNorm() > 0) y.T_world_body[k] = SE3::exp(d) * x.T_world_body[k];
    for (int c = 0; c < C; ++c) {
      y.ab[(k * C + c) * 2] += dx(w.affine_offset(k, c));
      y.ab[(k * C + c) * 2 + 1] += dx(w.affine_offset(k, c) + 1);
    }
  }
  for (size_t p = 0; p < y.rho.size(); ++p) y.rho[p] += drho[p];
  return y;
}

// Solves the damped (lambda > 0) or undamped (lambda = 0) normal equations by the Schur complement
// on rho. H, b: the whole problem's camera block and gradient (undamped). False if the reduced
// system is not positive definite.
double ms_since(Clock::time_point t) { return std::chrono::duration<double, std::milli>(Clock::now() - t).count(); }

bool solve_step(const NativeWindow& w, const NativeProblem& prob, const Eigen::MatrixXd& H, const Eigen::VectorXd& b,
                double lambda, NativeWindow::Step* step, double* eliminate_ms = nullptr, double* factor_ms = nullptr) {
  auto t = Clock::now();
  Eigen::MatrixXd S;
  Eigen::VectorXd bs;
  std::vector<double> s;
  w.point_schur(lambda, 0.0, &S, &bs, &s);
  if (eliminate_ms) *eliminate_ms += ms_since(t);
  t = Clock::now();
  const int n = static_cast<int>(prob.free_index.size());
  Eigen::MatrixXd A(n, n);
  Eigen::VectorXd g(n);
  for (int i = 0; i < n; ++i) {
    const int fi = prob.free_index[i];
    g(i) = b(fi) - bs(fi);
    for (int j = 0; j < n; ++j) A(i, j) = H(fi, prob.free_index[j]) - S(fi, prob.free_index[j]);
    if (lambda > 0) A(i, i) += lambda * lm_diagonal(H(fi, fi));
  }
  step->dx.setZero(w.dimension());
  if (n > 0) {
    Eigen::LLT<Eigen::MatrixXd> llt(A);
    if (llt.info() != Eigen::Success) {
      if (factor_ms) *factor_ms += ms_since(t);
      return false;
    }
    const Eigen::VectorXd dxf = -llt.solve(g);
    if (!dxf.allFinite()) {
      if (factor_ms) *factor_ms += ms_since(t);
      return false;
    }
    for (int i = 0; i < n; ++i) step->dx(prob.free_index[i]) = dxf(i);
  }
  const int P = static_cast<int>(w.points().size());
  step->drho.assign(P, 0.0);
  const Eigen::VectorXd vdx = w.V().transpose() * step->dx;
  for (int p = 0; p < P; ++p) step->drho[p] = -s[p] * (w.b_rho()[p] + vdx(p));
  if (factor_ms) *factor_ms += ms_since(t);
  return true;
}

}  // namespace

WindowSummary WindowOptimizer::optimize_native(std::vector<WindowKeyframe>& kfs, std::vector<WindowPoint>& pts) {
  const auto t0 = Clock::now();
  WindowSummary sum;
  const int C = rig_.size();
  WindowState st(kfs, pts, C);
  const int K = st.num_keyframes();
  NativeWindow w(rig_, options_, lamps_, kfs, pts, st, select_points(options_, st, pts, C));
  NativeProblem prob(w, options_, prior_, st.index, K, C);
  sum.build_ms = ms_since(t0);
  for (const auto& P : w.points()) pts[P.index].active = true;
  sum.active_points = static_cast<int>(w.points().size());
  sum.temporal_blocks = w.temporal_blocks();
  sum.stereo_blocks = w.stereo_blocks();
  if (w.targets().empty()) {
    sum.message = "no residuals";
    sum.solve_ms = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
    return sum;
  }

  // Levenberg-Marquardt with Ceres' trust-region rules (LevenbergMarquardtStrategy defaults).
  NativeWindow::State x = w.initial_state();
  auto linearize = [&](const NativeWindow::State& at, Eigen::MatrixXd* H, Eigen::VectorXd* b) {
    const auto t = Clock::now();
    w.linearize(at);
    sum.linearize_ms += ms_since(t);
    *H = w.H();
    *b = w.b();
    prob.add_priors(at, K, C, H, b);
    return w.photometric_cost() + prob.prior_cost(at, K, C);
  };
  auto max_gradient = [&](const Eigen::VectorXd& b) {
    double m = 0;
    for (int i : prob.free_index) m = std::max(m, std::abs(b(i)));
    for (size_t p = 0; p < w.points().size(); ++p) m = std::max(m, std::abs(w.b_rho()[p]));
    return m;
  };
  auto state_norm = [&](const NativeWindow::State& s) {
    double n2 = 0;
    for (int k = 0; k < K; ++k) {
      double q[7];
      pose_to_params(s.T_world_body[k], q);
      if (prob.free[w.pose_offset(k)])
        for (double v : q) n2 += v * v;
      for (int c = 0; c < C; ++c)
        if (prob.free[w.affine_offset(k, c)])
          n2 += s.ab[(k * C + c) * 2] * s.ab[(k * C + c) * 2] + s.ab[(k * C + c) * 2 + 1] * s.ab[(k * C + c) * 2 + 1];
    }
    for (double r : s.rho) n2 += r * r;
    return std::sqrt(n2);
  };
  Eigen::MatrixXd H;
  Eigen::VectorXd b;
  double cost = linearize(x, &H, &b);
  sum.initial_cost = cost;
  double radius = 1e4, decrease_factor = 2.0;
  const double min_relative_decrease = 1e-3, max_radius = 1e16, min_radius = 1e-32;
  const double parameter_tolerance = 1e-8, gradient_tolerance = 1e-10;
  std::string termination = "max iterations";
  int iterations = 0, accepted = 0;
  NativeWindow::Linearization candidate;
  std::vector<double> last_sum2;
  std::vector<int> last_used;
  bool stats_from_last = false;  // outlier statistics of x from the last cost pass (else from w's linearisation)
  bool done = max_gradient(b) <= gradient_tolerance;
  if (done) termination = "gradient tolerance";
  while (!done && iterations < options_.max_iterations) {
    ++iterations;
    const double lambda = 1.0 / radius;
    NativeWindow::Step step;
    bool good = solve_step(w, prob, H, b, lambda, &step, &sum.eliminate_ms, &sum.factor_ms);
    double model_decrease = 0;
    if (good) {
      // Predicted decrease of the undamped model: -(g^T d + 1/2 d^T H d) over (x, rho).
      const Eigen::VectorXd vdx = w.V().transpose() * step.dx;
      double gd = b.dot(step.dx), dHd = step.dx.dot(H * step.dx);
      for (size_t p = 0; p < w.points().size(); ++p) {
        gd += w.b_rho()[p] * step.drho[p];
        dHd += 2.0 * step.drho[p] * vdx(static_cast<int>(p)) + w.h_rho()[p] * step.drho[p] * step.drho[p];
      }
      model_decrease = -(gd + 0.5 * dHd);
      good = std::isfinite(model_decrease) && model_decrease > 0;
    }
    if (good) {
      double step_norm2 = step.dx.squaredNorm();
      for (double d : step.drho) step_norm2 += d * d;
      if (std::sqrt(step_norm2) <= parameter_tolerance * (state_norm(x) + parameter_tolerance)) {
        termination = "parameter tolerance";
        --iterations;  // as Ceres counts: the iteration that only found convergence is not one
        break;
      }
      const NativeWindow::State y = plus(x, w, step.dx, step.drho, K, C);
      // The candidate is linearised at once (its cost comes with it, the same sum in the same
      // order), so an accepted step needs no second pass; in the last iteration only its cost
      // and outlier statistics are needed.
      const bool last = iterations == options_.max_iterations;
      double new_cost;
      if (last) {
        const auto te = Clock::now();
        new_cost = w.cost(y, &last_sum2, &last_used) + prob.prior_cost(y, K, C);
        sum.evaluate_ms += ms_since(te);
      } else {
        const auto tl = Clock::now();
        w.linearize(y, &candidate);
        sum.linearize_ms += ms_since(tl);
        new_cost = candidate.cost + prob.prior_cost(y, K, C);
      }
      const double actual = cost - new_cost;
      if (std::isfinite(new_cost) && std::abs(actual) <= options_.function_tolerance * cost) {
        termination = "function tolerance";
        --iterations;
        break;
      }
      const double ratio = actual / model_decrease;
      if (std::isfinite(new_cost) && ratio > min_relative_decrease) {
        x = y;
        ++accepted;
        radius = std::min(max_radius, radius / std::max(1.0 / 3.0, 1.0 - std::pow(2.0 * ratio - 1.0, 3)));
        decrease_factor = 2.0;
        cost = new_cost;
        if (last) {
          stats_from_last = true;
          break;
        }
        w.swap_linearization(&candidate);
        H = w.H();
        b = w.b();
        prob.add_priors(x, K, C, &H, &b);
        if (max_gradient(b) <= gradient_tolerance) {
          termination = "gradient tolerance";
          break;
        }
        continue;
      }
    }
    radius /= decrease_factor;
    decrease_factor *= 2.0;
    if (radius < min_radius) {
      termination = "trust region radius";
      break;
    }
  }
  sum.ok = std::isfinite(cost);
  sum.iterations = iterations;
  sum.final_cost = cost;
  {
    std::ostringstream m;
    m << "native LM: " << iterations << " iterations (" << accepted << " accepted), cost " << sum.initial_cost
      << " -> " << cost << ", " << termination;
    sum.message = m.str();
  }
  if (sum.ok) {
    for (int k = 0; k < K; ++k) {
      kfs[k].T_world_body = x.T_world_body[k];
      kfs[k].affine.resize(C);
      for (int c = 0; c < C; ++c) kfs[k].affine[c] = {x.ab[(k * C + c) * 2], x.ab[(k * C + c) * 2 + 1]};
    }
    for (size_t p = 0; p < w.points().size(); ++p) pts[w.points()[p].index].rho = x.rho[p];
    // Per-point pattern RMS (weights divided out) over the blocks that still evaluate at x, from
    // the pass that evaluated x.
    const auto to = Clock::now();
    const int P_count = static_cast<int>(w.points().size());
    const std::vector<double>& sum2 = stats_from_last ? last_sum2 : w.linearization().sum2;
    const std::vector<int>& used = stats_from_last ? last_used : w.linearization().used;
    for (int p = 0; p < P_count; ++p) {
      WindowPoint& wp = pts[w.points()[p].index];
      wp.num_residuals = used[p];
      wp.rms = used[p] ? std::sqrt(sum2[p] / (kPatternSize * used[p])) : 0.0;
      if (wp.num_residuals == 0 || wp.rms > options_.outlier_threshold || !(wp.rho >= options_.min_rho) ||
          !std::isfinite(wp.rho)) {
        wp.outlier = true;
        ++sum.new_outliers;
      }
    }
    sum.outlier_ms = ms_since(to);
  }
  sum.solve_ms = ms_since(t0);
  return sum;
}

WindowLinearization WindowOptimizer::linearize_native(const std::vector<WindowKeyframe>& kfs,
                                                      const std::vector<WindowPoint>& pts,
                                                      const std::vector<WindowKeyframe>& at_kfs,
                                                      const std::vector<WindowPoint>& at_pts) const {
  WindowLinearization out;
  if (kfs.empty()) return out;
  const int C = rig_.size();
  WindowState st(kfs, pts, C);
  const int K = st.num_keyframes();
  NativeWindow w(rig_, options_, lamps_, kfs, pts, st, select_points(options_, st, pts, C));
  NativeProblem prob(w, options_, prior_, st.index, K, C);
  out.residual_blocks = w.temporal_blocks() + w.stereo_blocks();
  NativeWindow::State x = w.initial_state();
  for (int k = 0; k < K; ++k) {
    x.T_world_body[k] = at_kfs[k].T_world_body;
    for (int c = 0; c < C && c < static_cast<int>(at_kfs[k].affine.size()); ++c) {
      x.ab[(k * C + c) * 2] = at_kfs[k].affine[c].a;
      x.ab[(k * C + c) * 2 + 1] = at_kfs[k].affine[c].b;
    }
  }
  for (size_t p = 0; p < w.points().size(); ++p) x.rho[p] = at_pts[w.points()[p].index].rho;
  w.linearize(x);
  Eigen::MatrixXd H = w.H();
  Eigen::VectorXd b = w.b();
  prob.add_priors(x, K, C, &H, &b);
  out.cost = w.photometric_cost() + prob.prior_cost(x, K, C);
  NativeWindow::Step step;
  const bool ok = solve_step(w, prob, H, b, 0.0, &step);
  // Free coordinates in the order of WindowLinearization (pose blocks, affine blocks, rho).
  std::vector<int> order;
  for (int k = 0; k < K; ++k)
    if (prob.free[w.pose_offset(k)]) {
      out.pose_blocks.push_back(k);
      for (int q = 0; q < 6; ++q) order.push_back(w.pose_offset(k) + q);
    }
  for (int k = 0; k < K; ++k)
    for (int c = 0; c < C; ++c)
      if (prob.free[w.affine_offset(k, c)]) {
        out.affine_blocks.push_back({k, c});
        order.push_back(w.affine_offset(k, c));
        order.push_back(w.affine_offset(k, c) + 1);
      }
  out.num_camera_coordinates = static_cast<int>(order.size());
  const int P = static_cast<int>(w.points().size());
  out.gradient.resize(out.num_camera_coordinates + P);
  out.gauss_newton_step.resize(ok ? out.num_camera_coordinates + P : 0);
  for (int i = 0; i < out.num_camera_coordinates; ++i) {
    out.gradient(i) = b(order[i]);
    if (ok) out.gauss_newton_step(i) = step.dx(order[i]);
  }
  for (int p = 0; p < P; ++p) {
    out.points.push_back(w.points()[p].index);
    out.gradient(out.num_camera_coordinates + p) = w.b_rho()[p];
    if (ok) out.gauss_newton_step(out.num_camera_coordinates + p) = step.drho[p];
  }
  return out;
}

void WindowOptimizer::marginalize_points_native(int L, const std::vector<WindowKeyframe>& kfs,
                                                const std::vector<WindowPoint>& pts, const WindowState& st,
                                                Eigen::MatrixXd* H, Eigen::VectorXd* b) const {
  NativeWindow w(rig_, options_, lamps_, kfs, pts, st, select_points(options_, st, pts, rig_.size()), L);
  if (w.points().empty()) return;
  w.linearize(w.initial_state());
  // Each point's rho eliminated exactly (no damping); a point without depth information keeps
  // only its camera terms, as the reference does.
  Eigen::MatrixXd S;
  Eigen::VectorXd bs;
  std::vector<double> s;
  w.point_schur(0.0, 1e-12, &S, &bs, &s);
  *H += w.H() - S;
  *b += w.b() - bs;
}

}  // namespace mcvo::vo
