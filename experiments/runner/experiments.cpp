#include "experiments/runner/experiments.hpp"

#include <sys/utsname.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cstdio>
#include <ctime>
#include <fstream>
#include <ostream>
#include <sstream>
#include <thread>

#include <nlohmann/json.hpp>

#include "core/error.hpp"
#include "core/cpu.hpp"
#include "core/fs.hpp"
#include "experiments/runner/process.hpp"

#ifndef MCVO_SOURCE_DIR
#define MCVO_SOURCE_DIR "."
#endif

namespace fs = std::filesystem;

namespace mcvo::runner {
namespace {

std::string utc_now() {
  const std::time_t t = std::time(nullptr);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%d %H:%M UTC", std::gmtime(&t));
  return buf;
}

std::string capture(const std::string& shell_command) {
  std::string out;
  FILE* p = ::popen(shell_command.c_str(), "r");
  if (!p) return out;
  std::array<char, 256> buf{};
  while (std::fgets(buf.data(), buf.size(), p)) out += buf.data();
  ::pclose(p);
  while (!out.empty() && (out.back() == '\n' || out.back() == '\r')) out.pop_back();
  return out;
}

std::string fixed(double v, int digits) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  return buf;
}

fs::path default_work(const fs::path& mcvo, const std::string& name) { return mcvo.parent_path() / "work" / name; }

fs::path resolve_mcvo(const SweepRunOptions& o) { return o.mcvo.empty() ? self_executable() : o.mcvo; }

std::string default_scenario(const std::string& given) {
  if (!given.empty()) return fs::absolute(given).lexically_normal().string();
  const fs::path rel = "experiments/scenarios/default.yaml";
  if (fs::exists(rel)) return fs::absolute(rel).lexically_normal().string();
  return (source_dir() / rel).string();
}

fs::path work_folder(const SweepSpec& spec, const SweepRunOptions& options) {
  return options.work.empty() ? default_work(resolve_mcvo(options), spec.name) : options.work;
}

// Before the first job: the results folder must be new, empty or an earlier output of the same
// command (it is updated in place, so a rerun resumes), and so must the work folder; neither may be
// or lie inside an input. Both are then marked as this command's. Results folders made before
// markers existed are recognised by the files the command writes.
void prepare_output_folders(const SweepSpec& spec, const SweepRunOptions& options, const fs::path& work) {
  OutputRules rules;
  rules.command = options.command;
  rules.force = options.force;
  rules.use = OutputUse::kUpdate;
  if (!spec.file.empty() && spec.file.front() != '<') rules.inputs.push_back(spec.file);
  if (!spec.scenario.empty()) rules.inputs.push_back(spec.scenario);
  rules.flag = "--out";
  rules.legacy_files = options.command == "bench-e2e" ? std::vector<std::string>{"e2e.csv"}
                                                     : std::vector<std::string>{"sweep.json", "summary.csv"};
  check_output_dir(options.out, rules);
  rules.flag = "--work";
  rules.legacy_files = {"datasets", "runs"};
  check_output_dir(work, rules);
  check_distinct_outputs({{"--out", options.out}, {"--work", work}});
  fs::create_directories(options.out);
  mark_output(options.out, options.command);
  fs::create_directories(work);
  mark_output(work, options.command);
}

// Runs the jobs of a sweep and gathers the rows; writes nothing into out.
SweepResult execute_sweep(const SweepSpec& spec, const SweepRunOptions& options) {
  if (const auto err = options.check(); !err.empty()) throw std::invalid_argument(err);
  const auto start = std::chrono::steady_clock::now();
  SweepResult res;
  res.layout.mcvo = resolve_mcvo(options);
  res.layout.work = work_folder(spec, options);
  fs::create_directories(res.layout.work);
  const SweepGrid grid = expand_grid(spec);
  const auto jobs = make_jobs(spec, grid, res.layout);
  if (options.progress) {
    *options.progress << "sweep " << spec.name << ": " << grid.datasets.size() << " dataset(s), " << grid.runs.size()
                      << " run(s); work folder " << res.layout.work.string() << std::endl;
  }
  RunnerOptions ro;
  ro.jobs = options.jobs;
  ro.retry_failed = options.retry_failed;
  ro.progress = options.progress;
  res.outcomes = run_jobs(jobs, ro);
  for (const auto& o : res.outcomes) res.failed_jobs += o.status == "ok" ? 0 : 1;
  res.rows = collect_rows(spec, grid, res.layout);
  res.summary = rows_table(res.rows);
  res.aggregate = aggregate(res.rows);
  res.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return res;
}

nlohmann::json grid_json(const SweepSpec& spec, const SweepGrid& grid) {
  nlohmann::json j;
  j["name"] = spec.name;
  j["file"] = spec.file;
  j["scenario"] = spec.scenario;
  j["datasets"] = nlohmann::json::array();
  for (const auto& d : grid.datasets) j["datasets"].push_back({{"id", d.id}, {"scenario", d.scenario_file}, {"set", d.set}});
  j["runs"] = nlohmann::json::array();
  for (const auto& r : grid.runs) {
    j["runs"].push_back({{"id", r.id}, {"dataset", grid.datasets[r.dataset].id}, {"cameras", r.cameras.cameras}});
  }
  return j;
}

Table report_table(const SweepSpec& spec, const Table& aggregate) {
  std::vector<std::string> cols, labels;
  if (spec.scenarios.size() > 1) {
    cols.push_back("scenario");
    labels.push_back("scenario");
  }
  cols.insert(cols.end(), {"lighting", "camera_set", "num_cameras"});
  labels.insert(labels.end(), {"lighting", "cameras", "N"});
  if (spec.evals.size() > 1) {
    cols.push_back("eval");
    labels.push_back("eval");
  }
  cols.insert(cols.end(), {"n_runs", "n_failed", "success_rate", "kitti_t_err_pct", "kitti_r_err_deg_per_m",
                           "ate_trans_rmse_m", "endpoint_drift_pct", "resets", "realtime_factor"});
  labels.insert(labels.end(), {"runs", "failed", "success", "t_err %", "r_err deg/m", "ATE m", "drift %",
                               "resets", "RTF"});
  return select_columns(aggregate, cols, labels);
}

void copy_some_frames(const SweepResult& res, const fs::path& out, ReportSection* frames, ReportSection* overlays) {
  // One middle frame of cam0 and of the last camera per dataset; one error plot per run.
  std::vector<std::string> done;
  for (const auto& row : res.rows) {
    const std::string ds = row.keys.at("dataset_id");
    if (std::find(done.begin(), done.end(), ds) != done.end()) continue;
    done.push_back(ds);
    const fs::path mav = res.layout.work / "datasets" / ds / "dataset" / "mav0";
    int ncam = 0;
    while (fs::is_directory(mav / ("cam" + std::to_string(ncam)))) ++ncam;
    std::vector<int> cams = {0};
    if (ncam > 1) cams.push_back(ncam - 1);
    for (int cam : cams) {
      std::vector<fs::path> pngs;
      const fs::path data = mav / ("cam" + std::to_string(cam)) / "data";
      if (!fs::is_directory(data)) continue;
      for (const auto& e : fs::directory_iterator(data)) {
        if (e.path().extension() == ".png") pngs.push_back(e.path());
      }
      if (pngs.empty()) continue;
      std::sort(pngs.begin(), pngs.end());
      const std::string name = "frames/" + ds + "_cam" + std::to_string(cam) + ".png";
      if (write_thumbnail(pngs[pngs.size() / 2], out / name, 320)) {
        frames->images.push_back({name, ds + ", cam" + std::to_string(cam) + " (" + row.keys.at("lighting") + ")"});
      }
    }
  }
  // Overlays and error plots of the first camera set's runs only: a few small files.
  const std::string first_set = res.rows.empty() ? "" : res.rows.front().keys.at("camera_set");
  auto pngs_in = [](const fs::path& dir, const std::string& must_contain) {
    std::vector<fs::path> out;
    if (!fs::is_directory(dir)) return out;
    for (const auto& e : fs::directory_iterator(dir)) {
      const std::string name = e.path().filename().string();
      if (e.path().extension() == ".png" && name.find(must_contain) != std::string::npos) out.push_back(e.path());
    }
    std::sort(out.begin(), out.end());
    return out;
  };
  for (const auto& row : res.rows) {
    if (row.keys.at("camera_set") != first_set) continue;
    const fs::path run = res.layout.work / "runs" / row.keys.at("run_id");
    const auto over = pngs_in(run / "overlays", "_cam0");
    if (!over.empty()) {
      const fs::path pick = over[over.size() / 2];
      const std::string name = "frames/" + row.keys.at("run_id") + "_overlay.png";
      if (write_thumbnail(pick, out / name, 320)) {
        overlays->images.push_back({name, row.keys.at("run_id") + ": active points, " + pick.filename().string()});
      }
    }
    const auto plots = pngs_in(run / ("plots_" + row.keys.at("eval")), "");
    if (plots.empty()) continue;
    fs::path pick = plots.front();
    for (const auto& p : plots) {
      const std::string n = p.filename().string();
      if (n.find("top") != std::string::npos || n.find("traj") != std::string::npos) {
        pick = p;
        break;
      }
    }
    const std::string name = "frames/" + row.keys.at("run_id") + "_" + pick.stem().string() + ".png";
    if (write_thumbnail(pick, out / name, 480)) {
      overlays->images.push_back({name, row.keys.at("run_id") + ": " + pick.filename().string()});
    }
  }
}

}  // namespace

