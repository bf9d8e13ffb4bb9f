#pragma once
// One evaluation of an estimate against ground truth: associate, align, all metrics, the
// per-frame error table, and its reports (JSON, one-row CSV, Markdown, plots).
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "core/trajectory_io.hpp"
#include "experiments/harness/alignment.hpp"
#include "experiments/harness/association.hpp"
#include "experiments/harness/metrics.hpp"
#include "experiments/harness/table.hpp"

namespace mcvo::harness {

struct EvalOptions {
  AssociationOptions assoc;
  AlignmentOptions align;
  RpeOptions rpe;
  KittiOptions kitti;
  std::string check() const;
};

struct EvalResult {
  std::string gt_name = "ground truth", est_name = "estimate";
  std::string gt_format, est_format;
  size_t gt_poses = 0, est_poses = 0;
  int duplicates_dropped = 0;                  // rows dropped (keep_first_of_duplicate_stamps only)
  int duplicate_stamps_gt = 0, duplicate_stamps_est = 0;  // rows repeating the previous row's stamp
  EvalOptions options;
  Association assoc;
  Alignment alignment;
  std::vector<SE3> T_world_est_aligned;
  std::vector<double> dist_m;  // gt path length at each pair
  AteResult ate;
  RpeResult rpe;
  KittiResult kitti;
  EndpointDrift endpoint;
  TrackingStats tracking;
  std::vector<std::string> warnings;
  Table per_frame;  // t_ns, t_s, dist_m, pos_err_m, rot_err_deg, gt_xyz, est_xyz [+ frames.csv columns]
};

// In-memory evaluation (frames optional: the VO's frames.csv table).
EvalResult evaluate(const Trajectory& gt, const Trajectory& est, const EvalOptions& o,
                    const Table* frames = nullptr);

struct EvalFiles {
  std::string gt, est;                 // gt may be a dataset directory (EuRoC layout)
  std::string gt_format, est_format;   // "" = detect from content
  std::string gt_times, est_times;     // KITTI times files
  std::string frames;                  // frames.csv ("" = none)
  // Rows with a repeated stamp: by default kept and each associated on its own (as evo and the
  // TUM tools); strict_stamps refuses them (InputError); keep_first drops all but the first.
  bool strict_stamps = false;
  bool keep_first_of_duplicate_stamps = false;
};
// A dataset directory -> its mav0/state_groundtruth_estimate0/data.csv; a file -> itself.
std::string resolve_ground_truth_path(const std::string& path);
EvalResult evaluate_files(const EvalFiles& f, const EvalOptions& o);

// JSON with the keys documented in docs/harness.md.
nlohmann::json to_json(const EvalResult& r);
// Human-readable summary (printed by `mcvo eval`, which prints the warnings on stderr instead).
std::string summary_text(const EvalResult& r, bool with_warnings = true);
// Markdown table, one row per (label, eval JSON).
std::string markdown_table(const std::vector<std::pair<std::string, nlohmann::json>>& rows);
// One header line + one row of the scalar JSON keys.
std::string metrics_csv(const nlohmann::json& j);

}  // namespace mcvo::harness
