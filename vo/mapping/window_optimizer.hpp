#pragma once
// Sliding-window photometric bundle adjustment over keyframe poses, per keyframe-camera affine
// brightness and per point inverse distance (Ceres, points in elimination group 0), with
// marginalisation of leaving keyframes into a linear prior. See vo/mapping/README.md.
#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>
#include <ceres/sized_cost_function.h>
#include <opencv2/core.hpp>

#include "core/rig.hpp"
#include "vo/mapping/marginalization.hpp"
#include "vo/photometric.hpp"

namespace mcvo::vo {

namespace detail {
class WindowState;
}

// I_model = e^a * (I - b) convention of DSO: r = (I_t - b_t) - (t_t e^{a_t})/(t_h e^{a_h}) (I_h - b_h).
struct AffineBrightness {
  double a = 0.0;
  double b = 0.0;
};

struct WindowKeyframe {
  int64_t id = 0;
  SE3 T_world_body;
  std::vector<AffineBrightness> affine;  // one per rig camera
  std::vector<cv::Mat> images;           // CV_32F level 0 per rig camera, intensities 0..255
  std::vector<double> exposure_s;        // per camera; empty or <= 0: unknown (ratio 1)
  std::vector<cv::Mat> vignetting;       // per camera V at level 0 (CV_32F); missing or empty: V = 1
};

struct WindowPoint {
  int64_t host_keyframe_id = 0;
  int host_camera = 0;
  Vec2 uv{0.0, 0.0};   // host pixel (level 0)
  double rho = 0.0;    // inverse distance along the unit bearing of uv (1/m)
  bool outlier = false;
  // Outputs of the last optimize():
  bool active = false;        // inside the budget and had at least one residual block
  int num_residuals = 0;      // residual blocks (targets) used
  double rms = 0.0;           // unweighted pattern RMS over those blocks (intensity units)
};

struct WindowOptions {
  std::string solver = "native";     // native (vo/mapping/native_solver.cpp) | ceres (the reference)
  int max_iterations = 6;            // LM iterations per optimize() (rejected steps count)
  int num_threads = 1;               // ceres: measured slower with 2; native: any count, same result
  std::string linear_solver = "dense_schur";  // ceres only: dense_schur | sparse_schur
  double function_tolerance = 1e-6;  // stop when a step changes the cost by less than this share
  double huber = 9.0;                // per-pixel Huber threshold; Ceres applies huber*sqrt(8) per block
  double gradient_c = 50.0;          // pattern weight w = c^2 / (c^2 + |grad I_host|^2)
  double outlier_threshold = 20.0;   // point pattern RMS above this after optimisation: outlier
  int max_points_per_camera = 800;   // active-point budget per rig camera, shared round robin by host keyframes
  double image_margin = 3.0;         // pattern centre must project this far inside (pixels)
  bool use_static_stereo = true;     // residuals host keyframe -> same keyframe, other cameras
  bool use_exposure = true;          // exposure-time ratio when both are known
  bool active_illumination = false;  // the rig's lamps: E_t / E_h (Rig::illuminators), or
                                     // (d_host / d_target)^2 when the rig lists none
  double white_level = 1e30;         // predictions clip here, as the sensor does
  bool optimize_affine = true;
  double affine_a_sigma = 0.1;       // weak prior a ~ N(0, sigma^2) per keyframe-camera
  double affine_b_sigma = 20.0;      // b ~ N(0, sigma^2) (intensity units)
  double min_rho = 1e-4;             // a point whose rho ends below this is an outlier (1/m)
  double gauge_sigma = 1e-4;         // prior on the anchor keyframe pose when it is marginalised
  double eigen_floor = 1e-10;        // relative eigenvalue floor of the marginalisation
  std::string check() const;
};

struct WindowSummary {
  bool ok = false;                   // Ceres returned a usable solution
  int iterations = 0;
  double initial_cost = 0.0, final_cost = 0.0;
  int temporal_blocks = 0;           // point -> other keyframe residual blocks
  int stereo_blocks = 0;             // point -> same keyframe, other camera
  int active_points = 0;
  int new_outliers = 0;
  double solve_ms = 0.0;
  // Native solver only, parts of solve_ms: building the blocks, linearising (evaluate + accumulate),
  // eliminating rho (rank updates), factorising the reduced system, evaluating candidate costs,
  // the final residuals (outliers).
  double build_ms = 0.0, linearize_ms = 0.0, eliminate_ms = 0.0, factor_ms = 0.0, evaluate_ms = 0.0,
         outlier_ms = 0.0;
  std::string message;               // the solver's brief report or the reason it did not run
};

struct MarginalizationSummary {
  int removed_points = 0;            // hosted by the leaving keyframe, or outliers
  int dropped_residuals = 0;         // points hosted elsewhere lose their view of the keyframe
  int prior_size = 0;                // tangent dimension of the new prior
  int prior_rank = 0;
};

// The linearised window at the given state, for tests that compare the two solvers. Free tangent
// coordinates in the order: free keyframe poses (6 each, keyframe order, left perturbation), free
// affine pairs (2 each, keyframe then camera), the rho of every active point (point order).
struct WindowLinearization {
  double cost = 0.0;                  // 1/2 sum of robustified squared residuals, priors included
  Eigen::VectorXd gradient;           // d cost / d tangent
  Eigen::VectorXd gauss_newton_step;  // -(J^T W J)^-1 gradient (undamped)
  int num_camera_coordinates = 0;     // poses and affines; the rest are rho
  int residual_blocks = 0;            // photometric blocks (temporal and stereo)
  std::vector<int> points;            // index of the point behind each rho coordinate
  std::vector<std::pair<int, int>> affine_blocks;  // (keyframe, camera) of each free affine pair
  std::vector<int> pose_blocks;       // keyframe of each free pose
};

// The photometric residual of one point in one target (keyframe, camera). Shared by the
// temporal and static-stereo cost functions; exposed for tests.
struct PhotometricTerm {
  Vec3 bearing{0, 0, 1};                   // unit bearing of the host pixel
  std::array<double, kPatternSize> host_intensity{};  // I_h[u + o_k]
  std::array<double, kPatternSize> sqrt_weight{};     // sqrt(c^2 / (c^2 + |grad I_h|^2))
  std::array<double, kPatternSize> host_inverse_vignetting{1, 1, 1, 1, 1, 1, 1, 1};  // 1 / V_h[u + o_k]
  const cv::Mat* target_image = nullptr;   // CV_32F
  const cv::Mat* target_vignetting = nullptr;  // V of the target camera (CV_32F); null: V = 1
  const std::vector<CameraLamp>* host_lamps = nullptr;    // the rig's lamps in the host camera frame
  const std::vector<CameraLamp>* target_lamps = nullptr;  // ... in the target camera frame (empty or
                                                          // null: the lamp at the camera centre)
  double white_level = 1e30;               // predicted intensities clip here
  const Camera* target_camera = nullptr;
  double exposure_ratio = 1.0;             // t_t / t_h
  bool active_illumination = false;
  double margin = 0.0;                     // projection margin during evaluation

