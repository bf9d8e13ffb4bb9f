#pragma once
// The experiment commands behind `mcvo sweep`, `mcvo demo` and `mcvo bench e2e`: they build a
// SweepSpec, run its jobs (children of the mcvo binary), gather the results and write the
// small files that belong in results/ (CSV, JSON, Markdown, HTML, a few PNGs).
#include <filesystem>
#include <iosfwd>
#include <string>
#include <utility>
#include <vector>

#include "experiments/runner/report.hpp"
#include "experiments/runner/summary.hpp"
#include "experiments/runner/sweep.hpp"

namespace mcvo::runner {

struct SweepRunOptions {
  std::filesystem::path out;       // results folder (small files only)
  std::filesystem::path work;      // datasets and runs; "" = <mcvo dir>/work/<sweep name>
  std::filesystem::path mcvo;      // executable for every step; "" = this executable
  int jobs = 1;
  bool retry_failed = false;
  std::string python = "/usr/bin/python3";  // interpreter with matplotlib ("" = no plots)
  std::filesystem::path plot_script;        // "" = experiments/report/plot_sweep.py in the source tree
  std::string command_line;                 // recorded in the report
  std::ostream* progress = nullptr;
  // The command whose output marker the results and work folders carry ("sweep", "demo",
  // "bench-e2e"); an existing folder of another kind is refused unless force.
  std::string command = "sweep";
  bool force = false;
  std::string check() const;
};

struct SweepResult {
  std::vector<JobOutcome> outcomes;
  std::vector<ResultRow> rows;
  Table summary;     // one row per run and evaluation (summary.csv)
  Table aggregate;   // means over seeds and trajectories (aggregate.csv)
  std::vector<std::string> plots;  // written plot files, relative to out
  int failed_jobs = 0;
  double wall_s = 0.0;
  SweepLayout layout;
  // Identity of the executable every job ran (`<mcvo> version --json`, core/build_info.hpp).
  std::string binary_id;
  std::string binary_json;
};

// Runs (or resumes) a sweep and writes out/{summary.csv, aggregate.csv, plots/*.png,
// README.md, index.html, sweep.json}.
SweepResult run_sweep(const SweepSpec& spec, const SweepRunOptions& options);

// The sweep's report: what ran, the aggregate table, the plots. Callers may add sections.
Report sweep_report(const SweepSpec& spec, const SweepResult& result, const SweepRunOptions& options);

// Runs the plot script on out/aggregate.csv; returns the PNGs it wrote (relative to out).
std::vector<std::string> make_plots(const SweepSpec& spec, const SweepRunOptions& options);

struct DemoOptions {
  std::filesystem::path out = "build/demo";  // outside the tracked tree; --out results/demo refreshes the copy
  std::filesystem::path work;      // "" = <mcvo dir>/work/demo
  std::string scenario;            // "" = experiments/scenarios/default.yaml in the source tree
  bool quick = false;              // smaller and shorter, for a smoke test
  int seeds = 0;                   // seeds 1..seeds per lighting; 0 = 5 (published results), 1 with quick
  std::vector<std::string> set;    // extra scenario overrides
  int jobs = 2;
  std::string check() const;
};
// The scenario overrides the demo renders with (resolution, duration), quick or not.
std::vector<std::string> demo_overrides(bool quick);
SweepSpec demo_spec(const DemoOptions& options);
// Runs the demo sweep and writes its report with sample frames. Returns the number of failed jobs.
int run_demo(const DemoOptions& options, const SweepRunOptions& run_options);

struct BenchOptions {
  std::filesystem::path out = "results/bench";
  std::filesystem::path work;  // "" = <mcvo dir>/work/bench-e2e
  std::string scenario;        // "" = default scenario
  std::vector<int> camera_counts = {2, 4, 6, 8, 10};
  std::vector<std::string> set;  // scenario overrides (after rig.preset=surround-5x2)
  std::vector<std::string> vo_set;  // `mcvo run --set` overrides, e.g. mapper.threaded=true
  int repeat = 3;                   // runs per camera count; the table shows their median
  std::string check() const;
};
SweepSpec bench_spec(const BenchOptions& options);
// One row per camera count from the runs' rows (repeat runs each): medians, RTF range, cost
// relative to the first count, the largest peak memory (e2e.csv, the README's table).
Table bench_e2e_table(const std::vector<ResultRow>& rows);
// Renders once, runs each camera count one after another (no other job running) and writes
// out/{e2e.csv, README.md, index.html}. Returns the number of failed jobs.
int run_bench_e2e(const BenchOptions& options, const SweepRunOptions& run_options);

// The source tree this binary was built from (for default scenario and script paths).
std::filesystem::path source_dir();
// "2026-12-20 02:30 UTC": when a report was written.
std::string utc_now();
// One paragraph describing CPU, cores, memory and OS (the compiler is in the binary's identity).
std::string machine_description();
// The identity of an mcvo executable as (BuildInfo::id(), the "binary" JSON object as text): this
// process's own when `mcvo` is this executable, else what `<mcvo> version --json` prints
// (("", "") when it cannot tell: jobs of an unknown binary are never reused).
std::pair<std::string, std::string> executable_identity(const std::filesystem::path& mcvo);
// One line naming a binary for reports: "`f745287` (Release, GNU 12.2.0 -O3 -DNDEBUG, baseline sse2)".
std::string describe_binary(const std::string& binary_json);
// The renderer's SIMD paths of the datasets (their render.json), e.g. "Embree avx512, shading
// avx512 (cpu) on AMD EPYC" ("" when no dataset says).
std::string renderer_isa_summary(const SweepResult& result);
// A Markdown cell "mean ± half-width" (95 % Student-t, see stats.hpp), "mean (n=1)" or "" from an
// aggregate row's <metric>, <metric>_ci95 and <metric>_n.
std::string interval_cell(const Table& aggregate, size_t row, const std::string& metric);

}  // namespace mcvo::runner
