#pragma once
// Pieces of the window problem shared by its two solvers (Ceres in window_optimizer.cpp, the
// native one in native_solver.cpp): the parameter storage, the point budget, which targets a
// point gets, and the linearisation of one temporal block. Internal to vo/mapping.
#include <map>
#include <vector>

#include <Eigen/Core>

#include "vo/mapping/window_optimizer.hpp"

namespace mcvo::vo::detail {

using Mat83 = Eigen::Matrix<double, kPatternSize, 3, Eigen::RowMajor>;
using Mat82 = Eigen::Matrix<double, kPatternSize, 2, Eigen::RowMajor>;
using Mat86 = Eigen::Matrix<double, kPatternSize, 6, Eigen::RowMajor>;
using Mat87 = Eigen::Matrix<double, kPatternSize, 7, Eigen::RowMajor>;
using Vec8 = Eigen::Matrix<double, kPatternSize, 1>;

// The parameter blocks of one window, in the layout Ceres wants. Ceres keeps elimination groups
// as sets ordered by address, so the order of the reduced camera system (and with it the rounding
// of its factorisation) follows the blocks' addresses: all pose and affine blocks live in one
// allocation, in keyframe order, so that this order is the same in every run whatever the heap
// looked like (separate allocations made repeated runs differ in the last bits, and the
// difference grew through the keyframe decisions).
class WindowState {
 public:
  std::map<int64_t, int> index;  // keyframe id -> index
  std::vector<double> rho;

  WindowState(const std::vector<WindowKeyframe>& kfs, const std::vector<WindowPoint>& pts, int C);
  int num_keyframes() const { return K_; }
  int num_cameras() const { return C_; }
  double* pose(int k) { return blocks_.data() + 7 * static_cast<size_t>(k); }
  double* affine(int k, int c) { return blocks_.data() + affine_offset(k, c); }
  const double* pose(int k) const { return blocks_.data() + 7 * static_cast<size_t>(k); }
  const double* affine(int k, int c) const { return blocks_.data() + affine_offset(k, c); }

 private:
  size_t affine_offset(int k, int c) const {
    return 7 * static_cast<size_t>(K_) + 2 * (static_cast<size_t>(k) * C_ + c);
  }
  int K_, C_;
  std::vector<double> blocks_;  // [pose 0..K-1 (7 each) | affine (k, c) (2 each)]
};

double exposure_ratio(const WindowKeyframe& host, int hc, const WindowKeyframe& target, int tc, bool use);
const cv::Mat* vignetting_of(const WindowKeyframe& kf, int cam);

// Points inside the per-camera budget, not outliers, hosted in the window (increasing index).
std::vector<int> select_points(const WindowOptions& o, const WindowState& st, const std::vector<WindowPoint>& pts,
                               int C);

// One residual block of a point: the target keyframe-camera and the photometric term (host side
// filled, target side set).
struct PointTarget {
  int target_kf = 0, target_cam = 0;
  bool stereo = false;
  PhotometricTerm term;
};

// The targets of a point hosted by keyframe h, camera i at the current estimate: every other
// keyframe-camera (and the other cameras of h with static stereo) that the point projects into
// with margin image_margin and whose residual evaluates. Empty if the host pattern is unusable.
std::vector<PointTarget> build_point_targets(const Rig& rig, const WindowOptions& o,
                                             const std::vector<std::vector<CameraLamp>>& lamps,
                                             const std::vector<WindowKeyframe>& kfs, const WindowState& st, int h,
                                             int i, const Vec2& uv, double rho);

// Residual of a temporal block with tangent Jacobians (left perturbations of both poses);
// J_target = -J_host.
struct TemporalLinearization {
  Vec8 r;
  Mat86 J_host, J_target;
  Mat82 J_ab_host, J_ab_target;
  Vec8 J_rho;
};
bool linearize_temporal(const PhotometricTerm& term, const SE3& T_world_host, const SE3& T_world_target,
                        const SE3& T_body_cam_host, const SE3& T_cam_body_target, const double* ab_h,
                        const double* ab_t, double rho, bool want_jacobians, TemporalLinearization* out);

// Ceres' HuberLoss on the squared norm s of a block: cost 1/2 rho(s) and the weight rho'(s) that
// its corrector applies (rho'' <= 0 everywhere, so the correction is the plain IRLS weight).
inline double huber_rho(double s, double delta) {
  return s <= delta * delta ? s : 2.0 * delta * std::sqrt(s) - delta * delta;
}
inline double huber_weight(double s, double delta) {
  return s <= delta * delta ? 1.0 : delta / std::sqrt(s);
}

}  // namespace mcvo::vo::detail