  // Fills the term from the host image (and its vignetting map, null: V = 1); false if the
  // pattern leaves the host image.
  bool init(const cv::Mat& host_image, const cv::Mat* host_vignetting, const Camera& host_camera, const Vec2& uv,
            double c);
  // X = R_th f + t_th rho in target camera coordinates. Residuals and, if non-null,
  // d r / d X (8x3 row-major), d r / d rho at fixed X (the lamp model's distances; else 0),
  // d r / d (a_h, b_h), d r / d (a_t, b_t) (8x2 row-major).
  // False if X does not project inside the target image (with margin).
  bool evaluate(const Vec3& X, double rho, const double* ab_host, const double* ab_target, double* residuals,
                double* d_r_d_X, double* d_r_d_rho, double* d_r_d_ab_host, double* d_r_d_ab_target) const;
};

// Host keyframe pose, target keyframe pose (T_world_body, 7 each), host affine, target affine,
// rho. Rig extrinsics are fixed.
class TemporalCost final : public ceres::SizedCostFunction<kPatternSize, 7, 7, 2, 2, 1> {
 public:
  TemporalCost(PhotometricTerm term, const SE3& T_body_cam_host, const SE3& T_body_cam_target)
      : term_(std::move(term)), T_body_cam_host_(T_body_cam_host),
        T_cam_body_target_(T_body_cam_target.inverse()) {}
  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override;
  const PhotometricTerm& term() const { return term_; }

