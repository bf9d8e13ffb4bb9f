#include "experiments/runner/experiments.hpp"

#include <sys/utsname.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <fstream>
#include <limits>
#include <map>
#include <optional>
#include <set>
#include <tuple>
#include <ostream>
#include <sstream>
#include <thread>

#include <nlohmann/json.hpp>

#include "core/build_info_json.hpp"
#include "core/error.hpp"
#include "core/cpu.hpp"
#include "core/fs.hpp"
#include "experiments/runner/process.hpp"
#include "experiments/runner/stats.hpp"

#ifndef MCVO_SOURCE_DIR
#define MCVO_SOURCE_DIR "."
#endif

namespace fs = std::filesystem;

namespace mcvo::runner {

std::string utc_now() {
  const std::time_t t = std::time(nullptr);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%d %H:%M UTC", std::gmtime(&t));
  return buf;
}

namespace {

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
  // Jobs are reused only when the binary that made them is the one that would run them now.
  std::tie(res.binary_id, res.binary_json) = executable_identity(res.layout.mcvo);
  ro.binary_id = res.binary_id;
  ro.binary_json = res.binary_json;
  if (options.progress) {
    *options.progress << "sweep " << spec.name << ": binary " << (res.binary_id.empty() ? "unknown" : res.binary_id)
                      << std::endl;
  }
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
  cols.insert(cols.end(), {"n_runs", "n_seeds", "n_failed", "success_rate", "kitti_t_err_pct",
                           "kitti_r_err_deg_per_m", "ate_trans_rmse_m", "endpoint_drift_pct", "resets",
                           "realtime_factor"});
  labels.insert(labels.end(), {"runs", "seeds", "failed", "success", "t_err %", "r_err deg/m", "ATE m", "drift %",
                               "resets", "RTF"});
  // Runs whose alignment the harness flagged as not determined by the positions (scoring).
  bool any_degenerate = false;
  if (const int c = aggregate.column("n_alignment_degenerate"); c >= 0) {
    for (const auto& r : aggregate.rows) any_degenerate |= !r[c].empty() && r[c] != "0";
  }
  if (any_degenerate) {
    cols.push_back("n_alignment_degenerate");
    labels.push_back("degenerate align.");
  }
  Table t = select_columns(aggregate, cols, labels);
  // Mean ± 95 % interval in place of the bare mean.
  for (const auto& m : kIntervalColumns) {
    const auto it = std::find(cols.begin(), cols.end(), m);
    if (it == cols.end()) continue;
    const size_t ci = static_cast<size_t>(it - cols.begin());
    for (size_t r = 0; r < t.rows.size(); ++r) t.rows[r][ci] = interval_cell(aggregate, r, m);
  }
  return t;
}

double cell_number(const Table& t, size_t row, const std::string& column) {
  const int c = t.column(column);
  if (c < 0 || row >= t.rows.size() || t.rows[row][c].empty()) return std::numeric_limits<double>::quiet_NaN();
  try {
    return std::stod(t.rows[row][c]);
  } catch (const std::exception&) {
    return std::numeric_limits<double>::quiet_NaN();
  }
}

std::string sig(double v, int digits) {
  char buf[48];
  std::snprintf(buf, sizeof buf, "%.*g", digits, v);
  return buf;
}

const char* metric_label(const std::string& m) {
  if (m == "success_rate") return "success";
  if (m == "kitti_t_err_pct") return "t_err %";
  if (m == "kitti_r_err_deg_per_m") return "r_err deg/m";
  if (m == "ate_trans_rmse_m") return "ATE m";
  if (m == "endpoint_drift_pct") return "drift %";
  return m.c_str();
}

// The comparison section (report.compare): for each group of the aggregate other than the compare
// column, every value of that column against the baseline value: both means with their intervals,
// the ratio baseline / value (for error metrics: how many times the baseline's error is; for
// success: value / baseline) and whether the two 95 % intervals are disjoint. Then one generated
// sentence per metric with the range of ratios: the figures a reading quotes, computed.
std::optional<ReportSection> comparison_section(const SweepSpec& spec, const Table& agg) {
  const ReportSpec& rs = spec.report;
  const int cc = agg.column(rs.compare_column);
  if (rs.compare_column.empty() || cc < 0) return std::nullopt;
  const std::string first_eval = spec.evals.front().name;
  // Rows of the first evaluation, keyed by the group columns other than the compare column.
  // The group columns that vary (a constant one, e.g. the only scenario, would only repeat itself).
  std::vector<std::string> key_cols;
  for (const auto& k : kGroupColumns) {
    if (k == rs.compare_column || k == "eval" || (rs.compare_column == "camera_set" && k == "num_cameras") ||
        (rs.compare_column == "num_cameras" && k == "camera_set"))
      continue;
    const int c = agg.column(k);
    if (c < 0) continue;
    std::set<std::string> distinct;
    for (const auto& r : agg.rows) distinct.insert(r[c]);
    if (distinct.size() > 1) key_cols.push_back(k);
  }
  std::vector<std::string> keys;
  std::map<std::string, std::map<std::string, size_t>> rows;  // key -> compare value -> row
  std::vector<std::string> values;
  for (size_t r = 0; r < agg.rows.size(); ++r) {
    if (agg.column("eval") >= 0 && agg.rows[r][agg.column("eval")] != first_eval) continue;
    std::string key;
    for (const auto& k : key_cols) {
      const int c = agg.column(k);
      if (c < 0 || agg.rows[r][c].empty()) continue;
      key += (key.empty() ? "" : ", ") + agg.rows[r][c];
    }
    if (key.empty()) key = "all";
    if (!rows.count(key)) keys.push_back(key);
    const std::string& v = agg.rows[r][cc];
    rows[key][v] = r;
    if (v != rs.compare_baseline && std::find(values.begin(), values.end(), v) == values.end()) values.push_back(v);
  }
  ReportSection sec;
  sec.title = "Comparison with " + rs.compare_column + " " + rs.compare_baseline;
  sec.paragraphs.push_back(
      "Computed from aggregate.csv (evaluation `" + first_eval + "`). ratio = baseline / other for the error "
      "metrics (how many times the baseline's error is), other / baseline for success; \"disjoint\" when the two "
      "95 % intervals do not overlap (with n=1 there is no interval and nothing is claimed).");
  for (const auto& m : rs.compare_metrics) {
    Table t;
    t.header = {"group", rs.compare_column, std::string(metric_label(m)) + " (" + rs.compare_column + " " +
                                                rs.compare_baseline + ")",
                std::string(metric_label(m)), "ratio", "intervals"};
    std::vector<double> ratios;
    int better = 0, disjoint_better = 0, compared = 0;
    const bool higher_is_better = m == "success_rate";
    for (const auto& key : keys) {
      const auto& byv = rows[key];
      const auto b = byv.find(rs.compare_baseline);
      if (b == byv.end()) continue;
      for (const auto& v : values) {
        const auto o = byv.find(v);
        if (o == byv.end()) continue;
        const double mb = cell_number(agg, b->second, m), mo = cell_number(agg, o->second, m);
        const double hb = cell_number(agg, b->second, m + "_ci95"), ho = cell_number(agg, o->second, m + "_ci95");
        double ratio = std::numeric_limits<double>::quiet_NaN();
        if (std::isfinite(mb) && std::isfinite(mo)) {
          ratio = higher_is_better ? (mb > 0 ? mo / mb : ratio) : (mo > 0 ? mb / mo : ratio);
          ++compared;
          const bool is_better = higher_is_better ? mo > mb : mo < mb;
          better += is_better ? 1 : 0;
          const bool disjoint = std::isfinite(hb) && std::isfinite(ho) &&
                                (mb - hb > mo + ho || mo - ho > mb + hb);
          disjoint_better += is_better && disjoint ? 1 : 0;
          if (std::isfinite(ratio)) ratios.push_back(ratio);
          t.rows.push_back({key, v, interval_cell(agg, b->second, m), interval_cell(agg, o->second, m),
                            std::isfinite(ratio) ? sig(ratio, 3) + "x" : "",
                            !std::isfinite(hb) || !std::isfinite(ho) ? "n=1" : disjoint ? "disjoint" : "overlap"});
        }
      }
    }
    if (t.rows.empty()) continue;
    std::string others;
    for (const auto& v : values) others += (others.empty() ? "" : ", ") + v;
    std::string line = std::string(metric_label(m)) + ": " + (higher_is_better ? "higher" : "lower") + " with " +
                       rs.compare_column + " " + others + " than with " + rs.compare_baseline + " in " +
                       std::to_string(better) + " of " + std::to_string(compared) + " comparisons (" +
                       std::to_string(disjoint_better) + " with disjoint 95 % intervals)";
    if (!ratios.empty()) {
      const auto [lo, hi] = std::minmax_element(ratios.begin(), ratios.end());
      line += "; ratio " + sig(*lo, 3) + "-" + sig(*hi, 3) + "x";
    }
    sec.paragraphs.push_back(line + ".");
    sec.tables.push_back(t);
    sec.table_captions.push_back(metric_label(m));
  }
  if (sec.tables.empty()) return std::nullopt;
  return sec;
}

// The Targets section (report.targets): every aggregate row a goal is about (its `where`, the
// first evaluation unless it names one), its mean ± interval, and the verdict: "met" when the mean
// is within the bound, "met, interval inside" when the whole 95 % interval is, "not met" otherwise.
std::optional<ReportSection> targets_section(const SweepSpec& spec, const Table& agg) {
  if (spec.report.targets.empty()) return std::nullopt;
  ReportSection sec;
  sec.title = "Targets";
  sec.paragraphs.push_back("The sweep file's goals (report.targets) against aggregate.csv: \"met\" when the mean "
                           "is within the bound, \"met, interval inside\" when the whole 95 % interval is.");
  Table t;
  t.header = {"target", "group", "measured", "bound", "verdict"};
  for (const auto& g : spec.report.targets) {
    std::string bound;
    if (std::isfinite(g.min)) bound += ">= " + format_value(g.min);
    if (std::isfinite(g.max)) bound += (bound.empty() ? "" : ", ") + std::string("<= ") + format_value(g.max);
    bool any = false;
    for (size_t r = 0; r < agg.rows.size(); ++r) {
      bool match = true;
      for (const auto& [k, v] : g.where) {
        const int c = agg.column(k);
        match = match && c >= 0 && agg.rows[r][c] == v;
      }
      const int ec = agg.column("eval");
      if (!g.where.count("eval") && ec >= 0 && agg.rows[r][ec] != spec.evals.front().name) match = false;
      if (!match) continue;
      any = true;
      std::string group;
      for (const auto& k : kGroupColumns) {
        const int c = agg.column(k);
        if (c >= 0 && k != "eval" && !agg.rows[r][c].empty()) group += (group.empty() ? "" : ", ") + agg.rows[r][c];
      }
      const double mean = cell_number(agg, r, g.metric), hw = cell_number(agg, r, g.metric + "_ci95");
      std::string verdict = "no value";
      if (std::isfinite(mean)) {
        const bool met = mean <= g.max && mean >= g.min;
        const bool inside = std::isfinite(hw) && mean + hw <= g.max && mean - hw >= g.min;
        verdict = !met ? "not met" : inside ? "met, interval inside" : "met";
      }
      t.rows.push_back({g.label, group, interval_cell(agg, r, g.metric), bound, verdict});
    }
    if (!any) t.rows.push_back({g.label, "", "", bound, "no run"});
  }
  sec.tables.push_back(t);
  sec.table_captions.push_back("");
  return sec;
}

void copy_some_frames(const SweepResult& res, const fs::path& out, ReportSection* frames, ReportSection* overlays) {
  // One middle frame of cam0 and of the last camera per dataset; one error plot per run.
  std::vector<std::string> done;
  const std::string first_seed = res.rows.empty() ? "" : res.rows.front().keys.at("seed");
  for (const auto& row : res.rows) {
    if (row.keys.at("seed") != first_seed) continue;  // one seed's frames show the lightings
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
    if (row.keys.at("camera_set") != first_set || row.keys.at("seed") != first_seed) continue;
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
  if (seeds < 0 || seeds > 100) return "seeds must be in [1, 100] (0 = default), got " + std::to_string(seeds);
  return "";
}

std::string BenchOptions::check() const {
  if (out.empty()) return "out must name a folder";
  if (camera_counts.empty()) return "camera_counts must not be empty";
  for (int c : camera_counts) {
    if (c < 1 || c > 10) return "camera_counts must be in [1, 10] (surround-5x2), got " + std::to_string(c);
  }
  if (repeat < 1 || repeat > 20) return "repeat must be in [1, 20], got " + std::to_string(repeat);
  return "";
}

fs::path source_dir() { return MCVO_SOURCE_DIR; }

std::pair<std::string, std::string> executable_identity(const fs::path& mcvo) {
  std::error_code ec;
  if (mcvo.empty() || fs::equivalent(mcvo, self_executable(), ec)) {
    return {build_info().id(), build_info_json().dump()};
  }
  const std::string text = capture("'" + mcvo.string() + "' version --json 2>/dev/null");
  const auto j = nlohmann::json::parse(text, nullptr, /*allow_exceptions=*/false);
  if (!j.is_object() || !j.contains("id") || !j["id"].is_string()) return {"", ""};
  return {j["id"].get<std::string>(), j.dump()};
}

std::string describe_binary(const std::string& binary_json) {
  const auto j = nlohmann::json::parse(binary_json, nullptr, /*allow_exceptions=*/false);
  if (!j.is_object() || !j.contains("id")) return "an unknown binary (it could not name itself)";
  const BuildInfo b = build_info_from_json(j);
  return "`" + b.source() + "` (" + b.build_type + ", " + b.compiler + ", baseline ISA " + b.baseline_isa +
         (b.assertions ? ", assertions on" : "") + (b.dirty ? "; built from a tree with uncommitted changes" : "") +
         ")";
}

std::string renderer_isa_summary(const SweepResult& res) {
  std::vector<std::string> seen;
  std::map<std::string, int> count;
  for (const auto& row : res.rows) {
    const fs::path rj = res.layout.work / "datasets" / row.keys.at("dataset_id") / "dataset" / "render.json";
    std::ifstream f(rj);
    if (!f) continue;
    const auto j = nlohmann::json::parse(f, nullptr, /*allow_exceptions=*/false);
    if (!j.is_object()) continue;
    const std::string s = "Embree " + j.value("embree_isa", std::string("?")) + ", shading " +
                          j.value("shading_isa", std::string("?")) + " on " + j.value("cpu", std::string("?"));
    const std::string ds = row.keys.at("dataset_id");
    if (count.count(s + "\n" + ds)) continue;
    count[s + "\n" + ds] = 1;
    if (!count.count(s)) seen.push_back(s);
    ++count[s];
  }
  std::string out;
  for (const auto& s : seen) out += (out.empty() ? "" : "; ") + s + " (" + std::to_string(count[s]) + " dataset(s))";
  return out;
}

std::string interval_cell(const Table& agg, size_t row, const std::string& m) {
  const double mean = cell_number(agg, row, m), hw = cell_number(agg, row, m + "_ci95");
  const double n = cell_number(agg, row, m + "_n");
  if (!std::isfinite(mean)) return "";
  if (!std::isfinite(n)) return format_value(mean);  // a table without interval columns
  if (n < 2 || !std::isfinite(hw)) return format_value(mean) + " (n=" + std::to_string(static_cast<int>(n)) + ")";
  return format_value(mean) + " ± " + sig(hw, 2);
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
    << " GiB RAM, " << u.sysname << " " << u.release;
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
                      "` on " + utc_now() + " with the binary " + describe_binary(res.binary_json) +
                      " (`mcvo --version`; every run.json, job.json and eval JSON records it under \"binary\"). "
                      "Sweep file: `" + spec.file + "`.");
  int reused = 0, redone = 0;
  for (const auto& o : res.outcomes) {
    reused += o.reused ? 1 : 0;
    redone += o.redone_other_binary ? 1 : 0;
  }
  std::string reuse = std::to_string(reused) + " of " + std::to_string(res.outcomes.size()) +
                      " jobs were finished by an earlier invocation of this same binary and reused";
  if (redone > 0) reuse += "; " + std::to_string(redone) + " finished by another binary were redone";
  rep.intro.push_back(std::to_string(res.outcomes.size() - runs) + " dataset(s), " + std::to_string(runs) +
                      " VO run(s), " + std::to_string(runs_ok) + " finished; this invocation took " +
                      fixed(res.wall_s, 0) + " s. " + reuse + ": every figure below comes from one binary.");
  if (const std::string isa = renderer_isa_summary(res); !isa.empty()) {
    rep.intro.push_back("Renderer SIMD paths (render.json of the datasets): " + isa +
                        ". Another CPU's Embree kernels move a few edge pixels, and the figures with them "
                        "(docs/conventions.md, \"Randomness and determinism\").");
  }
  if (!spec.report.description.empty()) {
    ReportSection what;
    what.title = "What was run";
    what.paragraphs = spec.report.description;
    rep.sections.push_back(what);
  }
  ReportSection table;
  table.title = "Results";
  table.paragraphs.push_back(
      "Each cell is the mean over the runs of its group (its seeds x trajectories; aggregate.csv, every run in "
      "summary.csv) ± the half-width of a two-sided 95 % Student-t interval for that mean, "
      "t(0.975, n-1) s / sqrt(n) with s the sample standard deviation over the n runs that have the figure; "
      "\"(n=1)\": a single run, no interval. success = fraction of frames tracked, a run that failed counts 0; "
      "t_err / r_err = KITTI-style segment errors; ATE = absolute trajectory RMSE after " +
      spec.evals.front().align +
      " alignment; drift = endpoint drift per distance travelled; RTF = real-time factor reported by `mcvo run` "
      "(mean only).");
  table.tables.push_back(report_table(spec, res.aggregate));
  table.table_captions.push_back("");
  if (const int c = res.aggregate.column("n_alignment_degenerate"); c >= 0) {
    int degenerate = 0;
    for (const auto& r : res.aggregate.rows) degenerate += r[c].empty() ? 0 : std::stoi(r[c]);
    if (degenerate > 0) {
      table.paragraphs.push_back(
          "Warning: " + std::to_string(degenerate) +
          " run(s) had positions too close to a line to fix the alignment's rotation about it; the evaluation "
          "took that rotation from elsewhere and flagged it (column `alignment` of summary.csv, column "
          "\"degenerate align.\" of the table): their rotation errors are not comparable.");
    }
  }
  rep.sections.push_back(table);
  if (auto cmp = comparison_section(spec, res.aggregate)) rep.sections.push_back(*cmp);
  if (auto tg = targets_section(spec, res.aggregate)) rep.sections.push_back(*tg);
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
  nlohmann::json sj = grid_json(spec, expand_grid(spec));
  sj["binary"] = nlohmann::json::parse(res.binary_json.empty() ? "{}" : res.binary_json, nullptr, false);
  write_file_atomic(options.out / "sweep.json", sj.dump(2) + "\n");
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
  // Several seeds (another city, other noise) so that the tables give a spread, not an anecdote.
  const int seeds = o.seeds > 0 ? o.seeds : (o.quick ? 1 : 5);
  for (int k = 1; k <= seeds; ++k) s.seeds.push_back(k);
  s.camera_sets = {CameraSet{"full", {}}, CameraSet{"stereo", {0, 1}}};
  s.report.compare_column = "camera_set";
  s.report.compare_baseline = "stereo";
  EvalSpec e;
  e.plots = true;
  s.evals = {e};
  s.overlay_every = o.quick ? 20 : 40;
  s.plot.x = "lighting";
  s.plot.group = "camera_set";
  s.plot.metrics = {"success_rate", "endpoint_drift_pct", "kitti_t_err_pct", "ate_trans_rmse_m"};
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
                       "`) rendered under three lightings with " + std::to_string(spec.seeds.size()) +
                       " seed(s) each (seed 1.." + std::to_string(spec.seeds.size()) +
                       ": another city and other noise); the VO runs on every camera of the rig and on the front "
                       "stereo pair (cameras 0, 1) of the same images, and each run is scored against the exact "
                       "ground truth.");
  ReportSection frames, overlays;
  frames.title = "Sample frames";
  frames.paragraphs.push_back("The middle frame of the first and last camera of each dataset of seed " +
                              (spec.seeds.empty() ? std::string("(scenario's)") : std::to_string(spec.seeds.front())) +
                              ", reduced.");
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
  s.vo_set = o.vo_set;
  s.camera_sets.clear();
  // One camera set per (count, repetition): "4.r1", "4.r2", ... run one after another.
  for (int c : o.camera_counts) {
    for (int rep = 1; rep <= o.repeat; ++rep) {
      CameraSet cs{std::to_string(c) + ".r" + std::to_string(rep), {}};
      for (int i = 0; i < c; ++i) cs.cameras.push_back(i);
      s.camera_sets.push_back(cs);
    }
  }
  return s;
}

