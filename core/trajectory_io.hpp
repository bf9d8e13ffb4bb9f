#pragma once
// Trajectory files: TUM (t tx ty tz qx qy qz qw, seconds), KITTI (12 numbers of a 3x4 matrix
// per line, paired with a times file or by index), EuRoC ground-truth CSV (ns, p, q_wxyz, ...).
// Readers validate and throw InputError naming file and line (empty file, NaN, wrong column
// count, unsorted or duplicate timestamps).
#include <optional>
#include <string>
#include <vector>

#include "core/se3.hpp"

namespace mcvo {

struct StampedPose {
  int64_t t_ns = 0;
  SE3 T_world_body;
};
using Trajectory = std::vector<StampedPose>;

enum class TrajectoryFormat { kTum, kKitti, kEuroc };

// "tum" | "kitti" | "euroc" -> format; throws InputError (key = what) otherwise.
TrajectoryFormat parse_trajectory_format(const std::string& name, const std::string& what);
// Detects the format from the file's content (column count, separators, header).
TrajectoryFormat detect_trajectory_format(const std::string& path);

// KITTI poses have no timestamps: times_path (one time in seconds per line) gives them,
// otherwise pose i gets time i / rate_hz... with kitti_rate_hz = 10.
Trajectory read_trajectory(const std::string& path, TrajectoryFormat format,
                           const std::string& kitti_times_path = "", double kitti_rate_hz = 10.0);

// Options of the reader overload below. Real files are not always clean: the TUM fr2/desk
// ground truth repeats a timestamp (rounded to 0.1 ms); keep_first_of_duplicate_stamps drops the
// later rows of a repeated stamp instead of throwing; keep_duplicate_stamps keeps every row (as
// evo and the TUM tools read them; the harness associates each on its own). Unsorted rows
// still throw.
struct TrajectoryReadOptions {
  std::string kitti_times_path;
  double kitti_rate_hz = 10.0;
  bool keep_first_of_duplicate_stamps = false;
  bool keep_duplicate_stamps = false;
};
// dropped (if given) receives the number of rows dropped as duplicates; repeated (if given) the
// number of rows whose stamp equals the previous row's (dropped or kept).
Trajectory read_trajectory(const std::string& path, TrajectoryFormat format,
                           const TrajectoryReadOptions& options, int* dropped = nullptr,
                           int* repeated = nullptr);

// Writers go to a temporary file renamed into place.
void write_tum(const std::string& path, const Trajectory& trajectory);
void write_kitti(const std::string& path, const Trajectory& trajectory);
// EuRoC state_groundtruth_estimate0/data.csv; velocities (world frame, m/s) optional: zeros if empty.
void write_euroc_groundtruth(const std::string& path, const Trajectory& trajectory,
                             const std::vector<Vec3>& velocities_world = {});

}  // namespace mcvo
