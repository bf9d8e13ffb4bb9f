#include "experiments/runner/summary.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <optional>
#include <sstream>

#include <nlohmann/json.hpp>
#include <yaml-cpp/yaml.h>

#include "core/build_info_json.hpp"
#include "core/error.hpp"
#include "experiments/runner/stats.hpp"

namespace fs = std::filesystem;

namespace mcvo::runner {

const std::vector<std::string> kKeyColumns = {"run_id", "dataset_id", "scenario", "lighting", "trajectory",
                                              "seed", "camera_set", "num_cameras", "eval", "status",
                                              "alignment", "binary"};
const std::vector<std::string> kMetricColumns = {
    "ate_trans_rmse_m", "ate_rot_rmse_deg", "rpe_trans_rmse_m", "rpe_rot_rmse_deg", "kitti_t_err_pct",
    "kitti_r_err_deg_per_m", "endpoint_drift_pct", "matched", "success_rate", "resets",
    "realtime_factor", "vo_wall_s", "input_duration_s", "track_ms_mean", "peak_rss_mb"};
const std::vector<std::string> kGroupColumns = {"scenario", "lighting", "camera_set", "num_cameras", "eval"};
const std::vector<std::string> kIntervalColumns = {"success_rate", "kitti_t_err_pct", "kitti_r_err_deg_per_m",
                                                   "ate_trans_rmse_m", "endpoint_drift_pct"};

namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::string csv_cell(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string out = "\"";
  for (char c : s) out += (c == '"') ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

std::vector<std::string> split_csv_line(const std::string& line) {
  std::vector<std::string> cells;
  std::string cur;
  bool quoted = false;
  for (size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quoted) {
      if (c == '"' && i + 1 < line.size() && line[i + 1] == '"') {
        cur += '"';
        ++i;
      } else if (c == '"') {
        quoted = false;
      } else {
        cur += c;
      }
    } else if (c == '"') {
      quoted = true;
    } else if (c == ',') {
      cells.push_back(cur);
      cur.clear();
    } else if (c != '\r') {
      cur += c;
    }
  }
  cells.push_back(cur);
  return cells;
}

double json_number(const nlohmann::json& j, const std::string& key) {
  if (!j.contains(key) || !j[key].is_number()) return kNaN;
  return j[key].get<double>();
}

std::optional<nlohmann::json> read_json(const fs::path& p) {
  std::ifstream f(p);
  if (!f) return std::nullopt;
  try {
    return nlohmann::json::parse(f);
  } catch (const std::exception&) {
    return std::nullopt;
  }
}

// "degenerate" (with where the harness took the free rotation from, "degenerate:<source>") when
// the evaluation says its alignment was not determined by the positions alone (near-collinear
// paths), else "". Reads "alignment": {"degenerate", "roll_source"} or the flat "align_degenerate".
std::string alignment_flag(const nlohmann::json& j) {
  auto truthy = [](const nlohmann::json& v) { return v.is_boolean() && v.get<bool>(); };
  const nlohmann::json a = j.contains("alignment") && j["alignment"].is_object() ? j["alignment"] : nlohmann::json();
  const bool degenerate = (j.contains("align_degenerate") && truthy(j["align_degenerate"])) ||
                          (a.is_object() && a.contains("degenerate") && truthy(a["degenerate"]));
  if (!degenerate) return "";
  std::string source;
  if (a.is_object() && a.contains("roll_source") && a["roll_source"].is_string()) source = a["roll_source"];
  else if (j.contains("align_roll_source") && j["align_roll_source"].is_string()) source = j["align_roll_source"];
  return source.empty() ? "degenerate" : "degenerate:" + source;
}

int count_cameras(const fs::path& dataset) {
  int n = 0;
  while (fs::is_directory(dataset / "mav0" / ("cam" + std::to_string(n)))) ++n;
  return n;
}

// Lighting / trajectory preset from the scenario the renderer copied into the dataset.
std::string scenario_value(const fs::path& dataset, const std::string& a, const std::string& b = "") {
  try {
    const YAML::Node n = YAML::LoadFile((dataset / "scenario.yaml").string());
    YAML::Node v = n[a];
    if (!b.empty() && v && v.IsMap()) v = v[b];
    if (v && v.IsScalar()) return v.as<std::string>();
  } catch (const std::exception&) {
  }
  return "";
}
}  // namespace

int Table::column(const std::string& name) const {
  for (size_t i = 0; i < header.size(); ++i) {
    if (header[i] == name) return static_cast<int>(i);
  }
  return -1;
}

