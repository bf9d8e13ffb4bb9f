#include "vo/tracker.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>

#include "vo/photometric.hpp"

namespace mcvo::vo {
namespace {

double huber_energy(double r, double k) {
  const double a = std::abs(r);
  return a <= k ? r * r : 2.0 * k * a - k * k;
}

double exposure_ratio(double t_target, double t_host, bool use) {
  return (use && t_target > 0 && t_host > 0) ? t_target / t_host : 1.0;
}

}  // namespace

bool evaluate_point(const RefPoint& p, const SE3& T_cam_body_target, const SE3& T_target_host,
                    const SE3& T_body_cam_host, const Camera& cam, const cv::Mat& image,
                    const TargetPhotometry& ph, const Vec2& affine, PointResidual* out, bool jacobians) {
  const cv::Mat* vignetting = ph.vignetting;
  const bool active_illumination = ph.active_illumination;
  const std::vector<CameraLamp>* lamps = ph.lamps;
  const Vec3 Pb = T_body_cam_host.rotation() * p.bearing + T_body_cam_host.translation() * p.rho;
  const Mat3 R_th = T_target_host.rotation();
  const Vec3 Y = R_th * Pb + T_target_host.translation() * p.rho;
  const Mat3 R_cb = T_cam_body_target.rotation();
  const Vec3 X = R_cb * Y + T_cam_body_target.translation() * p.rho;
  Vec2 uv;
  Mat23 d_uv_d_X;
  if (!cam.project(X, &uv, jacobians ? &d_uv_d_X : nullptr)) return false;
  if (!std::isfinite(uv.x()) || !std::isfinite(uv.y())) return false;
  out->u_target = uv;
  // Brightness factor of the rig's own light, s, and (for the Jacobian) its gradient by X and by
  // the normal in the target camera.
  double s = 1.0;
  Eigen::RowVector3d d_s_d_X = Eigen::RowVector3d::Zero(), d_s_d_n = Eigen::RowVector3d::Zero();
  const bool lamp_model = active_illumination && lamps && !lamps->empty();
  Vec3 n_body = Vec3::Zero();  // the normal in the target body frame
  if (lamp_model) {
    if (!(p.host_irradiance > 0)) return false;
    n_body = R_th * (T_body_cam_host.rotation() * p.normal);
    const Vec3 n_t = R_cb * n_body;
    Eigen::RowVector3d d_E_d_P, d_E_d_n;
    const double E = lamp_irradiance(*lamps, X / p.rho, n_t, jacobians ? &d_E_d_P : nullptr,
                                     jacobians ? &d_E_d_n : nullptr);
    s = E / p.host_irradiance;
    if (jacobians) {
      d_s_d_X = d_E_d_P / (p.rho * p.host_irradiance);
      d_s_d_n = d_E_d_n / p.host_irradiance;
    }
  } else if (active_illumination) {
    const double n2 = X.squaredNorm();
    s = 1.0 / n2;
    d_s_d_X = -2.0 * X.transpose() / (n2 * n2);
  }
  PatternVignetting vt;
  if (!sample_vignetting(vignetting, uv.x(), uv.y(), &vt)) return false;
  const double gain = ph.exposure_ratio * std::exp(affine.x());
  Eigen::Matrix<double, 3, 6> d_X_d_pose;
  Eigen::Matrix<double, 2, 6> d_uv_d_pose;
  Eigen::Matrix<double, 1, 6> d_s_d_pose;
  if (jacobians) {
    d_X_d_pose.leftCols<3>() = R_cb * p.rho;
    d_X_d_pose.rightCols<3>() = -R_cb * hat(Y);
    d_uv_d_pose = d_uv_d_X * d_X_d_pose;
    d_s_d_pose = d_s_d_X * d_X_d_pose;
    // The normal turns with the rotation only: n_t = R_cb exp(w) R_th R_bc n_h.
    if (lamp_model) d_s_d_pose.rightCols<3>() -= d_s_d_n * R_cb * hat(n_body);
  }
  for (int k = 0; k < kPatternSize; ++k) {
    float v, gx, gy;
    if (!sample_bilinear(image, uv.x() + kPattern[k][0], uv.y() + kPattern[k][1], &v, &gx, &gy)) return false;
    const double host = p.host[k] * vt.v[k];  // the host radiance as the target's pixel sees it
    const double predicted = gain * s * host + affine.y();
    // Beyond the white level the sensor clips: the prediction does too, and no longer depends on
    // the parameters (only the image term of the Jacobian remains).
    const bool clipped = predicted > ph.white_level;
    out->r[k] = v - (clipped ? ph.white_level : predicted);
    out->grad_sq[k] = static_cast<double>(gx) * gx + static_cast<double>(gy) * gy;
    if (jacobians) {
      out->d_r_d_pose.row(k) = gx * d_uv_d_pose.row(0) + gy * d_uv_d_pose.row(1);
      if (clipped) {
        out->d_r_d_affine.row(k).setZero();
        continue;
      }
      if (active_illumination) out->d_r_d_pose.row(k) -= gain * host * d_s_d_pose;
      if (vignetting)
        out->d_r_d_pose.row(k) -=
            (gain * s * p.host[k]) * (vt.d_v_du[k] * d_uv_d_pose.row(0) + vt.d_v_dv[k] * d_uv_d_pose.row(1));
      out->d_r_d_affine(k, 0) = -gain * s * host;
      out->d_r_d_affine(k, 1) = -1.0;
    }
  }
  return true;
}

Tracker::Tracker(const Rig& rig, const PhotometricOptions& photometric, const TrackerOptions& options)
    : rig_(rig), photo_(photometric), opt_(options) {
  for (const auto& c : rig_.cameras) {
    T_cam_body_.push_back(c.T_body_cam.inverse());
    lamps_.push_back(photo_.active_illumination ? lamps_in_camera(rig_.illuminators, T_cam_body_.back())
                                                : std::vector<CameraLamp>{});
  }
}

TargetPhotometry Tracker::photometry(int cam, const CameraPyramid& target, int level) const {
  TargetPhotometry ph;
  ph.vignetting = target.vignetting_at(level);
  ph.exposure_ratio = exposure_ratio(target.exposure_s, host_exposure_[cam], photo_.use_exposure);
  ph.active_illumination = photo_.active_illumination;
  ph.lamps = &lamps_[cam];
  ph.white_level = photo_.white_level;
  return ph;
}

int Tracker::reference_points() const {
  if (levels_.empty()) return 0;
  int n = 0;
  for (const auto& c : levels_[0]) n += static_cast<int>(c.size());
  return n;
}

void Tracker::set_reference(const Keyframe& kf) {
  const int ncam = rig_.size();
  int nlev = kf.pyramids.cams.empty() ? 0 : kf.pyramids.cams[0].levels();
  for (const auto& c : kf.pyramids.cams) nlev = std::min(nlev, c.levels());
  levels_.assign(nlev, std::vector<std::vector<RefPoint>>(ncam));
  host_exposure_.assign(ncam, 0.0);
  for (int c = 0; c < ncam; ++c) {
    const CameraPyramid& pyr = kf.pyramids.cams[c];
    host_exposure_[c] = pyr.exposure_s;
    const double b_host = c < static_cast<int>(kf.affine.size()) ? kf.affine[c].b : 0.0;
    // The lamps' irradiance at each point (lamp model only): the same at every level.
    std::vector<double> irradiance(kf.points[c].size(), 0.0);
    if (!lamps_[c].empty())
      for (size_t i = 0; i < kf.points[c].size(); ++i) {
        const MapPoint& mp = kf.points[c][i];
        if (mp.active && mp.rho > 0) irradiance[i] = lamp_irradiance(lamps_[c], mp.bearing / mp.rho, mp.normal);
      }
    for (int l = 0; l < nlev; ++l) {
      const double scale = 1.0 / static_cast<double>(1 << l);
      const cv::Mat& im = pyr.image[l];
      // At coarse levels keep one point per level pixel: finer detail is averaged away anyway.
      std::vector<uint8_t> taken(l >= 2 ? static_cast<size_t>(im.cols) * im.rows : 0, 0);
      for (size_t i = 0; i < kf.points[c].size(); ++i) {
        const MapPoint& mp = kf.points[c][i];
        if (!mp.active || !(mp.rho > 0)) continue;
        RefPoint rp;
        rp.bearing = mp.bearing;
        rp.rho = mp.rho;
        rp.normal = mp.normal;
        if (!lamps_[c].empty()) {
          // Points the lamps do not reach carry no brightness to predict.
          rp.host_irradiance = irradiance[i];
          if (!(rp.host_irradiance > 0)) continue;
        }
        rp.u = (mp.u.array() + 0.5) * scale - 0.5;
        rp.index = static_cast<int>(i);
        if (l >= 2) {
          const int x = static_cast<int>(std::lround(rp.u.x())), y = static_cast<int>(std::lround(rp.u.y()));
          if (x < 0 || y < 0 || x >= im.cols || y >= im.rows) continue;
          uint8_t& t = taken[static_cast<size_t>(y) * im.cols + x];
          if (t) continue;
          t = 1;
        }
        PatternVignetting vh;
        bool ok = sample_vignetting(pyr.vignetting_at(l), rp.u.x(), rp.u.y(), &vh);
        for (int k = 0; k < kPatternSize && ok; ++k) {
          float v;
          ok = sample_bilinear(im, rp.u.x() + kPattern[k][0], rp.u.y() + kPattern[k][1], &v);
          rp.host[k] = static_cast<float>((v - b_host) / vh.v[k]);
        }
        if (ok) levels_[l][c].push_back(rp);
      }
      // Coarser levels need fewer points (blurred, fewer pixels): keep about n0 / 2^l, at least
      // 300 per camera, evenly over the list (which runs over the image), so that the whole
      // coarse-to-fine pass costs about twice the finest level.
      if (l > 0) {
        auto& v = levels_[l][c];
        const size_t n0 = levels_[0][c].size();
        const size_t keep = std::max<size_t>(300, n0 >> l);
        if (v.size() > keep) {
          std::vector<RefPoint> sub;
          sub.reserve(keep);
          for (size_t i = 0; i < keep; ++i) sub.push_back(v[i * v.size() / keep]);
          v.swap(sub);
        }
      }
    }
  }
}

void Tracker::evaluate(int level, const FramePyramids& target, const TrackState& s, const TrackState& prior,
                       double cutoff, bool build, Accum* acc) const {
  const int ncam = rig_.size();
  const int dim = 6 + 2 * ncam;
  if (build) {
    acc->H.setZero(dim, dim);
    acc->b.setZero(dim);
  }
  acc->energy = 0;
  acc->residuals = acc->inlier_residuals = acc->points = acc->inlier_points = 0;
  acc->inliers_per_camera.assign(ncam, 0);
  acc->flow = acc->flow_rf = 0;
  const double k = photo_.huber;
  const double c2 = photo_.gradient_c * photo_.gradient_c;
  const double outlier_energy = kPatternSize * huber_energy(cutoff, k);
  const SE3 T_rf(Quat::Identity(), s.T_target_host.translation());
  PointResidual pr;
  for (int c = 0; c < ncam; ++c) {
    const CameraPyramid& tp = target.cams[c];
    if (level >= tp.levels()) continue;
    const Camera& cam = tp.camera[level];
    const cv::Mat& im = tp.image[level];
    const SE3& T_bc = rig_.cameras[c].T_body_cam;
    const TargetPhotometry ph = photometry(c, tp, level);
    Eigen::Matrix<double, 8, 8> Hc = Eigen::Matrix<double, 8, 8>::Zero();
    Eigen::Matrix<double, 8, 1> bc = Eigen::Matrix<double, 8, 1>::Zero();
    for (const RefPoint& p : levels_[level][c]) {
      if (!evaluate_point(p, T_cam_body_[c], s.T_target_host, T_bc, cam, im, ph, s.affine[c], &pr, build))
        continue;
      ++acc->points;
      double ss = 0;
      for (int i = 0; i < kPatternSize; ++i) ss += pr.r[i] * pr.r[i];
      if (ss > kPatternSize * cutoff * cutoff) {
        acc->energy += outlier_energy;
        acc->residuals += kPatternSize;
        continue;
      }
      ++acc->inlier_points;
      ++acc->inliers_per_camera[c];
      acc->residuals += kPatternSize;
      acc->inlier_residuals += kPatternSize;
      for (int i = 0; i < kPatternSize; ++i) {
        const double r = pr.r[i];
        const double wg = c2 / (c2 + pr.grad_sq[i]);
        const double wh = std::abs(r) <= k ? 1.0 : k / std::abs(r);
        acc->energy += wg * huber_energy(r, k);
        if (build) {
          Eigen::Matrix<double, 8, 1> J;
          J.head<6>() = pr.d_r_d_pose.row(i).transpose();
          J.tail<2>() = pr.d_r_d_affine.row(i).transpose();
          const double w = wg * wh;
          Hc.selfadjointView<Eigen::Upper>().rankUpdate(J, w);
          bc += (w * r) * J;
        }
      }
      if (level == 0) {
        const Vec2 u0 = p.u;
        acc->flow += (pr.u_target - u0).norm();
        const Vec3 Pb = T_bc.rotation() * p.bearing + T_bc.translation() * p.rho;
        const Vec3 X = T_cam_body_[c].rotation() * (T_rf.rotation() * Pb + T_rf.translation() * p.rho) +
                       T_cam_body_[c].translation() * p.rho;
        Vec2 q;
        if (cam.project(X, &q)) acc->flow_rf += (q - u0).norm();
      }
    }
    if (build) {
      Hc.triangularView<Eigen::Lower>() = Hc.transpose();
      const int ai = 6 + 2 * c;
      acc->H.topLeftCorner<6, 6>() += Hc.topLeftCorner<6, 6>();
      acc->H.block<6, 2>(0, ai) += Hc.topRightCorner<6, 2>();
      acc->H.block<2, 6>(ai, 0) += Hc.bottomLeftCorner<2, 6>();
      acc->H.block<2, 2>(ai, ai) += Hc.bottomRightCorner<2, 2>();
      acc->b.head<6>() += bc.head<6>();
      acc->b.segment<2>(ai) += bc.tail<2>();
    }
    // Weak prior keeps the affine parameters of textureless or unseen cameras determined.
    const Vec2 d = s.affine[c] - prior.affine[c];
    acc->energy += opt_.affine_prior_a * d.x() * d.x() + opt_.affine_prior_b * d.y() * d.y();
    if (build) {
      const int ai = 6 + 2 * c;
      acc->H(ai, ai) += opt_.affine_prior_a;
      acc->H(ai + 1, ai + 1) += opt_.affine_prior_b;
      acc->b(ai) += opt_.affine_prior_a * d.x();
      acc->b(ai + 1) += opt_.affine_prior_b * d.y();
    }
  }
  if (acc->inlier_points > 0) {
    acc->flow /= acc->inlier_points;
    acc->flow_rf /= acc->inlier_points;
  }
}

TrackState Tracker::apply(const TrackState& s, const Eigen::VectorXd& dx) const {
  TrackState n = s;
  n.T_target_host = SE3::exp(dx.head<6>()) * s.T_target_host;
  for (int c = 0; c < rig_.size(); ++c) n.affine[c] += dx.segment<2>(6 + 2 * c);
  return n;
}

Tracker::Accum Tracker::optimize_level(int level, const FramePyramids& target, TrackState* s,
                                       const TrackState& prior, int iterations, double* cutoff) const {
  Accum cur;
  evaluate(level, target, *s, prior, *cutoff, true, &cur);
  for (int rep = 0; rep < 3; ++rep) {
    if (cur.points == 0 || cur.inlier_points >= (1.0 - opt_.outlier_repeat_ratio) * cur.points) break;
    *cutoff *= 2.0;
    evaluate(level, target, *s, prior, *cutoff, true, &cur);
  }
  double lambda = opt_.lambda_init;
  for (int it = 0; it < iterations; ++it) {
    if (cur.inlier_points < 6) break;
    Eigen::MatrixXd A = cur.H;
    A.diagonal() *= (1.0 + lambda);
    A.diagonal().array() += 1e-9;
    const Eigen::VectorXd dx = A.ldlt().solve(-cur.b);
    if (!dx.allFinite()) break;
    TrackState cand = apply(*s, dx);
    Accum next;
    evaluate(level, target, cand, prior, *cutoff, true, &next);
    if (next.points > 0 && next.mean() < cur.mean()) {
      *s = cand;
      cur = std::move(next);
      lambda = std::max(lambda * 0.25, 1e-7);
      // Converged when the step moves points by ~0.03 level pixels (1e-4 rad at f = 320 on level
      // 0, scaled with the level): further iterations only cost time.
      if (dx.head<6>().norm() < 1e-4 * (1 << level) && dx.tail(dx.size() - 6).lpNorm<Eigen::Infinity>() < 1e-3)
        break;
    } else {
      lambda = lambda == 0 ? 1e-4 : lambda * 4.0;
      if (lambda > 1e5) break;
    }
  }
  return cur;
}

TrackResult Tracker::track(const FramePyramids& target, const TrackState& init, int coarsest) const {
  TrackResult res;
  res.state = init;
  if (levels_.empty()) {
    res.failure = "no reference";
    return res;
  }
  int top = num_levels() - 1;
  for (const auto& c : target.cams) top = std::min(top, c.levels() - 1);
  if (coarsest >= 0) top = std::min(top, coarsest);
  TrackState s = init;
  Accum acc;
  for (int l = top; l >= 0; --l) {
    double cutoff = photo_.outlier_threshold;
    const int iters = l < static_cast<int>(opt_.iterations.size()) ? static_cast<int>(opt_.iterations[l]) : 10;
    acc = optimize_level(l, target, &s, init, iters, &cutoff);
    if (!s.T_target_host.is_finite()) break;
  }
  res.state = s;
  res.num_points = acc.points;
  res.inlier_points = acc.inlier_points;
  res.num_residuals = acc.inlier_residuals;
  res.inliers_per_camera = acc.inliers_per_camera;
  res.mean_flow = acc.flow;
  res.mean_flow_rotation_free = acc.flow_rf;
  res.rmse = std::sqrt(acc.mean());
  // Pose uncertainty after eliminating the affine parameters.
  res.translation_std_m = res.rotation_std_deg = 1e30;
  if (acc.H.rows() > 6) {
    const int na = static_cast<int>(acc.H.rows()) - 6;
    const Eigen::MatrixXd Haa = acc.H.bottomRightCorner(na, na);
    const Eigen::MatrixXd Hpa = acc.H.topRightCorner(6, na);
    const Mat6 S = acc.H.topLeftCorner<6, 6>() - Hpa * Haa.ldlt().solve(Hpa.transpose());
    Eigen::SelfAdjointEigenSolver<Mat6> es(S);
    if (es.info() == Eigen::Success && es.eigenvalues().minCoeff() > 1e-12 * std::max(1.0, es.eigenvalues().maxCoeff())) {
      const Mat6 cov = es.eigenvectors() * es.eigenvalues().cwiseInverse().asDiagonal() * es.eigenvectors().transpose() *
                       std::max(1.0, acc.mean());
      res.translation_std_m = std::sqrt(cov.topLeftCorner<3, 3>().diagonal().maxCoeff());
      res.rotation_std_deg = std::sqrt(cov.bottomRightCorner<3, 3>().diagonal().maxCoeff()) * 180.0 / M_PI;
    }
  }
  bool affine_ok = true;
  for (const Vec2& a : s.affine) affine_ok = affine_ok && a.allFinite() && std::abs(a.x()) <= opt_.max_affine_a;
  if (!s.T_target_host.is_finite() || !std::isfinite(res.rmse)) {
    res.failure = "non-finite";
  } else if ((s.T_target_host * init.T_target_host.inverse()).translation().norm() > opt_.max_step_m) {
    // Measured from the initial guess, not from the keyframe: a keyframe several frames back
    // (KITTI: 1.2 m per frame) is no sign of divergence, a jump away from the prediction is.
    res.failure = "diverged (translation)";
  } else if (!affine_ok) {
    res.failure = "diverged (affine)";
  } else if (res.inlier_points < opt_.min_inliers) {
    res.failure = "too few inliers";
  } else if (res.inlier_points < opt_.min_inlier_ratio * res.num_points) {
    res.failure = "mostly outliers";
  } else if (!(res.translation_std_m <= opt_.max_translation_std_m) ||
             !(res.rotation_std_deg <= opt_.max_rotation_std_deg)) {
    res.failure = "pose not constrained";
  } else {
    res.ok = true;
  }
  return res;
}

double Tracker::screen(const FramePyramids& target, TrackState* state, int iterations) const {
  if (levels_.empty()) return 1e30;
  int top = num_levels() - 1;
  for (const auto& c : target.cams) top = std::min(top, c.levels() - 1);
  double cutoff = photo_.outlier_threshold;
  const TrackState prior = *state;
  Accum acc = optimize_level(top, target, state, prior, iterations, &cutoff);
  // Normalise by the cut reached so that a hypothesis needing a doubled cut ranks lower.
  return acc.points > 0 ? acc.mean() * (cutoff / photo_.outlier_threshold) : 1e30;
}

std::vector<std::vector<bool>> Tracker::outliers(const FramePyramids& target, const TrackState& s,
                                                 std::vector<std::vector<Vec2>>* uv) const {
  std::vector<std::vector<bool>> out(rig_.size());
  if (uv) uv->assign(rig_.size(), {});
  const Vec2 nan(std::nan(""), std::nan(""));
  if (levels_.empty()) return out;
  PointResidual pr;
  for (int c = 0; c < rig_.size(); ++c) {
    const CameraPyramid& tp = target.cams[c];
    const TargetPhotometry ph = photometry(c, tp, 0);
    for (const RefPoint& p : levels_[0][c]) {
      if (static_cast<int>(out[c].size()) <= p.index) out[c].resize(p.index + 1, false);
      if (uv && static_cast<int>((*uv)[c].size()) <= p.index) (*uv)[c].resize(p.index + 1, nan);
      if (!evaluate_point(p, T_cam_body_[c], s.T_target_host, rig_.cameras[c].T_body_cam, tp.camera[0],
                          tp.image[0], ph, s.affine[c], &pr, false)) {
        out[c][p.index] = true;
        continue;
      }
      if (uv) (*uv)[c][p.index] = pr.u_target;
      double ss = 0;
      for (double r : pr.r) ss += r * r;
      out[c][p.index] = ss > kPatternSize * photo_.outlier_threshold * photo_.outlier_threshold;
    }
  }
  return out;
}

}  // namespace mcvo::vo
