#pragma once
// A sweep: a grid of datasets (scenario variant x lighting x trajectory x seed), each rendered
// once at the largest rig, and VO runs on camera subsets of each dataset, each run scored by
// one or more evaluations. The grid becomes runner Jobs; nothing here runs anything.
#include <cstdint>
#include <filesystem>
#include <functional>
#include <limits>
#include <map>
#include <string>
#include <vector>

#include "core/config.hpp"
#include "experiments/runner/job_queue.hpp"

namespace mcvo::runner {

struct CameraSet {
  std::string name;          // "2" for the first two cameras, or a given name ("stereo", "full")
  std::vector<int> cameras;  // rig indices; empty = every camera of the dataset
};

struct ScenarioVariant {
  std::string name = "base";
  std::string file;               // scenario file; "" = the sweep's `scenario`
  std::vector<std::string> set;   // --set overrides on top of the sweep's `set`
};

struct EvalSpec {
  std::string name = "gt";     // suffix of eval_<name>.json, perframe_<name>.csv
  std::string gt;              // "" = the dataset folder (its ground truth); else a file inside it, e.g. mocap.tum
  std::string align = "se3";   // se3 | sim3 | first | none
  std::string assoc = "nearest";  // nearest | interp
  bool plots = false;          // pass --plots <run>/plots_<name>
  std::string check() const;
};

struct PlotSpec {
  std::string x = "num_cameras";   // aggregate column on the x axis (numeric: lines; text: bars)
  std::string group = "lighting";  // one line / bar colour per value of this column
  std::vector<std::string> metrics = {"success_rate", "endpoint_drift_pct"};
};

// What the generated README says beyond the tables: prose about what was run (no figures: every
// figure of a report is computed from the runs), and a comparison of one group column's values
// against a baseline value, computed from the aggregate (ratios and whether the intervals overlap).
// A goal a sweep is run against ("by day with 4 cameras, t_err <= 1 %"): the README's Targets table
// gives the measured mean and interval of the matching aggregate rows and whether they meet it.
struct ReportTarget {
  std::string label;                         // what the goal is, in words
  std::map<std::string, std::string> where;  // group column -> value (e.g. lighting: day, num_cameras: 4)
  std::string metric;                        // an aggregate metric column
  double max = std::numeric_limits<double>::infinity();    // met when the mean is <= max ...
  double min = -std::numeric_limits<double>::infinity();   // ... and >= min
};

struct ReportSpec {
  std::vector<std::string> description;     // paragraphs of the "What was run" section
  std::string compare_column;               // aggregate column, e.g. camera_set ("" = no comparison)
  std::string compare_baseline;             // its baseline value, e.g. stereo
  std::vector<std::string> compare_metrics = {"kitti_t_err_pct", "endpoint_drift_pct", "ate_trans_rmse_m",
                                              "success_rate"};
  std::vector<ReportTarget> targets;
};

struct SweepSpec {
  std::string file = "<built-in>";   // where the spec came from (for messages)
  std::string name = "sweep";
  std::string scenario;              // base scenario file (absolute after loading), "" = built-in defaults
  std::vector<std::string> set;      // --set overrides for every dataset
  std::vector<ScenarioVariant> scenarios = {ScenarioVariant{}};
  std::vector<std::string> lightings;     // empty = keep the scenario's lighting
  std::vector<std::string> trajectories;  // trajectory.preset values; empty = keep
  std::vector<int64_t> seeds;             // empty = keep
  std::vector<CameraSet> camera_sets = {CameraSet{"all", {}}};
  std::string vo_config;                  // vo.yaml for `mcvo run --config` (absolute), "" = defaults
  std::vector<std::string> vo_set;        // --set overrides for `mcvo run`
  int overlay_every = 0;                  // > 0: `mcvo run --overlays <run>/overlays --overlay-every N`
  std::vector<EvalSpec> evals = {EvalSpec{}};
  PlotSpec plot;
  ReportSpec report;
  // 1-based line in `file` of each key path read ("scenario", "set[0]", "scenarios[1].file",
  // "cameras[2]", "evals[0].gt", ...), for messages about values that are only checked later.
  std::map<std::string, int> lines;
  std::string check() const;  // names the field and what is wrong; "" if fine
};

// Reads a sweep file; relative paths inside it are relative to the file's folder.
// overrides ("key=value", YAML values) are applied to the file first (`mcvo sweep --set`).
// Unknown keys and bad values throw InputError naming file, line and key.
SweepSpec load_sweep(const std::string& path, const std::vector<std::string>& overrides = {});
// Every key of a sweep file with type, default, range and meaning (docs/experiments.md's table,
// `mcvo sweep --print-keys`); entries of lists of maps appear as `list[i].key`.
std::vector<KeyDoc> sweep_key_docs();

// What validating a sweep needs to know of one scenario loaded with its overrides.
struct ScenarioFacts {
  int cameras = 0;     // rig size
  bool mocap = false;  // the dataset will hold mocap.tum
};
// Loads a scenario file with --set overrides as `mcvo render` would, throwing its InputError.
using ScenarioProbe = std::function<ScenarioFacts(const std::string& file, const std::vector<std::string>& set)>;

// Everything a sweep's jobs would trip over, before the first job: every scenario loads with the
// sweep's, the variant's and the grid's overrides, every camera subset fits its rig, every
// evals ground truth will be in the dataset, vo.config exists. Throws InputError naming the
// sweep file, the line and key at fault, and the underlying message.
void validate_sweep(const SweepSpec& spec, const ScenarioProbe& probe);

struct DatasetPoint {
  std::string id;          // e.g. base_day_loop_s1
  std::string variant;     // ScenarioVariant::name
  std::string lighting;    // "" = scenario's own
  std::string trajectory;  // "" = scenario's own
  std::string seed;        // "" = scenario's own
  std::string scenario_file;
  std::vector<std::string> set;  // all overrides in the order given to `mcvo render`
};

struct RunPoint {
  std::string id;          // <dataset id>_c<count> or <dataset id>_<camera set name>
  size_t dataset = 0;      // index into SweepGrid::datasets
  CameraSet cameras;
};

struct SweepGrid {
  std::vector<DatasetPoint> datasets;
  std::vector<RunPoint> runs;
};

SweepGrid expand_grid(const SweepSpec& spec);

// Where a sweep's jobs live: work/datasets/<id>/dataset (rendered data, never committed) and
// work/runs/<id>/{vo/,eval_<name>.json,perframe_<name>.csv,job.json,log.txt}.
struct SweepLayout {
  std::filesystem::path work;
  std::filesystem::path mcvo;  // executable used for every step
  std::filesystem::path dataset_job(const DatasetPoint& d) const { return work / "datasets" / d.id; }
  std::filesystem::path dataset_dir(const DatasetPoint& d) const { return dataset_job(d) / "dataset"; }
  std::filesystem::path run_job(const RunPoint& r) const { return work / "runs" / r.id; }
};

// Render jobs (id "render/<dataset>") and run jobs (id "run/<run>", needing their render job),
// listed dataset by dataset so the first results arrive early.
std::vector<Job> make_jobs(const SweepSpec& spec, const SweepGrid& grid, const SweepLayout& layout);

// "0,1,2" for --cameras.
std::string join_indices(const std::vector<int>& v);

}  // namespace mcvo::runner