 private:
  PhotometricTerm term_;
  SE3 T_body_cam_host_, T_cam_body_target_;
};

// Same keyframe, other camera: only host affine, target affine and rho (the rig baseline fixes
// the depth, which gives metric scale).
class StereoCost final : public ceres::SizedCostFunction<kPatternSize, 2, 2, 1> {
 public:
  StereoCost(PhotometricTerm term, const SE3& T_target_host)
      : term_(std::move(term)), T_target_host_(T_target_host) {}
  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override;
  const PhotometricTerm& term() const { return term_; }

 private:
  PhotometricTerm term_;
  SE3 T_target_host_;
};

class WindowOptimizer {
 public:
  // Throws std::invalid_argument naming the field if options.check() fails or the rig is bad.
  WindowOptimizer(const Rig& rig, WindowOptions options);
  ~WindowOptimizer();

  // Optimises poses, affine parameters and rho in place; sets outputs of points and marks new
  // outliers. Until a prior exists the first keyframe (in vector order) is held fixed.
  WindowSummary optimize(std::vector<WindowKeyframe>& keyframes, std::vector<WindowPoint>& points);

  // Folds the keyframe and the points it hosts into the prior (Schur complement at the current
  // estimate), drops the residuals of other points into it, and erases the keyframe, the points
  // it hosts and all outlier points from the vectors.
  MarginalizationSummary marginalize(int64_t keyframe_id, std::vector<WindowKeyframe>& keyframes,
                                     std::vector<WindowPoint>& points);

  // Cost, gradient and Gauss-Newton step at the current state with the solver of options().solver
  // (same residual blocks as optimize() would build). For the agreement tests.
  WindowLinearization linearize(const std::vector<WindowKeyframe>& keyframes,
                                const std::vector<WindowPoint>& points) const {
    return linearize(keyframes, points, keyframes, points);
  }
  // The blocks built at (keyframes, points), evaluated at the states of (at_keyframes, at_points)
  // (same keyframes and points, other values).
  WindowLinearization linearize(const std::vector<WindowKeyframe>& keyframes, const std::vector<WindowPoint>& points,
                                const std::vector<WindowKeyframe>& at_keyframes,
                                const std::vector<WindowPoint>& at_points) const;

  bool has_prior() const { return !prior_.empty(); }
  const MarginalizationPrior& prior() const { return prior_; }
  void reset() { prior_ = MarginalizationPrior{}; }
  const WindowOptions& options() const { return options_; }
  // Switches between the native and the Ceres solver (the prior stays); throws
  // std::invalid_argument for another name.
  void set_solver(const std::string& solver);

 private:
  WindowSummary optimize_ceres(std::vector<WindowKeyframe>& keyframes, std::vector<WindowPoint>& points);
  WindowSummary optimize_native(std::vector<WindowKeyframe>& keyframes, std::vector<WindowPoint>& points);
  WindowLinearization linearize_ceres(const std::vector<WindowKeyframe>& keyframes,
                                      const std::vector<WindowPoint>& points,
                                      const std::vector<WindowKeyframe>& at_keyframes,
                                      const std::vector<WindowPoint>& at_points) const;
  WindowLinearization linearize_native(const std::vector<WindowKeyframe>& keyframes,
                                       const std::vector<WindowPoint>& points,
                                       const std::vector<WindowKeyframe>& at_keyframes,
                                       const std::vector<WindowPoint>& at_points) const;
  // The leaving keyframe's points, each with its rho eliminated, into (H, b) over the dense
  // state [keyframe k: pose (6), affine of camera c (2)]: by the cost functions (ceres) or by the
  // native accumulation.
  void marginalize_points_ceres(int L, const std::vector<WindowKeyframe>& keyframes,
                                const std::vector<WindowPoint>& points, const detail::WindowState& state, Eigen::MatrixXd* H,
                                Eigen::VectorXd* b) const;
  void marginalize_points_native(int L, const std::vector<WindowKeyframe>& keyframes,
                                 const std::vector<WindowPoint>& points, const detail::WindowState& state, Eigen::MatrixXd* H,
                                 Eigen::VectorXd* b) const;

  Rig rig_;
  WindowOptions options_;
  MarginalizationPrior prior_;
  std::vector<std::vector<CameraLamp>> lamps_;  // the rig's lamps per camera frame (active illumination)
};

}  // namespace mcvo::vo
