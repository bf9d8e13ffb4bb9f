// `mcvo eval` (score an estimate against ground truth) and `mcvo gmm` (quality-indicator study).
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>
#include <sstream>

#include "core/build_info_json.hpp"
#include "core/error.hpp"
#include "core/fs.hpp"
#include "experiments/cli/commands.hpp"
#include "experiments/harness/evaluation.hpp"
#include "experiments/harness/gmm_report.hpp"
#include "experiments/harness/plots.hpp"
#include "sim/dataset.hpp"

namespace mcvo::cli {
namespace {
namespace fs = std::filesystem;
using namespace mcvo::harness;

struct EvalArgs {
  EvalFiles files;
  std::string align = "se3", assoc = "nearest", segments, delta_unit = "frames", degenerate_roll = "orientation";
  int align_first_n = 0, step = 10;
  double max_diff = 0.01, max_gap = 0.1, offset = 0.0, delta = 1.0;
  bool one_to_one = false, all_pairs = false, force = false, allow_duplicate_stamps = false;
  std::string per_frame, json, csv, md, plots;
};

struct GmmArgs {
  std::string frames, test, columns = "num_observations,pos_err_m,rot_err_deg", init = "paper";
  int k = 4, restarts = 5;
  uint64_t seed = 1;
  bool force = false;
  std::string json, per_frame, plots;
};

// Every output of `mcvo <command>` checked before any work (docs/experiments.md, "Outputs and
// --force"): files are new (or --force) and never one of the inputs; the plots folder is new, empty
// or an earlier plots folder of the command.
void check_outputs(const std::string& command, const std::vector<std::pair<std::string, std::string>>& files,
                   const std::string& plots, const std::vector<fs::path>& inputs, bool force) {
  OutputRules rules;
  rules.command = command;
  rules.inputs = inputs;
  rules.force = force;
  std::vector<std::pair<std::string, fs::path>> all;
  for (const auto& [flag, path] : files) {
    if (path.empty()) continue;
    rules.flag = flag;
    check_output_file(path, rules);
    all.emplace_back(flag, path);
  }
  check_distinct_outputs(all);
  if (!plots.empty()) {
    rules.flag = "--plots";
    rules.use = OutputUse::kUpdate;
    check_output_dir(plots, rules);
  }
}

std::vector<std::string> split_commas(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream ss(s);
  std::string tok;
  while (std::getline(ss, tok, ',')) {
    if (tok.empty()) throw InputError("", 0, "--columns", "comma-separated column names without empty entries");
    if (std::find(out.begin(), out.end(), tok) != out.end())
      throw InputError("", 0, "--columns", "distinct column names; '" + tok + "' is given twice");
    out.push_back(tok);
  }
  return out;
}

// A temporary file removed when it goes out of scope (or on SIGINT/SIGTERM).
struct ScopedTempFile {
  explicit ScopedTempFile(fs::path p) : path(std::move(p)) { register_temporary(path); }
  ~ScopedTempFile() {
    std::error_code ec;
    fs::remove(path, ec);
    unregister_temporary(path);
  }
  fs::path path;
};

void make_parent(const std::string& path) {
  const fs::path p = fs::path(path).parent_path();
  if (!p.empty()) fs::create_directories(p);
}

// The plots folder, marked as this command's (a rerun may write into it again).
void make_plots_dir(const std::string& plots, const std::string& command) {
  fs::create_directories(plots);
  mark_output(plots, command);
}

void run_eval(const EvalArgs& a) {
  if (a.allow_duplicate_stamps) {
    std::cerr << "mcvo: warning: --allow-duplicate-stamps is deprecated and has no effect: repeated "
                 "timestamps are kept by default (each row associated on its own, as evo); "
                 "--strict-stamps refuses them\n";
  }
  check_outputs("eval", {{"--json", a.json}, {"--csv", a.csv}, {"--md", a.md}, {"--per-frame", a.per_frame}}, a.plots,
                {a.files.gt, a.files.est, a.files.frames, a.files.gt_times, a.files.est_times}, a.force);
  EvalOptions o;
  o.assoc.method = parse_assoc_method(a.assoc);
  o.assoc.max_diff_s = a.max_diff;
  o.assoc.max_gap_s = a.max_gap;
  o.assoc.offset_s = a.offset;
  o.assoc.one_to_one = a.one_to_one;
  o.align.method = parse_align_method(a.align);
  o.align.first_n = a.align_first_n;
  o.align.degenerate_roll = parse_degenerate_roll(a.degenerate_roll);
  o.rpe.delta = a.delta;
  if (a.delta_unit == "frames") o.rpe.unit = DeltaUnit::kFrames;
  else if (a.delta_unit == "m") o.rpe.unit = DeltaUnit::kMeters;
  else throw InputError("", 0, "--delta-unit", "frames|m, got '" + a.delta_unit + "'");
  o.rpe.all_pairs = a.all_pairs;
  if (!a.segments.empty()) o.kitti = parse_kitti_segments(a.segments);
  o.kitti.step_frames = a.step;
  if (const std::string why = o.check(); !why.empty()) throw InputError("", 0, "mcvo eval", why);
  EvalResult r;
  // A dataset folder without an EuRoC ground-truth CSV (e.g. the KITTI odometry layout): its
  // reader gives the ground truth in the body frame the VO estimates, at the frames' stamps.
  EvalFiles files = a.files;
  std::optional<ScopedTempFile> kitti_gt;
  if (fs::is_directory(files.gt) &&
      !fs::exists(fs::path(files.gt) / "mav0/state_groundtruth_estimate0/data.csv") &&
      !fs::exists(fs::path(files.gt) / "state_groundtruth_estimate0/data.csv")) {
    const auto reader = DatasetReader::open(files.gt);
    if (!reader->ground_truth())
      throw InputError(files.gt, 0, "--gt", "a dataset with ground truth (this one has none)");
    kitti_gt.emplace(fs::temp_directory_path() / ("mcvo-gt-" + std::to_string(::getpid()) + ".tum"));
    write_tum(kitti_gt->path.string(), *reader->ground_truth());
    files.gt = kitti_gt->path.string();
    files.gt_format = "tum";
  }
  try {
    r = evaluate_files(files, o);
  } catch (const InputError& e) {
    if (e.expected().find("duplicate of line") == std::string::npos) throw;
    throw InputError(e.file(), e.line(), e.key(),
                     e.expected() + "; without --strict-stamps each row of a repeated stamp is kept and "
                                    "associated on its own, as evo does");
  }
  std::cout << summary_text(r, false);
  // Warnings (no RPE pair, frames.csv from another run, ...) on stderr, where they are seen.
  for (const std::string& w : r.warnings) std::cerr << "mcvo: warning: " << w << "\n";
  nlohmann::json j = to_json(r);
  j["binary"] = build_info_json();  // the binary that scored it (core/build_info.hpp)
  if (!a.json.empty()) {
    make_parent(a.json);
    write_file_atomic(a.json, j.dump(2) + "\n");
  }
  if (!a.csv.empty()) {
    make_parent(a.csv);
    write_file_atomic(a.csv, metrics_csv(j));
  }
  if (!a.md.empty()) {
    make_parent(a.md);
    write_file_atomic(a.md, markdown_table({{fs::path(a.files.est).filename().string(), j}}));
  }
  std::string per_frame = a.per_frame;
  if (per_frame.empty() && !a.plots.empty()) {
    make_plots_dir(a.plots, "eval");
    per_frame = (fs::path(a.plots) / "per_frame.csv").string();
  }
  if (!per_frame.empty()) {
    make_parent(per_frame);
    write_file_atomic(per_frame, r.per_frame.to_csv());
  }
  if (!a.plots.empty()) {
    make_plots_dir(a.plots, "eval");
    std::string note;
    const std::string json_path = a.json.empty() ? (fs::path(a.plots) / "eval.json").string() : a.json;
    if (a.json.empty()) write_file_atomic(json_path, j.dump(2) + "\n");
    if (run_plot_script("plot_trajectory.py", {per_frame, json_path, a.plots}, &note)) {
      std::cout << "plots: " << a.plots << "\n";
    } else {
      std::cout << "note: " << note << "\n";
    }
  }
}

void run_gmm(const GmmArgs& a) {
  check_outputs("gmm", {{"--json", a.json}, {"--per-frame", a.per_frame}}, a.plots, {a.frames, a.test}, a.force);
  GmmOptions o;
  o.k = a.k;
  o.init = parse_gmm_init(a.init);
  o.restarts = a.restarts;
  o.seed = a.seed;
  if (const std::string why = o.check(); !why.empty()) throw InputError("", 0, "mcvo gmm", why);
  const std::vector<std::string> cols = split_commas(a.columns);
  const Table train = Table::read_csv(a.frames);
  for (const auto& c : cols) {
    if (!train.has(c) && (c == "pos_err_m" || c == "rot_err_deg")) {
      throw InputError(a.frames, 1, c,
                       "a column '" + c + "': the VO's frames.csv has no errors; make the GMM input with "
                       "`mcvo eval --frames frames.csv --per-frame OUT.csv` and pass OUT.csv");
    }
  }
  std::optional<Table> test;
  if (!a.test.empty()) test = Table::read_csv(a.test);
  const GmmStudy st = run_gmm_study(train, cols, o, test ? &*test : nullptr);
  const auto& j = st.json;
  std::cout << "GMM: K=" << st.model.k() << " (" << a.init << ", " << a.restarts << " restarts, seed " << a.seed
            << ") on " << st.model.n_train << " rows of " << a.frames << "\n";
  std::cout << "  columns: " << a.columns << "\n";
  for (int c = 0; c < st.model.k(); ++c) {
    std::cout << "  component " << c << ": weight " << st.model.weights(c) << ", mean";
    const Eigen::VectorXd mu = st.model.mean(c);
    for (int d = 0; d < mu.size(); ++d) std::cout << " " << mu(d);
    std::cout << "\n";
  }
  std::cout << "  train mean log-likelihood " << j["train_mean_loglik"].get<double>();
  if (j.contains("test_mean_loglik")) std::cout << ", test " << j["test_mean_loglik"].get<double>();
  std::cout << ", BIC " << j["bic"].get<double>() << (st.model.converged ? "" : " (not converged)") << "\n";
  if (!a.json.empty()) {
    make_parent(a.json);
    write_file_atomic(a.json, j.dump(2) + "\n");
  }
  std::string per_frame = a.per_frame;
  if (per_frame.empty() && !a.plots.empty()) {
    make_plots_dir(a.plots, "gmm");
    per_frame = (fs::path(a.plots) / "gmm_points.csv").string();
  }
  if (!per_frame.empty()) {
    make_parent(per_frame);
    write_file_atomic(per_frame, st.per_frame_csv);
  }
  if (!a.plots.empty()) {
    make_plots_dir(a.plots, "gmm");
    const std::string json_path = a.json.empty() ? (fs::path(a.plots) / "gmm.json").string() : a.json;
    if (a.json.empty()) write_file_atomic(json_path, j.dump(2) + "\n");
    std::string note;
    if (run_plot_script("plot_gmm.py", {per_frame, json_path, a.plots}, &note)) {
      std::cout << "plots: " << a.plots << "\n";
    } else {
      std::cout << "note: " << note << "\n";
    }
  }
}

}  // namespace

void register_eval_commands(CLI::App& app) {
  auto ea = std::make_shared<EvalArgs>();
  CLI::App* e = app.add_subcommand("eval", "Score an estimated trajectory against ground truth (ATE, RPE, KITTI drift)");
  e->add_option("--gt", ea->files.gt, "Ground truth: TUM/KITTI/EuRoC file, or an EuRoC dataset directory")->required();
  e->add_option("--est", ea->files.est, "Estimated trajectory file")->required();
  e->add_option("--gt-format", ea->files.gt_format, "tum|kitti|euroc (default: detect from content)");
  e->add_option("--est-format", ea->files.est_format, "tum|kitti|euroc (default: detect from content)");
  e->add_option("--gt-times", ea->files.gt_times, "KITTI times file for the ground truth (default: 10 Hz by index)");
  e->add_option("--est-times", ea->files.est_times, "KITTI times file for the estimate (default: 10 Hz by index)");
  e->add_flag("--strict-stamps", ea->files.strict_stamps,
              "Refuse trajectories with a repeated timestamp (default: keep every row, as evo)");
  e->add_flag("--allow-duplicate-stamps", ea->allow_duplicate_stamps,
              "Deprecated, no effect: repeated timestamps are kept by default");
  e->add_option("--align", ea->align, "none|se3|sim3|first")->capture_default_str();
  e->add_option("--align-first-n", ea->align_first_n, "Align on the first N matched poses only (0 = all)")
      ->capture_default_str();
  e->add_option("--degenerate-roll", ea->degenerate_roll,
                 "se3/sim3 on nearly collinear positions: take the rotation about the travel axis from "
                 "orientation|first-pose, or positions (Umeyama as is; no rotation error reported)")
      ->capture_default_str();
  e->add_option("--assoc", ea->assoc, "nearest|interp")->capture_default_str();
  e->add_flag("--one-to-one", ea->one_to_one, "nearest: greedy one-to-one matching (TUM associate.py)");
  e->add_option("--max-diff", ea->max_diff, "nearest: largest stamp difference [s]")->capture_default_str();
  e->add_option("--max-gap", ea->max_gap, "interp: largest ground-truth bracket to interpolate over [s]")
      ->capture_default_str();
  e->add_option("--offset", ea->offset, "Clock offset added to estimate stamps [s]")->capture_default_str();
  e->add_option("--segments", ea->segments, "KITTI segment lengths: 100,200,... [m] or 10%,20%,... of the path");
  e->add_option("--step", ea->step, "KITTI: start a segment every N frames")->capture_default_str();
  e->add_option("--delta", ea->delta, "RPE delta")->capture_default_str();
  e->add_option("--delta-unit", ea->delta_unit, "RPE delta unit: frames|m")->capture_default_str();
  e->add_flag("--all-pairs", ea->all_pairs, "RPE over all pairs instead of consecutive ones");
  e->add_option("--frames", ea->files.frames, "The VO's frames.csv (quality, stage, indicators)");
  e->add_option("--per-frame", ea->per_frame, "Write the per-frame error table (joined with --frames) here");
  e->add_option("--json", ea->json, "Write the metrics as JSON here");
  e->add_option("--csv", ea->csv, "Write the scalar metrics as a one-row CSV here");
  e->add_option("--md", ea->md, "Write a Markdown summary table here");
  e->add_option("--plots", ea->plots, "Write PNG plots into this directory (new, empty or an earlier eval plots folder)");
  e->add_flag("--force", ea->force, "Overwrite existing output files (never the inputs)");
  e->callback([ea] { run_eval(*ea); });

  auto ga = std::make_shared<GmmArgs>();
  CLI::App* g = app.add_subcommand("gmm", "Fit a Gaussian mixture to per-frame indicators and errors");
  g->add_option("frames", ga->frames, "Per-frame table (CSV with header), e.g. from mcvo eval --per-frame")->required();
  g->add_option("--k", ga->k, "Number of components")->capture_default_str();
  g->add_option("--init", ga->init, "paper|kmeans++")->capture_default_str();
  g->add_option("--columns", ga->columns, "Columns to model")->capture_default_str();
  g->add_option("--test", ga->test, "Held-out table to score");
  g->add_option("--restarts", ga->restarts, "EM restarts (best log-likelihood wins)")->capture_default_str();
  g->add_option("--seed", ga->seed, "Random seed")->capture_default_str();
  g->add_option("--json", ga->json, "Write the model and scores as JSON here");
  g->add_option("--per-frame", ga->per_frame, "Write responsibilities, log-likelihood and outlier score per row");
  g->add_option("--plots", ga->plots, "Write PNG plots into this directory (new, empty or an earlier gmm plots folder)");
  g->add_flag("--force", ga->force, "Overwrite existing output files (never the inputs)");
  g->callback([ga] { run_gmm(*ga); });
}

}  // namespace mcvo::cli