std::string SweepRunOptions::check() const {
  if (out.empty()) return "out must name a results folder";
  if (jobs < 1 || jobs > 256) return "jobs must be in [1, 256], got " + std::to_string(jobs);
  return "";
}

std::string DemoOptions::check() const {
  if (out.empty()) return "out must name a folder";
  if (jobs < 1 || jobs > 256) return "jobs must be in [1, 256], got " + std::to_string(jobs);
  return "";
}

std::string BenchOptions::check() const {
  if (out.empty()) return "out must name a folder";
  if (camera_counts.empty()) return "camera_counts must not be empty";
  for (int c : camera_counts) {
    if (c < 1 || c > 10) return "camera_counts must be in [1, 10] (surround-5x2), got " + std::to_string(c);
  }
  return "";
}

fs::path source_dir() { return MCVO_SOURCE_DIR; }

std::string source_commit() {
  const std::string src = source_dir().string();
  std::string h = capture("git -C '" + src + "' rev-parse --short HEAD 2>/dev/null");
  if (h.empty()) return "unknown";
  if (!capture("git -C '" + src + "' status --porcelain --untracked-files=no 2>/dev/null").empty()) h += "-dirty";
  return h;
}

std::string machine_description() {
  std::string cpu = cpu_model_name();
  if (cpu == "unknown") cpu = "unknown CPU";
  double mem_gb = 0;
  {
    std::ifstream f("/proc/meminfo");
    std::string key;
    double kb = 0;
    while (f >> key >> kb) {
      if (key == "MemTotal:") {
        mem_gb = kb / 1024.0 / 1024.0;
        break;
      }
      f.ignore(1 << 10, '\n');
    }
  }
  struct utsname u {};
  ::uname(&u);
  std::ostringstream s;
  s << cpu << ", " << std::thread::hardware_concurrency() << " logical cores available, " << fixed(mem_gb, 1)
    << " GiB RAM, " << u.sysname << " " << u.release << ", compiled with g++ " << __VERSION__
#ifdef NDEBUG
    << " (optimised, NDEBUG)";
#else
    << " (assertions on)";
#endif
  return s.str();
}

