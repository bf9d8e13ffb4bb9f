#pragma once
// Trajectory error metrics on associated (and aligned) pose pairs. Definitions follow
// evo (ATE/APE, RPE) and the KITTI odometry devkit (drift); see docs/harness.md.
#include <string>
#include <utility>
#include <vector>

#include "core/se3.hpp"
#include "experiments/harness/table.hpp"

namespace mcvo::harness {

// numpy-style statistics (std is the population std, as np.std / evo).
struct Stats {
  double rmse = 0, mean = 0, median = 0, std = 0, min = 0, max = 0;
  size_t n = 0;
};
Stats compute_stats(const std::vector<double>& v);

// Cumulative path length along the positions (d[0] = 0).
std::vector<double> cumulative_distance(const std::vector<SE3>& poses);

// ATE (evo APE): translation |t_est - t_gt| (m) and rotation angle of R_gt^T R_est (deg).
struct AteResult {
  Stats trans_m, rot_deg;
  std::vector<double> trans_err_m, rot_err_deg;  // per pair
};
AteResult compute_ate(const std::vector<SE3>& T_world_gt, const std::vector<SE3>& T_world_est);

// RPE (evo): E_ij = (Q_i^-1 Q_j)^-1 (P_i^-1 P_j), Q = gt, P = estimate; error = |trans(E)| and
// angle(E) in degrees. Pairs: frames -> (i, i+delta); meters -> path distance on the gt.
enum class DeltaUnit { kFrames, kMeters };
struct RpeOptions {
  double delta = 1.0;
  DeltaUnit unit = DeltaUnit::kFrames;
  bool all_pairs = false;
  double rel_tol = 0.1;  // meters + all_pairs: accept |dist - delta| <= rel_tol * delta (evo)
  std::string check() const;
};
struct RpeResult {
  Stats trans_m, rot_deg;
  std::vector<std::pair<size_t, size_t>> pairs;
};
std::vector<std::pair<size_t, size_t>> rpe_pairs(const std::vector<SE3>& T_world_gt, const RpeOptions& o);
RpeResult compute_rpe(const std::vector<SE3>& T_world_gt, const std::vector<SE3>& T_world_est,
                      const RpeOptions& o);

// KITTI devkit drift: segments of each length starting every step_frames frames;
// t_err = |trans(E)| / len, r_err = angle(E) / len with E = (P_i^-1 P_j)^-1 (Q_i^-1 Q_j);
// the result is the mean over all segments of all lengths.
struct KittiOptions {
  std::vector<double> lengths_m = {100, 200, 300, 400, 500, 600, 700, 800};
  std::vector<double> percents;   // if non-empty: lengths = percent/100 * gt path length
  int step_frames = 10;
  bool fallback_to_percents = true;  // no segment fits: use 10%,20%,...,80% of the path
  std::string check() const;
};
// "100,200,300" or "10%,20%" -> options; throws InputError(key = what).
KittiOptions parse_kitti_segments(const std::string& s, const std::string& what = "--segments");
struct KittiSegment {
  size_t first = 0, last = 0;
  double length_m = 0, t_err = 0 /* fraction */, r_err = 0 /* rad/m */;
};
struct KittiResult {
  bool valid = false;          // at least one segment
  double t_err_pct = 0;        // mean t_err * 100
  double r_err_deg_per_m = 0;  // mean r_err * 180/pi
  std::vector<double> lengths_m;  // lengths actually asked for
  bool used_percent_fallback = false;
  std::vector<KittiSegment> segments;
};
KittiResult compute_kitti_drift(const std::vector<SE3>& T_world_gt, const std::vector<SE3>& T_world_est,
                                const KittiOptions& o);

// |p_est(end) - p_gt(end)| / gt path length * 100.
struct EndpointDrift {
  double error_m = 0, path_m = 0, pct = 0;
};
EndpointDrift compute_endpoint_drift(const std::vector<SE3>& T_world_gt, const std::vector<SE3>& T_world_est);

// Tracking success, segments, resets and lost intervals, by the contract of
// core/tracking_contract.hpp (docs/harness.md, "Tracking: stages, segments, resets").
struct TrackingStats {
  std::string source;        // "frames.csv" or "counts"
  size_t frames = 0;         // frames considered
  size_t valid = 0;          // frames with a pose (quality good or bad, any stage)
  size_t lost = 0;           // frames without a pose (quality lost, any stage)
  double success_rate = 0;   // valid / frames
  int segments = 0;          // maximal runs of frames with a pose
  int resets = 0;            // lost frames right after a frame with a pose
  int relocalisations = 0;   // segments that start in stage relocalising
  std::vector<std::pair<int64_t, int64_t>> lost_intervals_ns;  // [first, last] lost frame stamps
  std::vector<std::string> warnings;  // frames that break the contract (e.g. a segment starting in tracking)
};
// frames.csv: quality (good|bad|lost) decides the pose; stage (initialising|tracking|relocalising)
// is checked against the segments. Without a quality column every row has a pose.
TrackingStats tracking_from_frames(const Table& frames);
// Without frames.csv: expected frames = gt time span / median estimate period + 1.
TrackingStats tracking_from_counts(const std::vector<int64_t>& gt_t_ns, const std::vector<int64_t>& est_t_ns,
                                   size_t matched);
// Column holding frame stamps in a frames table: timestamp_ns or t_ns (InputError otherwise).
size_t frames_time_column(const Table& frames);

}  // namespace mcvo::harness
