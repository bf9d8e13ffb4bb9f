#include "experiments/harness/alignment.hpp"

#include <Eigen/Eigenvalues>
#include <Eigen/SVD>
#include <cmath>

#include "core/error.hpp"

namespace mcvo::harness {

std::string to_string(AlignMethod m) {
  switch (m) {
    case AlignMethod::kNone: return "none";
    case AlignMethod::kSe3: return "se3";
    case AlignMethod::kSim3: return "sim3";
    case AlignMethod::kFirst: return "first";
  }
  return "?";
}

AlignMethod parse_align_method(const std::string& s, const std::string& what) {
  if (s == "none") return AlignMethod::kNone;
  if (s == "se3") return AlignMethod::kSe3;
  if (s == "sim3") return AlignMethod::kSim3;
  if (s == "first") return AlignMethod::kFirst;
  throw InputError("", 0, what, "none|se3|sim3|first, got '" + s + "'");
}

std::string to_string(DegenerateRoll r) {
  switch (r) {
    case DegenerateRoll::kOrientation: return "orientation";
    case DegenerateRoll::kFirstPose: return "first-pose";
    case DegenerateRoll::kPositions: return "positions";
  }
  return "?";
}

DegenerateRoll parse_degenerate_roll(const std::string& s, const std::string& what) {
  if (s == "orientation") return DegenerateRoll::kOrientation;
  if (s == "first-pose") return DegenerateRoll::kFirstPose;
  if (s == "positions") return DegenerateRoll::kPositions;
  throw InputError("", 0, what, "orientation|first-pose|positions, got '" + s + "'");
}

std::string AlignmentOptions::check() const {
  if (first_n < 0) return "first_n must be >= 0";
  if (!(rank_one_sv_ratio >= 0.0 && rank_one_sv_ratio < 1.0)) return "rank_one_sv_ratio must be in [0, 1)";
  return "";
}

double singular_value_ratio(const std::vector<Vec3>& p) {
  if (p.size() < 2) return 0.0;
  Vec3 mu = Vec3::Zero();
  for (const Vec3& x : p) mu += x;
  mu /= double(p.size());
  Mat3 cov = Mat3::Zero();
  for (const Vec3& x : p) cov += (x - mu) * (x - mu).transpose();
  // Singular values of the centred n x 3 matrix are the square roots of cov's eigenvalues.
  const Vec3 ev = Eigen::SelfAdjointEigenSolver<Mat3>(cov).eigenvalues();  // ascending
  return ev(2) > 0 ? std::sqrt(std::max(0.0, ev(1)) / ev(2)) : 0.0;
}

SE3 Alignment::apply(const SE3& T) const {
  return SE3(Mat3(R * T.rotation()), Vec3(scale * (R * T.translation()) + t));
}

Alignment umeyama(const std::vector<Vec3>& src, const std::vector<Vec3>& dst, bool with_scale,
                  double rank_one_sv_ratio) {
  const size_t n = src.size();
  if (n != dst.size()) throw InputError("", 0, "align", "as many estimate as ground-truth positions");
  if (n < 3) {
    throw InputError("", 0, "align", "at least 3 matched poses for Umeyama alignment, got " + std::to_string(n));
  }
  Vec3 mu_s = Vec3::Zero(), mu_d = Vec3::Zero();
  for (size_t i = 0; i < n; ++i) {
    if (!src[i].allFinite() || !dst[i].allFinite()) {
      throw InputError("", 0, "align", "finite positions (pair " + std::to_string(i) + ")");
    }
    mu_s += src[i];
    mu_d += dst[i];
  }
  mu_s /= double(n);
  mu_d /= double(n);
  Mat3 cov_s = Mat3::Zero(), cross = Mat3::Zero();
  double var_s = 0.0, var_d = 0.0;
  for (size_t i = 0; i < n; ++i) {
    const Vec3 a = src[i] - mu_s, b = dst[i] - mu_d;
    cov_s += a * a.transpose();
    cross += b * a.transpose();
    var_s += a.squaredNorm();
    var_d += b.squaredNorm();
  }
  cov_s /= double(n);
  cross /= double(n);
  var_s /= double(n);
  var_d /= double(n);
  // Relative to the positions' magnitude so the test is unit-free.
  const double mag = std::max({1.0, mu_s.squaredNorm(), mu_d.squaredNorm()});
  if (var_s <= 1e-18 * mag || var_d <= 1e-18 * mag) {
    throw InputError("", 0, "align",
                     "positions that span some distance; the matched positions are all (nearly) "
                     "the same point, so no rotation is determined");
  }
  Alignment al;
  al.method = with_scale ? AlignMethod::kSim3 : AlignMethod::kSe3;
  al.pairs_used = static_cast<int>(n);
  Eigen::SelfAdjointEigenSolver<Mat3> eig(cov_s);
  const Vec3 ev = eig.eigenvalues();  // ascending
  al.eigen_ratio = ev(2) > 0 ? std::max(0.0, ev(1)) / ev(2) : 0.0;
  al.sv_ratio = std::sqrt(al.eigen_ratio);
  al.near_rank_one = al.sv_ratio < rank_one_sv_ratio;
  Eigen::JacobiSVD<Mat3> svd(cross, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Mat3 S = Mat3::Identity();
  if (svd.matrixU().determinant() * svd.matrixV().determinant() < 0) {
    S(2, 2) = -1;  // the best orthogonal matrix would be a reflection
    al.reflection_corrected = true;
  }
  al.R = svd.matrixU() * S * svd.matrixV().transpose();
  al.scale = with_scale ? (svd.singularValues().asDiagonal() * S).trace() / var_s : 1.0;
  if (!(al.scale > 0.0) || !std::isfinite(al.scale)) {
    throw InputError("", 0, "align", "a positive Sim(3) scale; the positions are degenerate");
  }
  al.t = mu_d - al.scale * al.R * mu_s;
  return al;
}

namespace {

// Rotation by angle theta about the unit axis u (Rodrigues).
Mat3 axis_rotation(const Vec3& u, double theta) {
  Mat3 K;
  K << 0, -u.z(), u.y(), u.z(), 0, -u.x(), -u.y(), u.x(), 0;
  return Mat3::Identity() + std::sin(theta) * K + (1.0 - std::cos(theta)) * K * K;
}

// Principal direction (unit eigenvector of the largest covariance eigenvalue) and mean.
Vec3 principal_axis(const std::vector<Vec3>& p, Vec3* mean) {
  Vec3 mu = Vec3::Zero();
  for (const Vec3& x : p) mu += x;
  mu /= double(p.size());
  Mat3 cov = Mat3::Zero();
  for (const Vec3& x : p) cov += (x - mu) * (x - mu).transpose();
  *mean = mu;
  return Eigen::SelfAdjointEigenSolver<Mat3>(cov).eigenvectors().col(2).normalized();
}

}  // namespace

// Degenerate (nearly collinear) positions: the positions fix only the travel axis, so the
// rotation is R = Rot(a_gt, theta) * R0, with R0 the smallest rotation taking the estimate's axis
// onto the ground truth's (signs matched so that the along-track coordinates correlate
// positively) and theta from the orientations: minimising sum |Rot R0 R_est,i - R_gt,i|_F^2 means
// maximising tr(Rot M), M = sum R0 R_est,i R_gt,i^T, which for Rot = u u^T + cos(theta)(I - u u^T)
// + sin(theta)[u]x is A cos(theta) + B sin(theta) + const: theta = atan2(B, A) with
// A = tr M - u^T M u, B = tr([u]x M). Scale and translation are then the least-squares ones.
static void fix_degenerate_roll(const std::vector<Vec3>& src, const std::vector<Vec3>& dst,
                                const std::vector<Mat3>& R_gt, const std::vector<Mat3>& R_est,
                                DegenerateRoll how, Alignment* al) {
  if (how == DegenerateRoll::kPositions) {
    al->roll_source = "undetermined";
    return;
  }
  Vec3 mu_s, mu_d;
  const Vec3 a_e = principal_axis(src, &mu_s);
  Vec3 a_g = principal_axis(dst, &mu_d);
  double corr = 0.0;
  for (size_t i = 0; i < src.size(); ++i) corr += (src[i] - mu_s).dot(a_e) * (dst[i] - mu_d).dot(a_g);
  if (corr < 0) a_g = -a_g;
  const Mat3 R0 = Quat::FromTwoVectors(a_e, a_g).toRotationMatrix();
  Mat3 M = Mat3::Zero();
  const size_t used = how == DegenerateRoll::kFirstPose ? 1 : R_gt.size();
  for (size_t i = 0; i < used; ++i) M += R0 * R_est[i] * R_gt[i].transpose();
  Mat3 K;
  K << 0, -a_g.z(), a_g.y(), a_g.z(), 0, -a_g.x(), -a_g.y(), a_g.x(), 0;
  const double A = M.trace() - a_g.dot(M * a_g);
  const double B = (K * M).trace();
  const double theta = std::atan2(B, A);
  al->R = axis_rotation(a_g, theta) * R0;
  al->reflection_corrected = false;
  if (al->method == AlignMethod::kSim3) {
    double num = 0.0, den = 0.0;
    for (size_t i = 0; i < src.size(); ++i) {
      num += (al->R * (src[i] - mu_s)).dot(dst[i] - mu_d);
      den += (src[i] - mu_s).squaredNorm();
    }
    al->scale = num / den;
    if (!(al->scale > 0.0) || !std::isfinite(al->scale)) {
      throw InputError("", 0, "align", "a positive Sim(3) scale; the positions are degenerate");
    }
  }
  al->t = mu_d - al->scale * al->R * mu_s;
  al->roll_source = to_string(how);
}

Alignment align(const std::vector<SE3>& T_world_gt, const std::vector<SE3>& T_world_est,
                const AlignmentOptions& o) {
  if (const std::string why = o.check(); !why.empty()) throw InputError("", 0, "alignment", why);
  const size_t n_all = std::min(T_world_gt.size(), T_world_est.size());
  const size_t n = o.first_n > 0 ? std::min<size_t>(n_all, static_cast<size_t>(o.first_n)) : n_all;
  Alignment al;
  al.method = o.method;
  switch (o.method) {
    case AlignMethod::kNone: al.pairs_used = 0; return al;
    case AlignMethod::kFirst: {
      if (n_all == 0) throw InputError("", 0, "align", "at least one matched pose");
      const SE3 T = T_world_gt[0] * T_world_est[0].inverse();
      al.R = T.rotation();
      al.t = T.translation();
      al.pairs_used = 1;
      return al;
    }
    case AlignMethod::kSe3:
    case AlignMethod::kSim3: {
      std::vector<Vec3> src(n), dst(n);
      for (size_t i = 0; i < n; ++i) {
        src[i] = T_world_est[i].translation();
        dst[i] = T_world_gt[i].translation();
      }
      al = umeyama(src, dst, o.method == AlignMethod::kSim3, o.rank_one_sv_ratio);
      al.sv_ratio = std::min(al.sv_ratio, singular_value_ratio(dst));
      al.near_rank_one = al.sv_ratio < o.rank_one_sv_ratio;
      if (al.near_rank_one) {
        std::vector<Mat3> R_gt(n), R_est(n);
        for (size_t i = 0; i < n; ++i) {
          R_gt[i] = T_world_gt[i].rotation();
          R_est[i] = T_world_est[i].rotation();
        }
        fix_degenerate_roll(src, dst, R_gt, R_est, o.degenerate_roll, &al);
      }
      return al;
    }
  }
  return al;
}

}  // namespace mcvo::harness