std::vector<std::string> make_plots(const SweepSpec& spec, const SweepRunOptions& options) {
  std::vector<std::string> written;
  if (options.python.empty() || !fs::exists(options.python)) return written;
  const fs::path script =
      options.plot_script.empty() ? source_dir() / "experiments/report/plot_sweep.py" : options.plot_script;
  if (!fs::exists(script)) return written;
  std::string metrics;
  for (const auto& m : spec.plot.metrics) metrics += (metrics.empty() ? "" : ",") + m;
  const fs::path plots = options.out / "plots";
  fs::create_directories(plots);
  const std::vector<std::string> argv = {options.python, script.string(), "--csv", (options.out / "aggregate.csv").string(),
                                         "--x", spec.plot.x, "--group", spec.plot.group, "--metrics", metrics,
                                         "--filter", "eval=" + spec.evals.front().name, "--title", spec.name,
                                         "--out", plots.string()};
  const fs::path log = plots / ".plot.log";
  const auto r = run_process(argv, log);
  if (r.ok()) {
    fs::remove(log);
  } else if (options.progress) {
    *options.progress << "sweep: plot script failed (exit " << r.exit_code << "), see " << log.string() << std::endl;
  }
  for (const auto& m : spec.plot.metrics) {
    if (fs::exists(plots / (m + ".png"))) written.push_back("plots/" + m + ".png");
  }
  return written;
}