std::string to_csv(const Table& t) {
  std::ostringstream s;
  for (size_t i = 0; i < t.header.size(); ++i) s << (i ? "," : "") << csv_cell(t.header[i]);
  s << "\n";
  for (const auto& r : t.rows) {
    for (size_t i = 0; i < r.size(); ++i) s << (i ? "," : "") << csv_cell(r[i]);
    s << "\n";
  }
  return s.str();
}

Table read_csv(const fs::path& path) {
  std::ifstream f(path);
  if (!f) throw InputError(path.string(), 0, "", "a readable CSV file");
  Table t;
  std::string line;
  int line_no = 0;
  while (std::getline(f, line)) {
    ++line_no;
    if (line.empty() || line == "\r") continue;
    auto cells = split_csv_line(line);
    if (t.header.empty()) {
      t.header = cells;
      continue;
    }
    if (cells.size() != t.header.size()) {
      throw InputError(path.string(), line_no, "",
                       std::to_string(t.header.size()) + " columns, got " + std::to_string(cells.size()));
    }
    t.rows.push_back(std::move(cells));
  }
  if (t.header.empty()) throw InputError(path.string(), 0, "", "a CSV header line");
  return t;
}

std::string format_value(double v) {
  if (!std::isfinite(v)) return std::isnan(v) ? "" : (v > 0 ? "inf" : "-inf");
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.4g", v);
  return buf;
}

double column_mean(const Table& t, const std::string& column) {
  const int c = t.column(column);
  if (c < 0) return kNaN;
  double sum = 0;
  int n = 0;
  for (const auto& r : t.rows) {
    try {
      size_t used = 0;
      const double v = std::stod(r[c], &used);
      if (used == r[c].size() && std::isfinite(v)) {
        sum += v;
        ++n;
      }
    } catch (const std::exception&) {
    }
  }
  return n ? sum / n : kNaN;
}

bool ResultRow::ok() const {
  const auto it = keys.find("status");
  return it != keys.end() && it->second == "ok";
}

ResultRow read_run(const fs::path& run_dir, const std::string& eval_name) {
  ResultRow row;
  for (const auto& k : kKeyColumns) row.keys[k] = "";
  for (const auto& m : kMetricColumns) row.values[m] = kNaN;
  row.keys["eval"] = eval_name;
  const auto rec = read_job_record(run_dir);
  if (!rec) {
    row.keys["status"] = "missing";
    return row;
  }
  row.keys["status"] = rec->status == "ok" ? "ok" : "failed:" + rec->failed_command;
  // The source the job's binary was built from (job.json "binary"; core/build_info.hpp).
  if (!rec->binary_json.empty()) {
    const auto b = nlohmann::json::parse(rec->binary_json, nullptr, /*allow_exceptions=*/false);
    const BuildInfo info = build_info_from_json(b);
    row.keys["binary"] = info.commit.empty() ? "unknown" : info.source();
  } else {
    row.keys["binary"] = "unknown";
  }
  for (const auto& s : rec->steps) {
    if (s.name == "run") row.values["peak_rss_mb"] = s.peak_rss_mb;
  }
  if (const auto j = read_json(run_dir / ("eval_" + eval_name + ".json"))) {
    for (const auto& k : {"ate_trans_rmse_m", "ate_rot_rmse_deg", "rpe_trans_rmse_m", "rpe_rot_rmse_deg",
                          "kitti_t_err_pct", "kitti_r_err_deg_per_m", "endpoint_drift_pct", "matched",
                          "success_rate", "resets"}) {
      row.values[k] = json_number(*j, k);
    }
    row.keys["alignment"] = alignment_flag(*j);
  } else if (row.ok()) {
    row.keys["status"] = "failed:no-eval-json";
  }
  if (const auto j = read_json(run_dir / "vo" / "run.json")) {
    row.values["realtime_factor"] = json_number(*j, "realtime_factor");
    row.values["vo_wall_s"] = json_number(*j, "wall_s");
    row.values["input_duration_s"] = json_number(*j, "input_duration_s");
  }
  if (fs::exists(run_dir / "vo" / "frames.csv")) {
    try {
      row.values["track_ms_mean"] = column_mean(read_csv(run_dir / "vo" / "frames.csv"), "track_ms");
    } catch (const std::exception&) {
    }
  }
  return row;
}

