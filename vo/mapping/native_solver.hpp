#pragma once
// The native window solver (the fast path of WindowOptimizer; Ceres stays the reference).
// Same problem as the Ceres one: the same residual blocks (detail::build_point_targets), Huber
// per block, affine priors, marginalisation prior and gauge. Structure:
//   * states: 6 per keyframe pose (left perturbation), 2 per keyframe-camera affine pair, in a
//     dense vector of size N = K (6 + 2 C); one rho per point, outside it;
//   * per point: every block's weighted J^T J and J^T r accumulated into the dense H_xx (N x N),
//     the point's column v = H_x,rho (N), the scalars H_rho,rho and b_rho;
//   * points in fixed chunks of kChunkPoints, each with its own H_xx and b, summed in chunk order:
//     the result does not depend on the thread count;
//   * rho eliminated point by point (scalar pivot): S = H_xx - sum v v^T / H_rho,rho, as a
//     rank-k update per chunk; the reduced system (N x N, double) is solved by Cholesky with
//     Levenberg-Marquardt damping as Ceres applies it; rho back-substituted;
//   * steps accepted or rejected by the ratio of actual to predicted decrease, trust region
//     updated as Ceres' LM strategy does; the same stopping rules (function, parameter, gradient
//     tolerance, max_iterations counting rejected steps).
// See vo/mapping/README.md ("Native solver") and docs/vo.md.
#include <vector>

#include <Eigen/Core>

#include "vo/mapping/window_internal.hpp"

namespace mcvo::vo::detail {

class NativeWindow {
 public:
  static constexpr int kChunkPoints = 64;

  struct Target {
    int kf = 0, cam = 0;
    bool stereo = false;
    double exposure_ratio = 1.0;
  };
  struct Point {
    int index = 0;        // into the caller's points
    int host_kf = 0, host_cam = 0;
    PhotometricTerm base;  // host side of the term (target fields set per block)
    int first_target = 0, num_targets = 0;
  };
  struct State {
    std::vector<SE3> T_world_body;  // per keyframe
    std::vector<double> ab;         // (k * C + c) * 2 + {0: a, 1: b}
    std::vector<double> rho;        // per point of the window (Point order)
  };
  struct Step {
    Eigen::VectorXd dx;             // N (zero on fixed coordinates)
    std::vector<double> drho;       // per point
  };

  // The points of `candidates` (indices into pts, increasing) with at least one target; with
  // host_only >= 0 only those hosted by that keyframe.
  NativeWindow(const Rig& rig, const WindowOptions& o, const std::vector<std::vector<CameraLamp>>& lamps,
               const std::vector<WindowKeyframe>& kfs, const std::vector<WindowPoint>& pts, const WindowState& st,
               const std::vector<int>& candidates, int host_only = -1);

  int dimension() const { return N_; }
  int pose_offset(int k) const { return k * (6 + 2 * C_); }
  int affine_offset(int k, int c) const { return k * (6 + 2 * C_) + 6 + 2 * c; }
  const std::vector<Point>& points() const { return points_; }
  const std::vector<Target>& targets() const { return targets_; }
  int temporal_blocks() const { return temporal_blocks_; }
  int stereo_blocks() const { return stereo_blocks_; }
  bool affine_used(int k, int c) const { return affine_used_[k * C_ + c] != 0; }
  const State& initial_state() const { return x0_; }

  // Photometric part at a state: cost (1/2 sum of Huber), H_xx, b_x, and per point v, H_rho,rho,
  // b_rho, and the outlier statistics (sum of squared unweighted residuals over the blocks that
  // evaluate, and their count).
  struct Linearization {
    double cost = 0;
    Eigen::MatrixXd H, V;  // N x N, N x points
    Eigen::VectorXd b;
    std::vector<double> h_rho, b_rho, sum2;
    std::vector<int> used;
  };
  void linearize(const State& x) { linearize(x, &lin_); }
  void linearize(const State& x, Linearization* out) const;
  // Makes `other` the current linearisation (and the current one `other`).
  void swap_linearization(Linearization* other) { std::swap(lin_, *other); }
  // Photometric cost only, with the outlier statistics if asked.
  double cost(const State& x, std::vector<double>* sum2 = nullptr, std::vector<int>* used = nullptr) const;
  double photometric_cost() const { return lin_.cost; }
  const Eigen::MatrixXd& H() const { return lin_.H; }
  const Eigen::VectorXd& b() const { return lin_.b; }
  const Eigen::MatrixXd& V() const { return lin_.V; }
  const std::vector<double>& h_rho() const { return lin_.h_rho; }
  const std::vector<double>& b_rho() const { return lin_.b_rho; }
  const Linearization& linearization() const { return lin_; }

  // sum over points of v v^T s_p and v b_rho s_p with s_p = 1 / (H_rho,rho + damping(H_rho,rho))
  // (s_p = 0 where the pivot is not above min_pivot): the points' share of the Schur complement.
  void point_schur(double lambda, double min_pivot, Eigen::MatrixXd* S, Eigen::VectorXd* bs,
                   std::vector<double>* s) const;

  // Camera frames of a state, per keyframe-camera (k * C + c): computed once per pass instead of
  // per block (the same products as linearize_temporal, so the same numbers).
  struct CameraFrame {
    Mat3 R_world_cam, R_cam_world;
    Vec3 t_world_cam, t_cam_world;
  };
  std::vector<CameraFrame> camera_frames(const State& x) const;

  // Runs fn(chunk) for every chunk, over num_threads threads.
  template <typename F>
  void for_chunks(const F& fn) const;
  int num_chunks() const { return (static_cast<int>(points_.size()) + kChunkPoints - 1) / kChunkPoints; }

 private:
  struct Lin {
    Vec8 r, J_rho;
    Mat86 J_pose;  // host pose; the target pose has -J_pose
    Mat82 J_ab_host, J_ab_target;
  };
  bool eval(const Point& P, const Target& T, const State& x, const std::vector<CameraFrame>& frames, double rho,
            PhotometricTerm* term, bool jac, Lin* out) const;

  const Rig& rig_;
  const WindowOptions& o_;
  const std::vector<std::vector<CameraLamp>>& lamps_;
  const std::vector<WindowKeyframe>& kfs_;
  int K_ = 0, C_ = 0, N_ = 0;
  double delta_ = 0;
  std::vector<Point> points_;
  std::vector<Target> targets_;
  std::vector<char> affine_used_;
  int temporal_blocks_ = 0, stereo_blocks_ = 0;
  State x0_;
  Linearization lin_;  // the current one
};

}  // namespace mcvo::vo::detail