Report sweep_report(const SweepSpec& spec, const SweepResult& res, const SweepRunOptions& options) {
  Report rep;
  rep.title = "Sweep: " + spec.name;
  int runs_ok = 0, runs = 0;
  for (const auto& o : res.outcomes) {
    if (o.id.rfind("run/", 0) == 0) {
      ++runs;
      runs_ok += o.status == "ok" ? 1 : 0;
    }
  }
  rep.intro.push_back("Made by `" + (options.command_line.empty() ? "mcvo sweep " + spec.file : options.command_line) +
                      "` at commit `" + source_commit() + "` on " + utc_now() + ". Sweep file: `" + spec.file + "`.");
  rep.intro.push_back(std::to_string(res.outcomes.size() - runs) + " dataset(s), " + std::to_string(runs) +
                      " VO run(s), " + std::to_string(runs_ok) + " finished; this invocation took " +
                      fixed(res.wall_s, 0) + " s (jobs finished by earlier invocations are reused).");
  ReportSection table;
  table.title = "Results";
  table.paragraphs.push_back(
      "Means over seeds and trajectories of each group (aggregate.csv; every run in summary.csv). "
      "success = fraction of frames tracked, a run that failed counts 0; t_err / r_err = KITTI-style "
      "segment errors; ATE = absolute trajectory RMSE after " + spec.evals.front().align +
      " alignment; drift = endpoint drift per distance travelled; RTF = real-time factor reported by `mcvo run`.");
  table.tables.push_back(report_table(spec, res.aggregate));
  table.table_captions.push_back("");
  rep.sections.push_back(table);
  if (!res.plots.empty()) {
    ReportSection plots;
    plots.title = "Plots";
    for (const auto& p : res.plots) plots.images.push_back({p, fs::path(p).stem().string() + " vs " + spec.plot.x});
    rep.sections.push_back(plots);
  }
  ReportSection fails;
  fails.title = "Failures";
  for (const auto& o : res.outcomes) {
    if (o.status == "ok") continue;
    std::string line = "`" + o.id + "`: " + o.status;
    if (!o.record.failed_command.empty()) line += " in step `" + o.record.failed_command + "`";
    if (!o.record.steps.empty()) line += ", exit code " + std::to_string(o.record.steps.back().exit_code);
    fails.paragraphs.push_back(line);
  }
  if (!fails.paragraphs.empty()) {
    fails.paragraphs.insert(fails.paragraphs.begin(), "Logs are in `<work>/runs/<id>/log.txt` and `<work>/datasets/<id>/log.txt`.");
    rep.sections.push_back(fails);
  }
  return rep;
}

SweepResult run_sweep(const SweepSpec& spec, const SweepRunOptions& options) {
  if (const auto err = options.check(); !err.empty()) throw std::invalid_argument(err);
  prepare_output_folders(spec, options, work_folder(spec, options));
  SweepResult res = execute_sweep(spec, options);
  fs::create_directories(options.out);
  write_file_atomic(options.out / "summary.csv", to_csv(res.summary));
  write_file_atomic(options.out / "aggregate.csv", to_csv(res.aggregate));
  write_file_atomic(options.out / "sweep.json", grid_json(spec, expand_grid(spec)).dump(2) + "\n");
  res.plots = make_plots(spec, options);
  write_report(sweep_report(spec, res, options), options.out);
  if (options.progress) {
    *options.progress << "sweep " << spec.name << ": " << res.failed_jobs << " job(s) not ok; results in "
                      << options.out.string() << " (" << fixed(res.wall_s, 0) << " s)" << std::endl;
  }
  return res;
}