Table bench_e2e_table(const std::vector<ResultRow>& rows) {
  // Rows of one camera count, in the order of the counts.
  std::vector<std::string> counts;
  std::map<std::string, std::vector<const ResultRow*>> by_count;
  for (const auto& r : rows) {
    const std::string n = r.keys.at("num_cameras");
    if (!by_count.count(n)) counts.push_back(n);
    by_count[n].push_back(&r);
  }
  auto values = [](const std::vector<const ResultRow*>& rs, const std::string& key) {
    std::vector<double> v;
    for (const ResultRow* r : rs) {
      const auto it = r->values.find(key);
      if (it != r->values.end() && std::isfinite(it->second)) v.push_back(it->second);
    }
    return v;
  };
  Table t;
  t.header = {"cameras", "runs", "realtime_factor", "realtime_factor_min", "realtime_factor_max", "vo_wall_s",
              "cost_ratio", "input_duration_s", "track_ms_mean", "peak_rss_mb", "success_rate", "ate_trans_rmse_m",
              "status"};
  double base_wall = std::nan("");
  for (const std::string& n : counts) {
    const auto& rs = by_count[n];
    const std::vector<double> rtf = values(rs, "realtime_factor"), wall = values(rs, "vo_wall_s");
    const std::vector<double> peak = values(rs, "peak_rss_mb");
    const double wall_median = median(wall);
    if (std::isnan(base_wall)) base_wall = wall_median;
    int ok = 0;
    for (const ResultRow* r : rs) ok += r->keys.at("status") == "ok";
    t.rows.push_back({n, std::to_string(rs.size()), format_value(median(rtf)),
                      format_value(rtf.empty() ? std::nan("") : *std::min_element(rtf.begin(), rtf.end())),
                      format_value(rtf.empty() ? std::nan("") : *std::max_element(rtf.begin(), rtf.end())),
                      format_value(wall_median), format_value(wall_median / base_wall),
                      format_value(median(values(rs, "input_duration_s"))),
                      format_value(median(values(rs, "track_ms_mean"))),
                      format_value(peak.empty() ? std::nan("") : *std::max_element(peak.begin(), peak.end())),
                      format_value(median(values(rs, "success_rate"))),
                      format_value(median(values(rs, "ate_trans_rmse_m"))),
                      ok == static_cast<int>(rs.size()) ? "ok" : std::to_string(rs.size() - ok) + " failed"});
  }
  return t;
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
  const Table t = bench_e2e_table(res.rows);
  fs::create_directories(o.out);
  write_file_atomic(o.out / "e2e.csv", to_csv(t));
  Report rep;
  rep.title = "End-to-end benchmark: VO real-time factor vs camera count";
  std::string overrides;
  for (const auto& s : spec.set) overrides += (overrides.empty() ? "" : " ") + s;
  rep.intro.push_back("Command: `" + (ro.command_line.empty() ? std::string("mcvo bench e2e") : ro.command_line) +
                      "` on " + utc_now() + " with the binary " + describe_binary(res.binary_json) + ".");
  if (const std::string isa = renderer_isa_summary(res); !isa.empty())
    rep.intro.push_back("Renderer SIMD paths (render.json): " + isa + ".");
  rep.intro.push_back("Machine: " + machine_description() + ". Load average (1, 5, 15 min) before: " +
                      load_before + ", after: " + load_after +
                      " (a load above the core count means other processes shared the cores and the RTF is lower "
                      "than on an idle machine).");
  std::string vo_overrides;
  for (const auto& s : spec.vo_set) vo_overrides += (vo_overrides.empty() ? "" : " ") + s;
  rep.intro.push_back("One dataset is rendered from `" + fs::path(spec.scenario).filename().string() + "` with `" +
                      overrides + "`; `mcvo run` (" +
                      (vo_overrides.empty() ? std::string("default VO options") : "`--set " + vo_overrides + "`") +
                      ") then processes the first N cameras of it " + std::to_string(o.repeat) +
                      " time(s), one run at a time with nothing else started by the benchmark. RTF is the median of "
                      "the runs' real-time factors (`mcvo run`'s run.json; min and max beside it); cost is the median "
                      "VO wall time relative to the first camera count's; peak memory is the largest of the runs' "
                      "maximum resident sets (getrusage); track ms is the median of the runs' mean frames.csv "
                      "track_ms; success and ATE are medians.");
  ReportSection sec;
  sec.title = "Results";
  sec.tables.push_back(select_columns(t, t.header,
                                      {"cameras", "runs", "RTF", "RTF min", "RTF max", "VO wall s", "cost", "input s",
                                       "track ms", "peak MB", "success", "ATE m", "status"}));
  sec.table_captions.push_back("");
  rep.sections.push_back(sec);
  write_report(rep, o.out);
  if (ro.progress) *ro.progress << "bench e2e: results in " << o.out.string() << std::endl;
  return res.failed_jobs;
}

}  // namespace mcvo::runner