std::vector<ResultRow> collect_rows(const SweepSpec& spec, const SweepGrid& grid, const SweepLayout& layout) {
  std::vector<ResultRow> rows;
  for (const auto& r : grid.runs) {
    const auto& d = grid.datasets[r.dataset];
    const fs::path dataset = layout.dataset_dir(d);
    std::string lighting = d.lighting.empty() ? scenario_value(dataset, "lighting") : d.lighting;
    std::string trajectory = d.trajectory.empty() ? scenario_value(dataset, "trajectory", "preset") : d.trajectory;
    const int ncam = r.cameras.cameras.empty() ? count_cameras(dataset) : static_cast<int>(r.cameras.cameras.size());
    for (const auto& e : spec.evals) {
      ResultRow row = read_run(layout.run_job(r), e.name);
      if (row.keys["status"] == "missing") {
        const auto drec = read_job_record(layout.dataset_job(d));
        if (drec && drec->status != "ok") row.keys["status"] = "blocked";
      }
      row.keys["run_id"] = r.id;
      row.keys["dataset_id"] = d.id;
      row.keys["scenario"] = d.variant;
      row.keys["lighting"] = lighting;
      row.keys["trajectory"] = trajectory;
      row.keys["seed"] = d.seed;
      row.keys["camera_set"] = r.cameras.name;
      row.keys["num_cameras"] = ncam > 0 ? std::to_string(ncam) : "";
      rows.push_back(row);
    }
  }
  return rows;
}

Table rows_table(const std::vector<ResultRow>& rows) {
  Table t;
  t.header = kKeyColumns;
  t.header.insert(t.header.end(), kMetricColumns.begin(), kMetricColumns.end());
  for (const auto& r : rows) {
    std::vector<std::string> cells;
    for (const auto& k : kKeyColumns) cells.push_back(r.keys.at(k));
    for (const auto& m : kMetricColumns) cells.push_back(format_value(r.values.at(m)));
    t.rows.push_back(cells);
  }
  return t;
}

Table aggregate(const std::vector<ResultRow>& rows) {
  const std::vector<std::string> medians = {"endpoint_drift_pct", "kitti_t_err_pct", "ate_trans_rmse_m"};
  Table t;
  t.header = kGroupColumns;
  t.header.push_back("n_runs");
  t.header.push_back("n_failed");
  t.header.push_back("n_seeds");
  t.header.insert(t.header.end(), kMetricColumns.begin(), kMetricColumns.end());
  for (const auto& m : kIntervalColumns) {
    t.header.push_back(m + "_ci95");
    t.header.push_back(m + "_n");
  }
  for (const auto& m : medians) t.header.push_back(m + "_median");
  t.header.push_back("n_alignment_degenerate");
  t.header.push_back("binary");

  std::vector<std::vector<std::string>> order;
  std::map<std::vector<std::string>, std::vector<const ResultRow*>> groups;
  for (const auto& r : rows) {
    std::vector<std::string> key;
    for (const auto& k : kGroupColumns) key.push_back(r.keys.at(k));
    if (!groups.count(key)) order.push_back(key);
    groups[key].push_back(&r);
  }
  for (const auto& key : order) {
    const auto& members = groups[key];
    std::vector<std::string> cells = key;
    int failed = 0;
    for (const auto* r : members) failed += r->ok() ? 0 : 1;
    cells.push_back(std::to_string(members.size()));
    cells.push_back(std::to_string(failed));
    std::vector<std::string> seeds;
    for (const auto* r : members) {
      if (std::find(seeds.begin(), seeds.end(), r->keys.at("seed")) == seeds.end()) seeds.push_back(r->keys.at("seed"));
    }
    cells.push_back(std::to_string(seeds.size()));
    auto values_of = [&](const std::string& m) {
      std::vector<double> v;
      for (const auto* r : members) v.push_back(m == "success_rate" && !r->ok() ? 0.0 : r->values.at(m));
      return v;
    };
    for (const auto& m : kMetricColumns) cells.push_back(format_value(mean_interval_95(values_of(m)).mean));
    for (const auto& m : kIntervalColumns) {
      const MeanInterval mi = mean_interval_95(values_of(m));
      cells.push_back(format_value(mi.half_width));
      cells.push_back(std::to_string(mi.n));
    }
    for (const auto& m : medians) {
      std::vector<double> v;
      for (const auto* r : members) {
        if (std::isfinite(r->values.at(m))) v.push_back(r->values.at(m));
      }
      cells.push_back(format_value(median(v)));
    }
    int degenerate = 0;
    std::string binary;
    for (const auto* r : members) {
      degenerate += r->keys.at("alignment").rfind("degenerate", 0) == 0 ? 1 : 0;
      const std::string& b = r->keys.at("binary");
      if (b.empty()) continue;
      binary = binary.empty() || binary == b ? b : "mixed";
    }
    cells.push_back(std::to_string(degenerate));
    cells.push_back(binary);
    t.rows.push_back(cells);
  }
  return t;
}

}  // namespace mcvo::runner