std::vector<std::string> demo_overrides(bool quick) {
  // Chosen so that 3 renders + 6 VO runs + 6 evals fit the 10-minute budget on 2 cores: measured
  // 4 s sequences took 250 s in all (renders ~25 s each, the day full-rig VO run 158 s).
  if (quick) return {"rig.width=320", "rig.height=240", "duration_s=3"};
  return {"rig.width=320", "rig.height=240", "duration_s=6"};
}

SweepSpec demo_spec(const DemoOptions& o) {
  if (const auto err = o.check(); !err.empty()) throw std::invalid_argument(err);
  SweepSpec s;
  s.file = "<mcvo demo>";
  s.name = "demo";
  s.scenario = default_scenario(o.scenario);
  s.set = demo_overrides(o.quick);
  s.set.insert(s.set.end(), o.set.begin(), o.set.end());
  s.scenarios = {ScenarioVariant{"default", "", {}}};
  s.lightings = {"day", "nir", "unlit"};
  s.camera_sets = {CameraSet{"full", {}}, CameraSet{"stereo", {0, 1}}};
  EvalSpec e;
  e.plots = true;
  s.evals = {e};
  s.overlay_every = o.quick ? 20 : 40;
  s.plot.x = "lighting";
  s.plot.group = "camera_set";
  s.plot.metrics = {"success_rate", "endpoint_drift_pct", "kitti_t_err_pct"};
  return s;
}

int run_demo(const DemoOptions& o, const SweepRunOptions& base) {
  SweepRunOptions ro = base;
  ro.out = o.out;
  ro.jobs = o.jobs;
  ro.command = "demo";
  const SweepSpec spec = demo_spec(o);
  if (o.work.empty()) {
    ro.work = default_work(resolve_mcvo(ro), o.quick ? "demo-quick" : "demo");
  } else {
    ro.work = o.work;
  }
  if (ro.command_line.empty()) ro.command_line = "mcvo demo";
  SweepResult res = run_sweep(spec, ro);
  Report rep = sweep_report(spec, res, ro);
  rep.title = "mcvo demo: full rig vs front stereo pair, day / NIR / unlit";
  std::string overrides;
  for (const auto& s : spec.set) overrides += (overrides.empty() ? "" : " ") + s;
  rep.intro.insert(rep.intro.begin(),
                   "The default scenario (`" + fs::path(spec.scenario).filename().string() +
                       "`, overrides `" + overrides +
                       "`) rendered under three lightings; the VO runs on every camera of the rig and on the front "
                       "stereo pair (cameras 0, 1) of the same images, and each run is scored against the exact "
                       "ground truth.");
  ReportSection frames, overlays;
  frames.title = "Sample frames";
  frames.paragraphs.push_back("The middle frame of the first and last camera of each dataset, reduced.");
  frames.image_grid = true;
  overlays.title = "Overlays and error plots (" + spec.camera_sets.front().name + ")";
  overlays.image_grid = true;
  copy_some_frames(res, o.out, &frames, &overlays);
  if (!frames.images.empty()) rep.sections.push_back(frames);
  if (!overlays.images.empty()) rep.sections.push_back(overlays);
  write_report(rep, o.out);
  return res.failed_jobs;
}

SweepSpec bench_spec(const BenchOptions& o) {
  if (const auto err = o.check(); !err.empty()) throw std::invalid_argument(err);
  SweepSpec s;
  s.file = "<mcvo bench e2e>";
  s.name = "bench-e2e";
  s.scenario = default_scenario(o.scenario);
  s.set = {"rig.preset=surround-5x2"};
  s.set.insert(s.set.end(), o.set.begin(), o.set.end());
  s.scenarios = {ScenarioVariant{"default", "", {}}};
  s.camera_sets.clear();
  for (int c : o.camera_counts) {
    CameraSet cs{std::to_string(c), {}};
    for (int i = 0; i < c; ++i) cs.cameras.push_back(i);
    s.camera_sets.push_back(cs);
  }
  return s;
}

