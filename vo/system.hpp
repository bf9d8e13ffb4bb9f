#pragma once
// The visual odometry: frames in, poses and per-frame status out. Tracks each multi-frame
// against the newest keyframe, decides keyframes, initialises their depths by stereo and hands
// them to the local mapper. After a lost frame it re-initialises from stereo at the next frame
// and starts a new trajectory segment: poses of different segments are never continuous.
#include <memory>
#include <string>
#include <vector>

#include "core/image.hpp"
#include "core/rig_overlap.hpp"
#include "core/trajectory_io.hpp"
#include "vo/keyframe.hpp"
#include "vo/options.hpp"

namespace mcvo::vo {

enum class Quality { kGood, kBad, kLost };
enum class Stage { kInitialising, kTracking, kRelocalising };
const char* to_string(Quality q);
const char* to_string(Stage s);

struct FrameStatus {
  int64_t t_ns = 0;
  Quality quality = Quality::kLost;
  Stage stage = Stage::kInitialising;
  int num_observations = 0;      // residuals used (inlier points x pattern)
  int inliers = 0;               // inlier points
  double photometric_rmse = 0;
  std::vector<int> active_per_camera;  // active points of the reference keyframe per camera
  int keyframe_id = -1;          // reference keyframe (the new one if is_keyframe)
  int tracked_against = -1;      // keyframe this frame's pose was tracked against (-1: none)
  bool is_keyframe = false;
  double track_ms = 0;           // tracking incl. pyramids and hypotheses (not keyframe creation)
  double track_cpu_ms = 0;       // the same on this thread's CPU clock (unaffected by other processes)
  double frame_ms = 0;           // everything for this frame incl. keyframe creation and inline mapping
  int segment = -1;              // trajectory segment (increments at every (re)initialisation)
  int resets = 0;                // resets so far
  int hypotheses_tried = 0;
  bool has_pose = false;
  SE3 T_world_body;
  std::string failure;           // why lost
};

class LocalMapper;
class Tracker;

class VoSystem {
 public:
  // Throws std::invalid_argument if options.check() or rig.check() fail.
  VoSystem(const Rig& rig, const VoOptions& options);
  ~VoSystem();

  // Both rethrow an exception of the threaded mapper's worker (the first one; the worker stopped
  // there), at the next call after it happened: the mapper thread never terminates the process.
  FrameStatus process(const MultiFrame& frame);
  // Waits for the threaded mapper and applies its last update.
  void finish();

  const std::vector<FrameStatus>& statuses() const { return statuses_; }
  // Poses of tracked (good or bad) frames, lost frames omitted; segments concatenated.
  Trajectory trajectory() const;
  Trajectory segment_trajectory(int segment) const;
  int num_segments() const { return segment_ + 1; }
  int num_resets() const { return resets_; }
  int num_keyframes() const { return next_keyframe_id_; }
  const Keyframe* reference() const { return reference_.get(); }
  // Outlier flags of the reference's points against the last tracked frame (overlays).
  const std::vector<std::vector<bool>>& last_outliers() const { return last_outliers_; }
  // Where the reference's points landed in the last tracked frame (empty after a keyframe:
  // then the points sit at their own pixels).
  const std::vector<std::vector<Vec2>>& last_projections() const { return last_uv_; }
  const Rig& rig() const { return rig_; }
  const VoOptions& options() const { return options_; }
  bool mapper_optimizer_available() const;
  double mapper_total_ms() const;
  int mapper_runs() const;
  // Keyframes the threaded mapper's queue dropped for a newer one (0 inline).
  int mapper_dropped() const;
  // The tracker's energy evaluations so far, per pyramid level (benchmarks: where the time goes).
  std::vector<long> tracker_evaluations() const;

 private:
  bool make_keyframe(const MultiFrame& frame, FramePyramids pyr, const SE3& T_world_body,
                     const std::vector<AffineAB>& affine, FrameStatus* st);
  void apply_mapper_updates();
  void lose(FrameStatus* st, const std::string& why);
  // Temporal stereo for camera c of a new keyframe at T_world_body: the pixels without depth in
  // *rho swept against the older keyframe's image of the same camera.
  void temporal_depths(const Keyframe& older, const FramePyramids& pyr, const SE3& T_world_body, int c,
                       const std::vector<Vec2>& px, std::vector<double>* rho) const;
  // The pose at t_ns by constant velocity from before_loss_ (two poses) if the gap since the
  // last of them is at most tracker.restart_prediction_max_s.
  bool predicted_restart(int64_t t_ns, SE3* T_world_body) const;

  Rig rig_;
  VoOptions options_;
  std::vector<std::vector<StereoPartner>> stereo_partners_;  // per camera, best first
  std::unique_ptr<Tracker> tracker_;
  std::unique_ptr<LocalMapper> mapper_;
  std::unique_ptr<Keyframe> reference_;
  std::vector<FrameStatus> statuses_;
  std::vector<std::vector<bool>> last_outliers_;
  std::vector<std::vector<Vec2>> last_uv_;
  // Motion model (current segment only).
  std::vector<std::pair<int64_t, SE3>> recent_;  // last two tracked poses
  // The last two tracked poses before the latest loss: the velocity that predicts where the next
  // segment starts and how it moves (a loss in a fast turn is followed by more of the turn).
  std::vector<std::pair<int64_t, SE3>> before_loss_;
  std::vector<Vec2> last_affine_;            // (a relative to the reference, b) per camera
  double last_good_rmse_ = 0;
  bool lost_ = false;
  int segment_ = -1;
  int resets_ = 0;
  int pyramid_levels_ = 1;  // options.pyramid.levels_for the smallest camera of the rig
  PhotometricModel photometric_;  // the rig's photometric calibration (identity if none)
  int next_keyframe_id_ = 0;
  int next_point_id_ = 0;
  int64_t mapper_sequence_ = 0;
};

}  // namespace mcvo::vo
