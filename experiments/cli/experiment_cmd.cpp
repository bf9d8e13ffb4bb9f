// `mcvo demo`, `mcvo sweep`, `mcvo bench e2e`: experiments that start the mcvo binary itself
// for every render, run and eval (see experiments/runner/ and docs/experiments.md).
#include "experiments/cli/commands.hpp"

#ifdef MCVO_HAVE_RUNNER
#include <cstdlib>
#include <iostream>
#include <memory>
#include <sstream>
#include <thread>

#include "core/config.hpp"
#include "core/error.hpp"
#include "experiments/runner/experiments.hpp"
#include "renderer/settings.hpp"
#include "sim/scenario.hpp"

namespace mcvo::cli {
namespace {

// Failed jobs are results, not input errors: report them and exit 1 (main maps throws to 2).
void exit_if_failed(int failed, const std::string& what) {
  if (failed <= 0) return;
  std::cerr << what << ": " << failed << " job(s) failed or were blocked; see the Failures section of the report"
            << std::endl;
  std::exit(1);
}

int default_jobs() { return std::max(1u, std::thread::hardware_concurrency()); }

std::vector<int> parse_counts(const std::string& text) {
  std::vector<int> out;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    try {
      size_t used = 0;
      out.push_back(std::stoi(item, &used));
      if (used != item.size()) throw std::invalid_argument(item);
    } catch (const std::exception&) {
      throw InputError("--cameras", 0, "--cameras", "comma-separated camera counts, got '" + text + "'");
    }
  }
  return out;
}

void check_or_throw(const std::string& err, const std::string& what) {
  if (!err.empty()) throw InputError(what, 0, "", err);
}

}  // namespace