int run_bench_e2e(const BenchOptions& o, const SweepRunOptions& base) {
  SweepRunOptions ro = base;
  ro.out = o.out;
  ro.jobs = 1;  // timings only mean something with nothing else running
  const SweepSpec spec = bench_spec(o);
  ro.work = o.work.empty() ? default_work(resolve_mcvo(ro), "bench-e2e") : o.work;
  ro.command = "bench-e2e";
  prepare_output_folders(spec, ro, ro.work);
  // Keep the rendered dataset, always re-measure the runs: remove the run jobs (folders with a
  // job record, or staging folders), never anything else.
  if (fs::is_directory(ro.work / "runs")) {
    for (const auto& e : fs::directory_iterator(ro.work / "runs")) {
      if (read_job_record(e.path()) || e.path().filename().string().find(".tmp-") != std::string::npos)
        fs::remove_all(e.path());
    }
  }
  auto loadavg = [] {
    std::ifstream f("/proc/loadavg");
    std::string a, b, c;
    f >> a >> b >> c;
    return a + " " + b + " " + c;
  };
  const std::string load_before = loadavg();
  SweepResult res = execute_sweep(spec, ro);
  const std::string load_after = loadavg();
  Table t;
  t.header = {"cameras", "realtime_factor", "vo_wall_s", "input_duration_s", "track_ms_mean", "peak_rss_mb",
              "success_rate", "ate_trans_rmse_m", "status"};
  for (const auto& r : res.rows) {
    t.rows.push_back({r.keys.at("num_cameras"), format_value(r.values.at("realtime_factor")),
                      format_value(r.values.at("vo_wall_s")), format_value(r.values.at("input_duration_s")),
                      format_value(r.values.at("track_ms_mean")), format_value(r.values.at("peak_rss_mb")),
                      format_value(r.values.at("success_rate")), format_value(r.values.at("ate_trans_rmse_m")),
                      r.keys.at("status")});
  }
  fs::create_directories(o.out);
  write_file_atomic(o.out / "e2e.csv", to_csv(t));
  Report rep;
  rep.title = "End-to-end benchmark: VO real-time factor vs camera count";
  std::string overrides;
  for (const auto& s : spec.set) overrides += (overrides.empty() ? "" : " ") + s;
  rep.intro.push_back("Command: `" + (ro.command_line.empty() ? std::string("mcvo bench e2e") : ro.command_line) +
                      "` at commit `" + source_commit() + "` on " + utc_now() + ".");
  rep.intro.push_back("Machine: " + machine_description() + ". Load average (1, 5, 15 min) before: " +
                      load_before + ", after: " + load_after +
                      " (a load above the core count means other processes shared the cores and the RTF is lower "
                      "than on an idle machine).");
  rep.intro.push_back("One dataset is rendered from `" + fs::path(spec.scenario).filename().string() + "` with `" +
                      overrides + "`; `mcvo run` then processes the first N cameras of it, one run at a time with "
                      "nothing else started by the benchmark. RTF is the real-time factor `mcvo run` reports in run.json; "
                      "peak memory is the child's maximum resident set (getrusage); track ms is the mean of "
                      "frames.csv track_ms.");
  ReportSection sec;
  sec.title = "Results";
  sec.tables.push_back(select_columns(t, t.header,
                                      {"cameras", "RTF", "VO wall s", "input s", "track ms", "peak MB", "success",
                                       "ATE m", "status"}));
  sec.table_captions.push_back("");
  rep.sections.push_back(sec);
  write_report(rep, o.out);
  if (ro.progress) *ro.progress << "bench e2e: results in " << o.out.string() << std::endl;
  return res.failed_jobs;
}

}  // namespace mcvo::runner
