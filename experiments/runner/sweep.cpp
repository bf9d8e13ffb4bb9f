#include "experiments/runner/sweep.hpp"

#include <algorithm>
#include <cmath>
#include <set>
#include <sstream>

#include "core/config.hpp"
#include "core/error.hpp"

namespace fs = std::filesystem;

namespace mcvo::runner {
namespace {

// The metrics the aggregate gives an interval for (summary.cpp kIntervalColumns): only those can
// be compared with their spread.
const std::vector<std::string> kIntervalColumnNames = {"success_rate", "kitti_t_err_pct", "kitti_r_err_deg_per_m",
                                                       "ate_trans_rmse_m", "endpoint_drift_pct"};

bool safe_name(const std::string& s) {
  return !s.empty() && s.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789_.-") ==
                           std::string::npos && s != "." && s != "..";
}

std::string resolve(const fs::path& base_dir, const std::string& p) {
  if (p.empty()) return p;
  const fs::path path(p);
  return (path.is_absolute() ? path : (base_dir / path)).lexically_normal().string();
}

int node_line(const YAML::Node& n) { return n.Mark().line >= 0 ? n.Mark().line + 1 : 0; }

std::string list_text(const std::vector<std::string>& values) {
  std::string t = "[";
  for (size_t i = 0; i < values.size(); ++i) {
    if (i) t += ", ";
    t += values[i];
  }
  return t + "]";
}

// lines (if given) receives the line of the list and of each entry under "<path>" and "<path>[i]".
// defaults: the value kept when the key is absent (for the key docs).
std::vector<std::string> read_strings(ConfigReader& r, const std::string& key, const std::string& meaning,
                                      std::map<std::string, int>* lines = nullptr,
                                      const std::vector<std::string>& defaults = {}) {
  std::vector<std::string> out;
  r.document(key, "list of string", list_text(defaults), "", meaning);
  const YAML::Node n = r.raw(key);  // marks the key used even when it is empty
  if (!n.IsDefined() || n.IsNull()) return out;
  if (!n.IsSequence()) r.fail(key, "a list of " + meaning);
  if (lines) (*lines)[r.path(key)] = r.line_of(key);
  for (const auto& e : n) {
    if (!e.IsScalar()) r.fail(key, "a list of " + meaning + " (scalars)");
    if (lines) (*lines)[r.path(key) + "[" + std::to_string(out.size()) + "]"] = node_line(e);
    out.push_back(e.as<std::string>());
  }
  return out;
}

void refuse_repeats(const ConfigReader& r, const std::string& key, const std::vector<std::string>& values,
                    const std::map<std::string, int>& lines) {
  for (size_t i = 0; i < values.size(); ++i)
    for (size_t j = 0; j < i; ++j)
      if (values[i] == values[j]) {
        const std::string k = key + "[" + std::to_string(i) + "]";
        const auto it = lines.find(k);
        throw InputError(r.file(), it == lines.end() ? 0 : it->second, k,
                         "distinct values; '" + values[i] + "' is given twice");
      }
}

// Override lists ("key.path=value") are checked for their form here, where the line is known.
std::vector<std::string> read_assignments(ConfigReader& r, const std::string& key, const std::string& meaning,
                                          std::map<std::string, int>* lines) {
  std::vector<std::string> out = read_strings(r, key, meaning, lines);
  for (size_t i = 0; i < out.size(); ++i) {
    const size_t eq = out[i].find('=');
    if (eq == std::string::npos || eq == 0) {
      const std::string k = r.path(key) + "[" + std::to_string(i) + "]";
      throw InputError(r.file(), (*lines)[k], k, "an override key.path=value, got '" + out[i] + "'");
    }
  }
  return out;
}

CameraSet first_n(int n) {
  CameraSet c;
  c.name = std::to_string(n);
  for (int i = 0; i < n; ++i) c.cameras.push_back(i);
  return c;
}

// One {name, cameras} entry of `cameras`.
CameraSet read_camera_set_map(ConfigReader& c) {
  CameraSet set;
  set.name = "";
  c.read("name", set.name, "name of the camera set (used in run ids and tables)");
  c.document("cameras", "list of int or \"all\"", "", "distinct indices in [0, 15]", "the cameras of this set");
  if (c.documenting() && !c.node().IsMap()) return set;  // key docs only
  if (!safe_name(set.name)) c.fail("name", "a name of letters, digits, '_', '-', '.'");
  const YAML::Node cams = c.raw("cameras");
  if (cams.IsScalar() && cams.as<std::string>() == "all") {
    // every camera
  } else if (cams.IsSequence() && cams.size() > 0) {
    std::set<int> seen;
    for (const auto& ci : cams) {
      int idx = -1;
      try {
        idx = ci.as<int>();
      } catch (const std::exception&) {
        idx = -1;
      }
      if (idx < 0 || idx > 15 || !seen.insert(idx).second) {
        c.fail("cameras", "distinct camera indices in [0, 15] or \"all\"");
      }
      set.cameras.push_back(idx);
    }
  } else {
    c.fail("cameras", "a non-empty list of camera indices or \"all\"");
  }
  c.finish();
  return set;
}

std::vector<CameraSet> read_camera_sets(ConfigReader& r, const std::string& file, std::map<std::string, int>& lines) {
  std::vector<CameraSet> out;
  const YAML::Node n = r.raw("cameras");
  if (!n.IsSequence() || n.size() == 0) {
    r.fail("cameras", "a non-empty list of camera counts (first N cameras), \"all\", or {name, cameras: [i, ...]}");
  }
  for (size_t i = 0; i < n.size(); ++i) {
    const YAML::Node e = n[i];
    const std::string where = "cameras[" + std::to_string(i) + "]";
    lines[where] = node_line(e);
    if (e.IsScalar()) {
      const std::string s = e.as<std::string>();
      if (s == "all") {
        out.push_back(CameraSet{"all", {}});
        continue;
      }
      int count = 0;
      try {
        size_t used = 0;
        count = std::stoi(s, &used);
        if (used != s.size()) count = 0;
      } catch (const std::exception&) {
        count = 0;
      }
      if (count < 1 || count > 16) {
        throw InputError(file, e.Mark().line + 1, where, "a camera count in [1, 16] or \"all\", got '" + s + "'");
      }
      out.push_back(first_n(count));
    } else if (e.IsMap()) {
      ConfigReader c(e, file, where);
      const CameraSet set = read_camera_set_map(c);
      out.push_back(set);
    } else {
      throw InputError(file, e.Mark().line + 1, where, "a camera count, \"all\" or {name, cameras}");
    }
  }
  std::set<std::string> names;
  for (const auto& c : out) {
    if (!names.insert(c.name).second) r.fail("cameras", "camera sets with distinct names ('" + c.name + "' twice)");
  }
  return out;
}

}  // namespace

std::string EvalSpec::check() const {
  if (!safe_name(name)) return "evals.name must be letters, digits, '_', '-', '.', got '" + name + "'";
  if (align != "se3" && align != "sim3" && align != "first" && align != "none") {
    return "evals.align must be one of se3|sim3|first|none, got '" + align + "'";
  }
  if (assoc != "nearest" && assoc != "interp") return "evals.assoc must be nearest|interp, got '" + assoc + "'";
  return "";
}

std::string SweepSpec::check() const {
  if (!safe_name(name)) return "name must be letters, digits, '_', '-', '.', got '" + name + "'";
  if (scenario.empty()) return "scenario must name a scenario file";
  if (scenarios.empty()) return "scenarios must not be empty";
  std::set<std::string> seen;
  for (const auto& v : scenarios) {
    if (!safe_name(v.name)) return "scenarios.name must be letters, digits, '_', '-', '.', got '" + v.name + "'";
    if (!seen.insert(v.name).second) return "scenarios.name '" + v.name + "' appears twice";
  }
  for (const auto& l : lightings) {
    if (l != "day" && l != "nir" && l != "unlit") return "lighting values must be day|nir|unlit, got '" + l + "'";
  }
  for (const auto& t : trajectories) {
    if (!safe_name(t)) return "trajectory values must be preset names, got '" + t + "'";
  }
  if (camera_sets.empty()) return "cameras must not be empty";
  if (evals.empty()) return "evals must not be empty";
  seen.clear();
  for (const auto& e : evals) {
    if (auto err = e.check(); !err.empty()) return err;
    if (!seen.insert(e.name).second) return "evals.name '" + e.name + "' appears twice";
  }
  if (overlay_every < 0) return "vo.overlay_every must be >= 0";
  if (plot.x.empty() || plot.group.empty()) return "plot.x and plot.group must name aggregate columns";
  return "";
}

namespace {

ScenarioVariant read_variant(ConfigReader& v, const fs::path& base, SweepSpec& s) {
  ScenarioVariant sv;
  sv.name = "";
  v.read("name", sv.name, "name of the scenario variant");
  v.read("file", sv.file, "scenario file of this variant, relative to the sweep file ('' = scenario)");
  s.lines[v.path("file")] = v.line_of("file");
  sv.file = resolve(base, sv.file);
  sv.set = read_assignments(v, "set", "key=value overrides of this variant", &s.lines);
  if (v.documenting() && !v.node().IsMap()) return sv;  // key docs only
  if (!safe_name(sv.name)) v.fail("name", "a name of letters, digits, '_', '-', '.'");
  v.finish();
  return sv;
}

EvalSpec read_eval(ConfigReader& e, const YAML::Node& node, SweepSpec& s) {
  EvalSpec ev;
  e.read("name", ev.name, "name of the evaluation (file suffix)");
  e.read("gt", ev.gt, "reference inside the dataset ('' = its ground truth, e.g. mocap.tum)");
  s.lines[e.path("gt")] = e.line_of("gt") > 0 ? e.line_of("gt") : node_line(node);
  e.read("align", ev.align, "alignment", {"se3", "sim3", "first", "none"});
  e.read("assoc", ev.assoc, "timestamp association", {"nearest", "interp"});
  e.read("plots", ev.plots, "write error plots for every run");
  e.finish();
  return ev;
}

ReportTarget read_target(ConfigReader& t) {
  ReportTarget g;
  t.read("label", g.label, "the goal in words, e.g. 'day, 4 cameras: t_err <= 1 %'");
  t.read("metric", g.metric, "the aggregate metric the goal bounds", kIntervalColumnNames);
  t.read("max", g.max, "met when the mean is at most this (default: no upper bound)");
  t.read("min", g.min, "met when the mean is at least this (default: no lower bound)");
  t.document("where", "map", "{}", "keys among scenario, lighting, camera_set, num_cameras, eval",
             "the aggregate rows the goal is about (every row if empty)");
  if (t.documenting() && !t.node().IsMap()) return g;  // key docs only
  const YAML::Node w = t.raw("where");
  if (w.IsDefined() && !w.IsNull()) {
    if (!w.IsMap()) t.fail("where", "a map of group column -> value");
    for (const auto& kv : w) {
      const std::string k = kv.first.as<std::string>();
      if (k != "scenario" && k != "lighting" && k != "camera_set" && k != "num_cameras" && k != "eval")
        t.fail("where", "keys among scenario, lighting, camera_set, num_cameras, eval; got '" + k + "'");
      if (!kv.second.IsScalar()) t.fail("where", "a scalar value for '" + k + "'");
      g.where[k] = kv.second.as<std::string>();
    }
  }
  if (g.metric.empty()) t.fail("metric", "the metric the goal bounds");
  if (!std::isfinite(g.max) && !std::isfinite(g.min)) t.fail("max", "a bound: max, min or both");
  if (g.label.empty()) t.fail("label", "the goal in words");
  t.finish();
  return g;
}

// The whole sweep file; with docs, every key is also recorded (the lists of maps through one
// empty entry each), for `sweep_key_docs()`.
SweepSpec read_sweep(YAML::Node root, const std::string& path, std::vector<KeyDoc>* docs) {
  const fs::path base = fs::absolute(fs::path(path)).parent_path();
  ConfigReader r(root, path, "", docs);
  SweepSpec s;
  s.file = path;
  s.name = fs::path(path).stem().string();
  r.read("name", s.name, "name of the sweep (titles, default work folder; default: the file's stem)");
  r.read("scenario", s.scenario, "base scenario file, relative to this file (required)");
  s.lines["scenario"] = r.line_of("scenario");
  s.scenario = resolve(base, s.scenario);
  s.set = read_assignments(r, "set", "key=value scenario overrides applied to every dataset", &s.lines);
  r.document("scenarios", "list of maps", "[{name: base}]", "",
             "scenario variants (keys below), each a dataset axis value");
  if (docs) {
    ConfigReader v(YAML::Node(), path, "scenarios[i]", docs);
    read_variant(v, base, s);
  }
  if (r.has("scenarios")) {
    const YAML::Node vs = r.raw("scenarios");
    if (!vs.IsSequence() || vs.size() == 0) r.fail("scenarios", "a non-empty list of {name, file, set}");
    s.scenarios.clear();
    for (size_t i = 0; i < vs.size(); ++i) {
      const std::string where = "scenarios[" + std::to_string(i) + "]";
      ConfigReader v(vs[i], path, where);
      s.lines[where] = node_line(vs[i]);
      s.scenarios.push_back(read_variant(v, base, s));
    }
  }
  s.lightings = read_strings(r, "lighting", "lightings (day|nir|unlit): a grid axis (empty = the scenario's)", &s.lines);
  s.trajectories = read_strings(r, "trajectory", "trajectory presets: a grid axis (empty = the scenario's)", &s.lines);
  // A repeated axis value would make two datasets with one id.
  refuse_repeats(r, "lighting", s.lightings, s.lines);
  refuse_repeats(r, "trajectory", s.trajectories, s.lines);
  const std::vector<std::string> seed_texts =
      read_strings(r, "seed", "seeds (non-negative integers): a grid axis (empty = the scenario's)", &s.lines);
  refuse_repeats(r, "seed", seed_texts, s.lines);
  for (const auto& seed : seed_texts) {
    try {
      size_t used = 0;
      const long long v = std::stoll(seed, &used);
      if (used != seed.size() || v < 0) throw std::invalid_argument(seed);
      s.seeds.push_back(v);
    } catch (const std::exception&) {
      r.fail("seed", "a list of non-negative integers, got '" + seed + "'");
    }
  }
  r.document("cameras", "list", "[all]", "counts in [1, 16], all, or maps",
             "camera sets: a count N (the first N cameras), `all`, or {name, cameras} (keys below)");
  if (docs) {
    ConfigReader c(YAML::Node(), path, "cameras[i]", docs);
    read_camera_set_map(c);
  }
  if (r.has("cameras")) s.camera_sets = read_camera_sets(r, path, s.lines);
  {
    ConfigReader vo = r.child("vo", "options passed to `mcvo run`");
    vo.read("config", s.vo_config, "vo.yaml for --config, relative to this file ('' = defaults)");
    s.lines["vo.config"] = vo.line_of("config");
    s.vo_config = resolve(base, s.vo_config);
    s.vo_set = read_assignments(vo, "set", "key=value overrides for the VO", &s.lines);
    vo.read("overlay_every", s.overlay_every, "write point overlays every N-th frame (0 = none)", 0, 1000000);
    vo.finish();
  }
  r.document("evals", "list of maps", "[{name: gt}]", "", "evaluations of every run (keys below; one by default)");
  if (docs) {
    ConfigReader e(YAML::Node(), path, "evals[i]", docs);
    read_eval(e, YAML::Node(), s);
  }
  if (r.has("evals")) {
    const YAML::Node es = r.raw("evals");
    if (!es.IsSequence() || es.size() == 0) r.fail("evals", "a non-empty list of {name, gt, align, assoc, plots}");
    s.evals.clear();
    for (size_t i = 0; i < es.size(); ++i) {
      const std::string where = "evals[" + std::to_string(i) + "]";
      ConfigReader e(es[i], path, where);
      s.lines[where] = node_line(es[i]);
      s.evals.push_back(read_eval(e, es[i], s));
    }
  }
  {
    ConfigReader p = r.child("plot", "summary plots");
    p.read("x", s.plot.x, "aggregate column on the x axis");
    p.read("group", s.plot.group, "aggregate column giving one line per value");
    if (p.has("metrics") || p.documenting())
      s.plot.metrics = read_strings(p, "metrics", "aggregate columns to plot", nullptr, s.plot.metrics);
    p.finish();
  }
  {
    ConfigReader rp = r.child("report", "text of the generated README beyond its tables");
    s.report.description = read_strings(rp, "description", "paragraphs describing what was run (no figures)");
    ConfigReader c = rp.child("compare", "one group column's values against a baseline value");
    c.read("column", s.report.compare_column, "aggregate column to compare along (e.g. camera_set; '' = none)",
           {"", "camera_set", "num_cameras", "lighting", "scenario"});
    c.read("baseline", s.report.compare_baseline, "the column's value the others are compared with");
    if (c.has("metrics") || c.documenting())
      s.report.compare_metrics = read_strings(c, "metrics", "metrics to compare", nullptr, s.report.compare_metrics);
    if (!s.report.compare_column.empty() && s.report.compare_baseline.empty())
      c.fail("baseline", "the baseline value of report.compare.column");
    for (const auto& m : s.report.compare_metrics) {
      if (std::find(kIntervalColumnNames.begin(), kIntervalColumnNames.end(), m) == kIntervalColumnNames.end())
        c.fail("metrics", "metrics among success_rate, kitti_t_err_pct, kitti_r_err_deg_per_m, ate_trans_rmse_m, "
                          "endpoint_drift_pct; got '" + m + "'");
    }
    c.finish();
    rp.document("targets", "list of maps", "[]", "", "goals the README checks the results against (keys below)");
    if (docs) {
      ConfigReader t(YAML::Node(), path, "report.targets[i]", docs);
      read_target(t);
    }
    if (rp.has("targets")) {
      const YAML::Node ts = rp.raw("targets");
      if (!ts.IsSequence()) rp.fail("targets", "a list of {label, where, metric, max, min}");
      for (size_t i = 0; i < ts.size(); ++i) {
        ConfigReader t(ts[i], path, "report.targets[" + std::to_string(i) + "]");
        s.report.targets.push_back(read_target(t));
      }
    }
    rp.finish();
  }
  r.finish();
  return s;
}

}  // namespace

SweepSpec load_sweep(const std::string& path, const std::vector<std::string>& overrides) {
  YAML::Node root = load_yaml_file(path);
  if (!overrides.empty()) apply_overrides(root, overrides);
  SweepSpec s = read_sweep(root, path, nullptr);
  if (const auto err = s.check(); !err.empty()) throw InputError(path, 0, "", err);
  return s;
}

std::vector<KeyDoc> sweep_key_docs() {
  std::vector<KeyDoc> docs;
  read_sweep(YAML::Node(), "sweep.yaml", &docs);
  return docs;
}

namespace {

int line_of(const SweepSpec& spec, const std::string& key) {
  const auto it = spec.lines.find(key);
  return it == spec.lines.end() ? 0 : it->second;
}

[[noreturn]] void fail_at(const SweepSpec& spec, const std::string& key, const std::string& expected) {
  // Fall back to the list holding an entry ("set[2]" -> "set") when only that has a line.
  std::string k = key;
  int line = line_of(spec, k);
  for (size_t br = k.rfind('['); line == 0 && br != std::string::npos; br = k.rfind('[')) {
    k = k.substr(0, br);
    line = line_of(spec, k);
  }
  throw InputError(spec.file, line, key, expected);
}

// The entry of an override list that an error from loading the scenario points at: the
// assignment itself (a malformed one) or the one whose key path the error names.
std::string blamed_entry(const std::vector<std::string>& set, const std::string& list_key, const InputError& e) {
  for (size_t i = set.size(); i-- > 0;) {
    const std::string k = set[i].substr(0, set[i].find('='));
    const std::string& ek = e.key();
    const bool same = set[i] == ek || k == ek;
    const bool nested = ek.rfind(k + ".", 0) == 0 || ek.rfind(k + "[", 0) == 0 || k.rfind(ek + ".", 0) == 0;
    if (same || nested) return list_key + "[" + std::to_string(i) + "]";
  }
  return list_key;
}

void probe_or_blame(const SweepSpec& spec, const ScenarioProbe& probe, const std::string& file,
                    const std::vector<std::string>& set, const std::function<std::string(const InputError&)>& key_of,
                    ScenarioFacts* facts = nullptr) {
  try {
    const ScenarioFacts f = probe(file, set);
    if (facts) *facts = f;
  } catch (const InputError& e) {
    fail_at(spec, key_of(e), std::string("the scenario does not load: ") + e.what());
  }
}

// Files a rendered dataset holds that an evaluation may use as its reference.
bool dataset_has(const std::string& rel, const ScenarioFacts& facts) {
  if (rel == "mocap.tum") return facts.mocap;
  return rel == "groundtruth.tum" || rel == "mav0/state_groundtruth_estimate0/data.csv";
}

}  // namespace

void validate_sweep(const SweepSpec& spec, const ScenarioProbe& probe) {
  if (const auto err = spec.check(); !err.empty()) throw InputError(spec.file, 0, "", err);
  if (!spec.vo_config.empty() && !fs::is_regular_file(spec.vo_config))
    fail_at(spec, "vo.config", "an existing VO config file; not found: " + spec.vo_config);
  const SweepGrid grid = expand_grid(spec);
  for (size_t vi = 0; vi < spec.scenarios.size(); ++vi) {
    const ScenarioVariant& v = spec.scenarios[vi];
    const std::string where = "scenarios[" + std::to_string(vi) + "]";
    const std::string file = v.file.empty() ? spec.scenario : v.file;
    const std::string file_key = v.file.empty() ? "scenario" : where + ".file";
    if (!fs::is_regular_file(file)) fail_at(spec, file_key, "an existing scenario file; not found: " + file);
    // Layer by layer, so that the first layer that fails is the one named.
    probe_or_blame(spec, probe, file, {}, [&](const InputError&) { return file_key; });
    probe_or_blame(spec, probe, file, spec.set, [&](const InputError& e) { return blamed_entry(spec.set, "set", e); });
    std::vector<std::string> both = spec.set;
    both.insert(both.end(), v.set.begin(), v.set.end());
    probe_or_blame(spec, probe, file, both,
                   [&](const InputError& e) { return blamed_entry(v.set, where + ".set", e); });
    for (const DatasetPoint& d : grid.datasets) {
      if (d.variant != v.name) continue;
      ScenarioFacts facts;
      probe_or_blame(spec, probe, d.scenario_file, d.set, [&](const InputError& e) {
        // Only the grid axes are new in this layer.
        if (!d.trajectory.empty() && e.key().rfind("trajectory", 0) == 0) return std::string("trajectory");
        if (!d.lighting.empty() && e.key() == "lighting") return std::string("lighting");
        return std::string(!d.seed.empty() ? "seed" : !d.trajectory.empty() ? "trajectory" : "lighting");
      }, &facts);
      for (size_t ci = 0; ci < spec.camera_sets.size(); ++ci) {
        const CameraSet& c = spec.camera_sets[ci];
        const bool count = !c.cameras.empty() && c.name == std::to_string(c.cameras.size());
        for (const int idx : c.cameras)
          if (idx >= facts.cameras)
            fail_at(spec, "cameras[" + std::to_string(ci) + "]",
                    (count ? "at most " + std::to_string(facts.cameras) + " cameras, got " + c.name
                           : "camera indices below " + std::to_string(facts.cameras) + ", got " + std::to_string(idx)) +
                        ": the rig of dataset " + d.id + " (" + d.scenario_file + ") has " +
                        std::to_string(facts.cameras) + " camera(s)");
      }
      for (size_t ei = 0; ei < spec.evals.size(); ++ei) {
        const std::string& gt = spec.evals[ei].gt;
        if (gt.empty()) continue;
        const bool ok = fs::path(gt).is_absolute() ? fs::is_regular_file(gt) : dataset_has(fs::path(gt).lexically_normal().string(), facts);
        if (!ok)
          fail_at(spec, "evals[" + std::to_string(ei) + "].gt",
                  "a reference the dataset " + d.id + " will hold (groundtruth.tum, "
                  "mav0/state_groundtruth_estimate0/data.csv, or mocap.tum when mocap.enabled is true) "
                  "or an existing absolute path; got '" + gt + "'");
      }
    }
  }
}

SweepGrid expand_grid(const SweepSpec& spec) {
  if (const auto err = spec.check(); !err.empty()) throw std::invalid_argument(err);
  const std::vector<std::string> none = {""};
  std::vector<std::string> seeds;
  for (auto v : spec.seeds) seeds.push_back(std::to_string(v));
  const auto& lightings = spec.lightings.empty() ? none : spec.lightings;
  const auto& trajectories = spec.trajectories.empty() ? none : spec.trajectories;
  const auto& seed_axis = seeds.empty() ? none : seeds;
  SweepGrid g;
  for (const auto& v : spec.scenarios) {
    for (const auto& l : lightings) {
      for (const auto& t : trajectories) {
        for (const auto& seed : seed_axis) {
          DatasetPoint d;
          d.variant = v.name;
          d.lighting = l;
          d.trajectory = t;
          d.seed = seed;
          d.scenario_file = v.file.empty() ? spec.scenario : v.file;
          d.id = v.name;
          if (!l.empty()) d.id += "_" + l;
          if (!t.empty()) d.id += "_" + t;
          if (!seed.empty()) d.id += "_s" + seed;
          d.set = spec.set;
          d.set.insert(d.set.end(), v.set.begin(), v.set.end());
          // Grid axes come last so they win over variant overrides.
          if (!l.empty()) d.set.push_back("lighting=" + l);
          if (!t.empty()) d.set.push_back("trajectory.preset=" + t);
          if (!seed.empty()) d.set.push_back("seed=" + seed);
          g.datasets.push_back(d);
          for (const auto& c : spec.camera_sets) {
            RunPoint r;
            r.dataset = g.datasets.size() - 1;
            r.cameras = c;
            const bool count = c.name.find_first_not_of("0123456789") == std::string::npos;
            r.id = d.id + (count ? "_c" : "_") + c.name;
            g.runs.push_back(r);
          }
        }
      }
    }
  }
  return g;
}

std::string join_indices(const std::vector<int>& v) {
  std::string s;
  for (size_t i = 0; i < v.size(); ++i) s += (i ? "," : "") + std::to_string(v[i]);
  return s;
}

std::vector<Job> make_jobs(const SweepSpec& spec, const SweepGrid& grid, const SweepLayout& layout) {
  const std::string mcvo = layout.mcvo.string();
  std::vector<Job> jobs;
  for (size_t di = 0; di < grid.datasets.size(); ++di) {
    const auto& d = grid.datasets[di];
    Job render;
    render.id = "render/" + d.id;
    render.dir = layout.dataset_job(d);
    Command c{"render", {mcvo, "render", d.scenario_file, "--out", "{out}/dataset"}};
    for (const auto& s : d.set) {
      c.argv.push_back("--set");
      c.argv.push_back(s);
    }
    render.commands.push_back(c);
    jobs.push_back(render);
    const std::string dataset = layout.dataset_dir(d).string();
    for (const auto& r : grid.runs) {
      if (r.dataset != di) continue;
      Job run;
      run.id = "run/" + r.id;
      run.dir = layout.run_job(r);
      run.deps = {render.id};
      Command vo{"run", {mcvo, "run", dataset, "--out", "{out}/vo"}};
      if (!spec.vo_config.empty()) {
        vo.argv.push_back("--config");
        vo.argv.push_back(spec.vo_config);
      }
      if (!r.cameras.cameras.empty()) {
        vo.argv.push_back("--cameras");
        vo.argv.push_back(join_indices(r.cameras.cameras));
      }
      for (const auto& s : spec.vo_set) {
        vo.argv.push_back("--set");
        vo.argv.push_back(s);
      }
      if (spec.overlay_every > 0) {
        vo.argv.insert(vo.argv.end(), {"--overlays", "{out}/overlays", "--overlay-every", std::to_string(spec.overlay_every)});
      }
      run.commands.push_back(vo);
      for (const auto& e : spec.evals) {
        const std::string gt = e.gt.empty() ? dataset : (fs::path(dataset) / e.gt).string();
        Command ev{"eval-" + e.name,
                   {mcvo, "eval", "--gt", gt, "--est", "{out}/vo/trajectory.tum", "--align", e.align, "--assoc",
                    e.assoc, "--frames", "{out}/vo/frames.csv", "--per-frame", "{out}/perframe_" + e.name + ".csv",
                    "--json", "{out}/eval_" + e.name + ".json"}};
        if (e.plots) {
          ev.argv.push_back("--plots");
          ev.argv.push_back("{out}/plots_" + e.name);
        }
        run.commands.push_back(ev);
      }
      jobs.push_back(run);
    }
  }
  return jobs;
}

}  // namespace mcvo::runner