void register_experiment_commands(CLI::App& app, CLI::App& bench) {
  // --- sweep ---
  struct SweepArgs {
    std::string file = "experiments/sweeps/cameras.yaml";
    std::string out, work;
    int jobs = default_jobs();
    bool retry_failed = false;
    bool force = false;
    bool print_keys = false;
    std::vector<std::string> set;
    std::string mcvo;
  };
  auto sa = std::make_shared<SweepArgs>();
  CLI::App* sweep = app.add_subcommand(
      "sweep",
      "Grid over camera subsets x lighting x trajectory x seed: render each dataset once, run the VO on camera "
      "subsets in parallel, score, summarise (summary.csv, aggregate.csv, plots, README.md, index.html). "
      "Finished jobs are kept, so rerunning resumes an interrupted sweep.");
  sweep->add_option("sweep", sa->file, "Sweep file")->capture_default_str();
  sweep->add_option("--out", sa->out, "Results folder (small files only); required");
  sweep->add_flag("--print-keys", sa->print_keys, "Print every key of a sweep file as a Markdown table and exit");
  sweep->add_option("--work", sa->work, "Folder for datasets and runs (default: <mcvo dir>/work/<sweep name>)");
  sweep->add_option("--jobs,-j", sa->jobs, "Jobs running at once")->capture_default_str()->check(CLI::Range(1, 256));
  sweep->add_flag("--retry-failed", sa->retry_failed, "Rerun jobs that failed in an earlier invocation");
  sweep->add_flag("--force", sa->force,
                  "Write into an existing --out / --work folder that is not an earlier sweep's (files of the same "
                  "names are overwritten, nothing is deleted)");
  sweep->add_option("--mcvo", sa->mcvo, "Executable for every step (default: this mcvo)");
  sweep->add_option("--set", sa->set, "Override a key of the sweep file: key=value (YAML value)");
  sweep->callback([sa]() {
    if (sa->print_keys) {
      std::cout << markdown_key_table(runner::sweep_key_docs());
      return;
    }
    if (sa->out.empty()) throw InputError("mcvo sweep", 0, "--out", "a results folder (mcvo sweep FILE --out DIR)");
    runner::SweepSpec spec = runner::load_sweep(sa->file, sa->set);
    // Every dataset's scenario as `mcvo render` will load it, before the first job starts.
    runner::validate_sweep(spec, [](const std::string& file, const std::vector<std::string>& set) {
      const Scenario s = load_scenario(file, set);
      (void)renderer::read_render_settings(s);
      return runner::ScenarioFacts{s.rig.size(), s.mocap.enabled};
    });
    runner::SweepRunOptions ro;
    ro.out = sa->out;
    ro.work = sa->work;
    ro.jobs = sa->jobs;
    ro.retry_failed = sa->retry_failed;
    ro.force = sa->force;
    ro.mcvo = sa->mcvo;
    ro.progress = &std::cerr;
    ro.command_line = "mcvo sweep " + sa->file + " --out " + sa->out;
    for (const auto& s : sa->set) ro.command_line += " --set " + s;
    const auto res = runner::run_sweep(spec, ro);
    exit_if_failed(res.failed_jobs, "sweep");
  });

  // --- demo ---
  auto da = std::make_shared<runner::DemoOptions>();
  da->jobs = default_jobs();
  // Outside the tracked tree (build/ is ignored): refreshing the committed copy is an explicit
  // `--out results/demo`.
  auto da_out = std::make_shared<std::string>("build/demo");
  auto da_work = std::make_shared<std::string>();
  auto da_mcvo = std::make_shared<std::string>();
  auto da_force = std::make_shared<bool>(false);
  CLI::App* demo = app.add_subcommand(
      "demo",
      "Render the default scenario (4-camera rig, urban loop) by day, NIR and unlit; run the VO on the full rig "
      "and on the front stereo pair; score; write a Markdown + HTML report with plots and sample frames. "
      "Defaults 320x240, 6 s per lighting and 5 seeds (tables give a 95 % interval over them); --quick: 3 s, "
      "one seed. The report states how long its invocation took.");
  demo->add_option("--out", *da_out, "Report folder (the committed copy: --out results/demo)")->capture_default_str();
  demo->add_option("--work", *da_work, "Folder for datasets and runs (default: <mcvo dir>/work/demo)");
  demo->add_flag("--quick", da->quick, "Shorter sequences (3 s) and one seed, a smoke test");
  demo->add_option("--seeds", da->seeds, "Seeds 1..N per lighting (default 5; 1 with --quick)")
      ->check(CLI::Range(1, 100));
  demo->add_option("--jobs,-j", da->jobs, "Jobs running at once")->capture_default_str()->check(CLI::Range(1, 256));
  demo->add_option("--set", da->set, "Extra scenario override key=value for every dataset");
  demo->add_option("--mcvo", *da_mcvo, "Executable for every step (default: this mcvo)");
  demo->add_flag("--force", *da_force, "Write into an existing --out / --work folder that is not an earlier demo's");
  demo->add_option("--scenario", da->scenario, "Scenario file (default experiments/scenarios/default.yaml)");
  demo->callback([da, da_out, da_work, da_mcvo, da_force]() {
    da->out = *da_out;
    da->work = *da_work;
    check_or_throw(da->check(), "mcvo demo");
    runner::SweepRunOptions ro;
    ro.out = da->out;
    ro.mcvo = *da_mcvo;
    ro.force = *da_force;
    ro.progress = &std::cerr;
    ro.command_line = std::string("mcvo demo") + (da->quick ? " --quick" : "") +
                      (da->seeds > 0 ? " --seeds " + std::to_string(da->seeds) : "") + " --out " + da->out.string();
    const int failed = runner::run_demo(*da, ro);
    std::cerr << "demo: open " << (da->out / "index.html").string() << std::endl;
    exit_if_failed(failed, "demo");
  });

  // --- bench e2e ---
  auto ba = std::make_shared<runner::BenchOptions>();
  auto ba_out = std::make_shared<std::string>("results/bench");
  auto ba_work = std::make_shared<std::string>();
  auto ba_counts = std::make_shared<std::string>("2,4,6,8,10");
  auto ba_mcvo = std::make_shared<std::string>();
  auto ba_force = std::make_shared<bool>(false);
  CLI::App* e2e = bench.add_subcommand(
      "e2e", "End-to-end real-time factor and peak memory of `mcvo run` for 2..10 cameras of one surround-5x2 "
             "dataset (runs one at a time); writes e2e.csv and a README with the machine description.");
  e2e->add_option("--out", *ba_out, "Results folder")->capture_default_str();
  e2e->add_option("--work", *ba_work, "Folder for the dataset and runs (default: <mcvo dir>/work/bench-e2e)");
  e2e->add_option("--cameras", *ba_counts, "Camera counts (first N cameras)")->capture_default_str();
  e2e->add_option("--set", ba->set, "Scenario override key=value");
  e2e->add_option("--vo-set", ba->vo_set, "VO override for every run, e.g. --vo-set mapper.threaded=true");
  e2e->add_option("--repeat", ba->repeat, "Runs per camera count; the table shows medians")
      ->capture_default_str()
      ->check(CLI::Range(1, 20));
  e2e->add_option("--mcvo", *ba_mcvo, "Executable for every step (default: this mcvo)");
  e2e->add_flag("--force", *ba_force, "Write into an existing --out / --work folder that is not an earlier bench e2e's");
  e2e->add_option("--scenario", ba->scenario, "Scenario file (default experiments/scenarios/default.yaml)");
  e2e->callback([ba, ba_out, ba_work, ba_counts, ba_mcvo, ba_force]() {
    ba->out = *ba_out;
    ba->work = *ba_work;
    ba->camera_counts = parse_counts(*ba_counts);
    check_or_throw(ba->check(), "mcvo bench e2e");
    runner::SweepRunOptions ro;
    ro.out = ba->out;
    ro.mcvo = *ba_mcvo;
    ro.force = *ba_force;
    ro.progress = &std::cerr;
    ro.command_line = "mcvo bench e2e --out " + ba->out.string() + " --cameras " + *ba_counts;
    for (const auto& s : ba->set) ro.command_line += " --set " + s;
    for (const auto& s : ba->vo_set) ro.command_line += " --vo-set " + s;
    ro.command_line += " --repeat " + std::to_string(ba->repeat);
    exit_if_failed(runner::run_bench_e2e(*ba, ro), "bench e2e");
  });
}

}  // namespace mcvo::cli

#else  // built without mcvo::runner: no experiment commands

namespace mcvo::cli {
void register_experiment_commands(CLI::App&, CLI::App&) {}
}  // namespace mcvo::cli

#endif
