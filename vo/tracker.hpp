#pragma once
// Direct image alignment of a multi-frame against the newest keyframe (DSO coarse tracker,
// summed over all cameras of the rig). Unknowns: the relative body pose T_target_host
// (left perturbation, T' = exp(delta) T) and one relative affine (a, b) per camera:
//
//   X   = R_cb (R_th (R_bc f + t_bc rho) + t_th rho) + t_cb rho     (homogeneous in rho)
//   r_k = I_t[pi(X) + o_k] - (b_t + g * e^a * s(X) * V_t[pi(X) + o_k] * (I_h[u + o_k] - b_h) / V_h[u + o_k])
//
// (the window optimizer's model: (I_t - b_t) / V_t = g e^(a_t - a_h) s (I_h - b_h) / V_h), with
// a = a_t - a_h relative to the host and b_t the target's own offset (b_h is the keyframe's),
// with g the exposure ratio t_target / t_host (1 when unknown), s = 1/|X|^2 with
// active illumination (= (d_host/d_target)^2, a lamp at the camera centre) and 1 otherwise, V the
// cameras' vignetting (1 when not calibrated). With the rig's lamps known (Rig::illuminators,
// target_lamps non-empty), active illumination uses s = E_t / E_h instead: lamp_irradiance at
// the point with its normal where known, in the target frame and in the host keyframe.
#include <array>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "core/rig.hpp"
#include "vo/keyframe.hpp"
#include "vo/options.hpp"
#include "vo/photometric.hpp"

namespace mcvo::vo {

// One point at one pyramid level of the reference.
struct RefPoint {
  Vec3 bearing;                 // unit bearing in the host camera
  double rho = 0;               // inverse distance
  Vec3 normal = Vec3::Zero();   // surface normal in the host camera (0: unknown)
  double host_irradiance = 0;   // E of the rig's lamps at the host (lamp model only)
  Vec2 u;                       // pixel at this level
  std::array<float, 8> host{};  // (I_h - b_h) / V_h over the pattern at this level
  int index = -1;               // index into the keyframe camera's points
};

// Residuals of one point over the pattern and their Jacobians. Returns false if the point
// does not project into the target image (with the pattern inside).
struct PointResidual {
  std::array<double, 8> r{};
  std::array<double, 8> grad_sq{};              // |grad I_t|^2 at each pattern pixel
  Eigen::Matrix<double, 8, 6> d_r_d_pose;       // left perturbation of T_target_host
  Eigen::Matrix<double, 8, 2> d_r_d_affine;     // (a, b)
  Vec2 u_target;
};
// What the residual knows of the target image's photometry besides its pixels.
struct TargetPhotometry {
  const cv::Mat* vignetting = nullptr;            // V of the target camera at this level; null: 1
  double exposure_ratio = 1.0;                    // t_target / t_host (1 when unknown)
  bool active_illumination = false;               // the rig's own light
  const std::vector<CameraLamp>* lamps = nullptr; // the rig's lamps in the target camera (empty: at the centre)
  double white_level = 1e30;                      // predictions clip here, as the sensor does
};
bool evaluate_point(const RefPoint& p, const SE3& T_cam_body_target, const SE3& T_target_host,
                    const SE3& T_body_cam_host, const Camera& target_camera, const cv::Mat& target_image,
                    const TargetPhotometry& photometry, const Vec2& affine, PointResidual* out, bool jacobians = true);

struct TrackState {
  SE3 T_target_host;            // body(target) <- body(host keyframe)
  std::vector<Vec2> affine;     // (a_t - a_h, b_t) per camera
};

struct TrackResult {
  TrackState state;
  bool ok = false;
  std::string failure;          // why not ok
  double rmse = 0;              // sqrt(mean Huber energy) at level 0, outliers at the cut
  int num_residuals = 0;        // residuals used at level 0 (inlier points x pattern)
  int num_points = 0;           // points projecting into the target at level 0
  int inlier_points = 0;
  std::vector<int> inliers_per_camera;
  double translation_std_m = 0, rotation_std_deg = 0;
  double mean_flow = 0, mean_flow_rotation_free = 0;  // pixels at level 0, over inlier points
};

class Tracker {
 public:
  // options.num_threads: threads of each energy evaluation (1: the calling thread only). The result
  // does not depend on it: the points are cut into fixed chunks whose sums are added in a fixed order.
  Tracker(const Rig& rig, const PhotometricOptions& photometric, const TrackerOptions& options);
  ~Tracker();

  // Builds per-level point sets from a keyframe's active points.
  void set_reference(const Keyframe& keyframe);
  bool has_reference() const { return !levels_.empty(); }
  int reference_points() const;

  // Coarse-to-fine LM from `init` over levels [0, coarsest] (coarsest < 0: all levels).
  TrackResult track(const FramePyramids& target, const TrackState& init, int coarsest = -1) const;
  // Hypothesis screening: a few LM iterations on the coarsest level only; returns the mean
  // energy reached (lower is better) and the refined state.
  double screen(const FramePyramids& target, TrackState* state, int iterations) const;

  // Outlier flags of the reference points (level 0) under a state, for overlays.
  // uv (optional) receives each point's projection in the target (NaN if it does not project).
  std::vector<std::vector<bool>> outliers(const FramePyramids& target, const TrackState& state,
                                          std::vector<std::vector<Vec2>>* uv = nullptr) const;

  int num_levels() const { return static_cast<int>(levels_.size()); }

  // The normal equations of one level at a state (H over [pose 6 | (a, b) per camera], b, energy),
  // from the packed fast path or from the per-point reference (evaluate_point); tests compare them.
  struct Linearization {
    Eigen::MatrixXd H;
    Eigen::VectorXd b;
    double energy = 0;
    int points = 0, inlier_points = 0;
  };
  Linearization linearize(int level, const FramePyramids& target, const TrackState& state, bool reference_path,
                          double cutoff = -1) const;
  // Energy evaluations (with Jacobians) since construction, per level: what the time goes into.
  const std::vector<long>& evaluations() const { return evaluations_; }

 private:
  struct Accum {
    Eigen::MatrixXd H;
    Eigen::VectorXd b;
    double energy = 0;        // sum of Huber energies (outliers at the cut)
    int residuals = 0;        // all counted residuals
    int inlier_residuals = 0;
    int points = 0, inlier_points = 0;
    std::vector<int> inliers_per_camera;
    double flow = 0, flow_rf = 0;
    double mean() const { return residuals > 0 ? energy / residuals : 1e30; }
  };
  // What one chunk of one camera's packed points adds: its own sums, so that chunks can run on any
  // thread and still be added in the same order.
  struct ChunkSums {
    Eigen::Matrix<double, 8, 8> H;  // upper triangle over [pose 6 | a, b of the camera]
    Eigen::Matrix<double, 8, 1> b;
    double energy = 0, flow = 0, flow_rf = 0;
    int points = 0, inlier_points = 0;
    void clear();
  };
  // A range of one camera's packed points at one level: the unit of parallel work.
  struct Chunk {
    int cam, begin, end;
  };
  // flow: also the mean flows (level 0 only; track() asks once, at the final state).
  void evaluate(int level, const FramePyramids& target, const TrackState& s, const TrackState& prior,
                double cutoff, bool build, Accum* acc, bool reference_path = false, bool flow = false) const;
  void evaluate_reference(int level, int cam, const FramePyramids& target, const TrackState& s, double cutoff,
                          bool build, ChunkSums* sums) const;
  // Every chunk of a level, each into its own sums (in parallel when threads are available).
  void evaluate_chunks(int level, const FramePyramids& target, const TrackState& s, double cutoff, bool build,
                       bool flow) const;
  // The fast path's inner loop over points [begin, end) of one camera.
  void evaluate_packed(int level, int cam, int begin, int end, const FramePyramids& target, const TrackState& s,
                       double cutoff, bool build, bool flow, ChunkSums* sums, std::vector<bool>* outlier = nullptr,
                       std::vector<Vec2>* uv = nullptr) const;
  // One level of LM. Returns the final accumulation at the accepted state.
  Accum optimize_level(int level, const FramePyramids& target, TrackState* s, const TrackState& prior,
                       int iterations, double* cutoff) const;
  TrackState apply(const TrackState& s, const Eigen::VectorXd& dx) const;
  TargetPhotometry photometry(int cam, const CameraPyramid& target, int level) const;

  Rig rig_;
  PhotometricOptions photo_;
  TrackerOptions opt_;
  std::vector<SE3> T_cam_body_;
  std::vector<double> host_exposure_;
  std::vector<std::vector<CameraLamp>> lamps_;  // per camera; empty without a lamp model
  // levels_[l][cam] = points
  std::vector<std::vector<std::vector<RefPoint>>> levels_;
  // The same points packed for the fast path: contiguous arrays per (level, camera).
  struct Packed {
    std::vector<double> geo;    // 4 per point: P = R_bc f + t_bc rho (host body, times rho) and rho
    std::vector<float> host;    // 8 per point: (I_h - b_h) / V_h over the pattern
    std::vector<double> lamp;   // 4 per point (lamp model only): normal in the host body, E at the host
    std::vector<float> u;       // 2 per point: the host pixel at this level
    std::vector<int> index;     // the point's index in the keyframe camera's points
  };
  std::vector<std::vector<Packed>> packed_;
  std::vector<std::vector<Chunk>> chunks_;    // per level, cameras in order, points in order
  mutable std::vector<ChunkSums> chunk_sums_;  // scratch of evaluate_chunks (no allocation per call)
  struct Threads;                              // the task arena (TBB stays out of this header)
  std::unique_ptr<Threads> threads_;
  mutable std::vector<long> evaluations_;
  std::vector<double> focal_;  // per level: the largest fx, fy of the cameras
  double rho_mean_ = 0;        // mean inverse distance of the level-0 points
};

}  // namespace mcvo::vo
