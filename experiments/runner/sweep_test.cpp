#include "experiments/runner/sweep.hpp"

#include <cstdlib>
#include <algorithm>
#include <set>

#include "core/test_support.hpp"
#include "experiments/runner/experiments.hpp"

namespace fs = std::filesystem;
using mcvo::test::TempDir;
using mcvo::test::write_text;

namespace mcvo::runner {
namespace {

SweepSpec two_by_two() {
  SweepSpec s;
  s.name = "t";
  s.scenario = "/scen/base.yaml";
  s.set = {"rig.preset=surround-5x2"};
  s.scenarios = {ScenarioVariant{"slow", "", {"trajectory.speed_mps=5"}},
                 ScenarioVariant{"fast", "/scen/other.yaml", {"trajectory.speed_mps=15", "lighting=day"}}};
  s.lightings = {"day", "nir"};
  s.trajectories = {"loop"};
  s.seeds = {1, 2};
  s.camera_sets = {CameraSet{"2", {0, 1}}, CameraSet{"all", {}}, CameraSet{"side", {2, 3}}};
  return s;
}

TEST(SweepGrid, ExpandsTheFullProductWithUniqueIds) {
  const SweepGrid g = expand_grid(two_by_two());
  ASSERT_EQ(g.datasets.size(), 2u * 2u * 1u * 2u);
  ASSERT_EQ(g.runs.size(), g.datasets.size() * 3u);
  std::set<std::string> ids;
  for (const auto& d : g.datasets) ids.insert(d.id);
  for (const auto& r : g.runs) ids.insert(r.id);
  EXPECT_EQ(ids.size(), g.datasets.size() + g.runs.size());
  EXPECT_EQ(g.datasets[0].id, "slow_day_loop_s1");
  EXPECT_EQ(g.datasets[1].id, "slow_day_loop_s2");
  EXPECT_EQ(g.datasets[2].id, "slow_nir_loop_s1");
  EXPECT_EQ(g.runs[0].id, "slow_day_loop_s1_c2");
  EXPECT_EQ(g.runs[1].id, "slow_day_loop_s1_all");
  // Every combination occurs exactly once.
  std::set<std::string> combos;
  for (const auto& d : g.datasets) combos.insert(d.variant + d.lighting + d.trajectory + d.seed);
  EXPECT_EQ(combos.size(), g.datasets.size());
  for (const auto& r : g.runs) EXPECT_LT(r.dataset, g.datasets.size());
}

TEST(SweepGrid, OverridesAreOrderedSweepThenVariantThenAxes) {
  const SweepGrid g = expand_grid(two_by_two());
  const auto& d = g.datasets[6];  // fast, nir, loop, seed 1
  EXPECT_EQ(d.id, "fast_nir_loop_s1");
  EXPECT_EQ(d.scenario_file, "/scen/other.yaml");
  const std::vector<std::string> want = {"rig.preset=surround-5x2", "trajectory.speed_mps=15", "lighting=day",
                                         "lighting=nir", "trajectory.preset=loop", "seed=1"};
  EXPECT_EQ(d.set, want);  // the axis value comes after the variant's lighting, so it wins
  EXPECT_EQ(g.datasets[0].scenario_file, "/scen/base.yaml");
}

TEST(SweepGrid, EmptyAxesKeepTheScenarioValues) {
  SweepSpec s;
  s.scenario = "/x.yaml";
  const SweepGrid g = expand_grid(s);
  ASSERT_EQ(g.datasets.size(), 1u);
  EXPECT_EQ(g.datasets[0].id, "base");
  EXPECT_TRUE(g.datasets[0].set.empty());
  ASSERT_EQ(g.runs.size(), 1u);
  EXPECT_EQ(g.runs[0].id, "base_all");
}

TEST(SweepJobs, RenderOnceRunPerCameraSetEvalPerSpec) {
  SweepSpec s = two_by_two();
  s.vo_config = "/cfg/vo.yaml";
  s.vo_set = {"tracker.levels=3"};
  EvalSpec mocap;
  mocap.name = "mocap";
  mocap.gt = "mocap.tum";
  mocap.assoc = "interp";
  mocap.plots = true;
  s.evals.push_back(mocap);
  const SweepGrid g = expand_grid(s);
  SweepLayout lay{"/w", "/bin/mcvo"};
  const auto jobs = make_jobs(s, g, lay);
  ASSERT_EQ(jobs.size(), g.datasets.size() + g.runs.size());
  const Job& render = jobs[0];
  EXPECT_EQ(render.id, "render/slow_day_loop_s1");
  EXPECT_EQ(render.dir, fs::path("/w/datasets/slow_day_loop_s1"));
  const std::vector<std::string> want_render = {"/bin/mcvo", "render", "/scen/base.yaml", "--out", "{out}/dataset",
                                                "--set", "rig.preset=surround-5x2", "--set", "trajectory.speed_mps=5",
                                                "--set", "lighting=day", "--set", "trajectory.preset=loop",
                                                "--set", "seed=1"};
  EXPECT_EQ(render.commands.at(0).argv, want_render);
  // Runs of a dataset follow its render job.
  const Job& run2 = jobs[1];
  EXPECT_EQ(run2.id, "run/slow_day_loop_s1_c2");
  EXPECT_EQ(run2.deps, std::vector<std::string>{"render/slow_day_loop_s1"});
  ASSERT_EQ(run2.commands.size(), 3u);
  const std::vector<std::string> want_run = {"/bin/mcvo", "run", "/w/datasets/slow_day_loop_s1/dataset", "--out",
                                             "{out}/vo", "--config", "/cfg/vo.yaml", "--cameras", "0,1",
                                             "--set", "tracker.levels=3"};
  EXPECT_EQ(run2.commands[0].argv, want_run);
  const auto& ev = run2.commands[2].argv;
  EXPECT_EQ(run2.commands[2].name, "eval-mocap");
  EXPECT_EQ(ev.at(3), "/w/datasets/slow_day_loop_s1/dataset/mocap.tum");
  EXPECT_NE(std::find(ev.begin(), ev.end(), "interp"), ev.end());
  EXPECT_NE(std::find(ev.begin(), ev.end(), "{out}/plots_mocap"), ev.end());
  EXPECT_NE(std::find(ev.begin(), ev.end(), "{out}/eval_mocap.json"), ev.end());
  EXPECT_EQ(run2.commands[1].argv.at(3), "/w/datasets/slow_day_loop_s1/dataset");
  // Overlays are off unless asked for.
  EXPECT_EQ(std::find(run2.commands[0].argv.begin(), run2.commands[0].argv.end(), "--overlays"),
            run2.commands[0].argv.end());
  s.overlay_every = 50;
  const auto with = make_jobs(s, g, lay)[1].commands[0].argv;
  const auto it = std::find(with.begin(), with.end(), "--overlays");
  ASSERT_NE(it, with.end());
  EXPECT_EQ(*(it + 1), "{out}/overlays");
  EXPECT_EQ(*(it + 3), "50");
  // The "all" set passes no --cameras: the VO uses every camera of the dataset.
  const auto& all = jobs[2].commands[0].argv;
  EXPECT_EQ(std::find(all.begin(), all.end(), "--cameras"), all.end());
}

TEST(SweepFile, LoadsEveryFormAndResolvesPathsAgainstTheFile) {
  TempDir tmp;
  write_text(tmp.path() / "sw" / "s.yaml", R"(name: mine
scenario: ../scen/base.yaml
set: [rig.width=320]
scenarios:
  - {name: a, set: [duration_s=3]}
  - {name: b, file: b.yaml}
lighting: [day, unlit]
seed: [1, 7]
cameras: [2, all, {name: side, cameras: [2, 3]}]
vo: {config: vo.yaml, set: [x=1]}
evals:
  - {name: gt}
  - {name: mocap, gt: mocap.tum, assoc: interp}
plot: {x: lighting, group: camera_set, metrics: [success_rate]}
)");
  const SweepSpec s = load_sweep((tmp.path() / "sw" / "s.yaml").string());
  EXPECT_EQ(s.name, "mine");
  EXPECT_EQ(s.scenario, (tmp.path() / "scen" / "base.yaml").string());
  ASSERT_EQ(s.scenarios.size(), 2u);
  EXPECT_EQ(s.scenarios[1].file, (tmp.path() / "sw" / "b.yaml").string());
  EXPECT_EQ(s.scenarios[0].set, std::vector<std::string>{"duration_s=3"});
  EXPECT_EQ(s.seeds, (std::vector<int64_t>{1, 7}));
  ASSERT_EQ(s.camera_sets.size(), 3u);
  EXPECT_EQ(s.camera_sets[0].cameras, (std::vector<int>{0, 1}));
  EXPECT_TRUE(s.camera_sets[1].cameras.empty());
  EXPECT_EQ(s.camera_sets[2].name, "side");
  EXPECT_EQ(s.vo_config, (tmp.path() / "sw" / "vo.yaml").string());
  ASSERT_EQ(s.evals.size(), 2u);
  EXPECT_EQ(s.evals[1].assoc, "interp");
  EXPECT_EQ(s.evals[0].assoc, "nearest");
  EXPECT_EQ(s.plot.metrics, std::vector<std::string>{"success_rate"});
  EXPECT_EQ(expand_grid(s).runs.size(), 2u * 2u * 2u * 3u);
}

TEST(SweepFile, OverridesFromTheCommandLineApplyBeforeReading) {
  TempDir tmp;
  write_text(tmp.path() / "s.yaml", "scenario: x.yaml\nseed: [1, 2, 3]\nlighting: [day, nir]\n");
  const SweepSpec s = load_sweep((tmp.path() / "s.yaml").string(), {"seed=[5]", "lighting=[unlit]"});
  EXPECT_EQ(s.seeds, std::vector<int64_t>{5});
  EXPECT_EQ(s.lightings, std::vector<std::string>{"unlit"});
  EXPECT_EQ(s.name, "s");
}

TEST(SweepFile, MistakesNameFileLineAndKey) {
  TempDir tmp;
  const auto f = (tmp.path() / "s.yaml").string();
  write_text(f, "scenario: x.yaml\nseeds: [1]\n");
  test::expect_input_error([&] { load_sweep(f); }, {"s.yaml", "seeds"});
  write_text(f, "scenario: x.yaml\ncameras: [2, 40]\n");
  test::expect_input_error([&] { load_sweep(f); }, {"s.yaml", "cameras[1]", "[1, 16]"});
  write_text(f, "scenario: x.yaml\nlighting: [dusk]\n");
  test::expect_input_error([&] { load_sweep(f); }, {"s.yaml", "dusk"});
  write_text(f, "scenario: x.yaml\ncameras: [{name: s, cameras: [0, 0]}]\n");
  test::expect_input_error([&] { load_sweep(f); }, {"cameras[0].cameras", "distinct"});
  write_text(f, "scenario: x.yaml\nevals: [{name: g, assoc: linear}]\n");
  test::expect_input_error([&] { load_sweep(f); }, {"evals[0].assoc"});
  write_text(f, "scenario: x.yaml\nseed: [-1]\n");
  test::expect_input_error([&] { load_sweep(f); }, {"seed"});
  write_text(f, "scenario: x.yaml\ncameras: [2, 2]\n");
  test::expect_input_error([&] { load_sweep(f); }, {"cameras", "twice"});
  write_text(f, "set: [a=1]\n");
  test::expect_input_error([&] { load_sweep(f); }, {"scenario"});
  write_text(f, "scenario: x.yaml\nlighting: [day, nir, day]\n");  // two datasets with one id
  test::expect_input_error([&] { load_sweep(f); }, {"s.yaml:2", "lighting[2]", "twice"});
  write_text(f, "scenario: x.yaml\nseed: [1, 1]\n");
  test::expect_input_error([&] { load_sweep(f); }, {"s.yaml:2", "seed[1]", "twice"});
  write_text(f, "scenario: x.yaml\nreport:\n  compare: {column: camera_set, metrics: [kitti_t_err_pct]}\n");
  test::expect_input_error([&] { load_sweep(f); }, {"s.yaml", "report.compare.baseline"});
  write_text(f, "scenario: x.yaml\nreport:\n  compare: {column: camera_set, baseline: stereo, metrics: [rtf]}\n");
  test::expect_input_error([&] { load_sweep(f); }, {"s.yaml", "report.compare.metrics", "rtf"});
  write_text(f, "scenario: x.yaml\nreport:\n  compare: {column: seed, baseline: \"1\"}\n");
  test::expect_input_error([&] { load_sweep(f); }, {"s.yaml:3", "report.compare.column"});
  write_text(f, "scenario: x.yaml\nreport:\n  reading: [text]\n");
  test::expect_input_error([&] { load_sweep(f); }, {"s.yaml:3", "report.reading"});
}

TEST(SweepFile, ReportSectionIsRead) {
  TempDir tmp;
  const auto f = (tmp.path() / "s.yaml").string();
  write_text(f, "scenario: x.yaml\nreport:\n  description: [one, two]\n"
                "  compare: {column: num_cameras, baseline: \"2\", metrics: [success_rate]}\n");
  const SweepSpec s = load_sweep(f);
  EXPECT_EQ(s.report.description, (std::vector<std::string>{"one", "two"}));
  EXPECT_EQ(s.report.compare_column, "num_cameras");
  EXPECT_EQ(s.report.compare_baseline, "2");
  EXPECT_EQ(s.report.compare_metrics, std::vector<std::string>{"success_rate"});
}

// A stand-in for loading a scenario: a 2-camera rig without mocap; "rig.bogus=..." is an unknown
// key and "mocap.enabled=true" turns mocap on, as load_scenario would have it.
ScenarioFacts fake_probe(const std::string& file, const std::vector<std::string>& set) {
  ScenarioFacts f{2, false};
  for (const auto& a : set) {
    if (a.rfind("rig.bogus", 0) == 0) throw InputError(file + " (or --set)", 0, "rig.bogus", "unknown key");
    if (a == "mocap.enabled=true") f.mocap = true;
  }
  return f;
}

struct SweepFixture {
  TempDir tmp;
  std::string sweep;
  explicit SweepFixture(const std::string& body) {
    write_text(tmp.path() / "base.yaml", "duration_s: 1\n");
    sweep = (tmp.path() / "s.yaml").string();
    write_text(sweep, "scenario: base.yaml\n" + body);
  }
  void validate() const { validate_sweep(load_sweep(sweep), fake_probe); }
};

TEST(SweepValidate, AGoodSweepPassesAndEveryDatasetIsLoaded) {
  SweepFixture f("set: [mocap.enabled=true]\nlighting: [day, nir]\ncameras: [1, 2]\n"
                 "evals: [{name: gt}, {name: m, gt: mocap.tum}]\n");
  int calls = 0;
  validate_sweep(load_sweep(f.sweep), [&](const std::string& file, const std::vector<std::string>& set) {
    ++calls;
    return fake_probe(file, set);
  });
  EXPECT_EQ(calls, 3 + 2);  // three layers of the one variant, then each of the two datasets
}

TEST(SweepValidate, MissingScenarioNamesSweepFileLineAndKey) {
  SweepFixture f("cameras: [1]\n");
  write_text(f.sweep, "name: x\nscenario: nope.yaml\n");
  test::expect_input_error([&] { f.validate(); }, {"s.yaml:2", "key 'scenario'", "nope.yaml"});
}

TEST(SweepValidate, SetEntryWithoutEqualsIsRefusedWhenLoading) {
  SweepFixture f("set:\n  - duration_s=2\n  - rig.width\n");
  test::expect_input_error([&] { load_sweep(f.sweep); }, {"s.yaml:4", "set[1]", "key.path=value"});
  SweepFixture g("scenarios:\n  - {name: a, set: [x]}\n");
  test::expect_input_error([&] { load_sweep(g.sweep); }, {"s.yaml:3", "scenarios[0].set[0]"});
  SweepFixture h("vo: {set: [=3]}\n");
  test::expect_input_error([&] { load_sweep(h.sweep); }, {"s.yaml:2", "vo.set[0]"});
}

TEST(SweepValidate, UnknownSetKeyNamesTheEntry) {
  SweepFixture f("set:\n  - duration_s=2\n  - rig.bogus=1\n");
  test::expect_input_error([&] { f.validate(); }, {"s.yaml:4", "set[1]", "rig.bogus", "unknown key"});
  SweepFixture g("scenarios:\n  - {name: a}\n  - {name: b, set: [rig.bogus=2]}\n");
  test::expect_input_error([&] { g.validate(); }, {"s.yaml:4", "scenarios[1].set[0]", "rig.bogus"});
}

TEST(SweepValidate, CameraSubsetBeyondTheRigIsRefused) {
  SweepFixture f("cameras: [1, 5]\n");
  test::expect_input_error([&] { f.validate(); }, {"s.yaml:2", "cameras[1]", "2 camera(s)"});
  SweepFixture g("cameras:\n  - {name: side, cameras: [0, 3]}\n");
  test::expect_input_error([&] { g.validate(); }, {"s.yaml:3", "cameras[0]", "got 3"});
}

TEST(SweepValidate, MissingEvalsGroundTruthIsRefused) {
  SweepFixture f("evals:\n  - {name: gt}\n  - {name: m, gt: mocap.tum}\n");
  test::expect_input_error([&] { f.validate(); }, {"s.yaml:4", "evals[1].gt", "mocap.enabled"});
  SweepFixture g("evals:\n  - {name: x, gt: other.tum}\n");
  test::expect_input_error([&] { g.validate(); }, {"s.yaml:3", "evals[0].gt", "other.tum"});
}

TEST(SweepValidate, MissingVoConfigIsRefused) {
  SweepFixture f("vo:\n  config: nope_vo.yaml\n");
  test::expect_input_error([&] { f.validate(); }, {"s.yaml:3", "vo.config", "nope_vo.yaml"});
}

// The sweep files shipped in the repository load and expand to the documented grids.
TEST(SweepFile, ShippedSweepsLoad) {
  const auto src = test::source_dir();
  const SweepSpec cams = load_sweep((src / "experiments/sweeps/cameras.yaml").string());
  ASSERT_EQ(cams.camera_sets.size(), 5u);
  EXPECT_EQ(cams.camera_sets.back().cameras.size(), 10u);
  EXPECT_EQ(cams.lightings, (std::vector<std::string>{"day", "nir", "unlit"}));
  EXPECT_TRUE(fs::exists(cams.scenario)) << cams.scenario;

  const SweepSpec paper = load_sweep((src / "experiments/paper/paper.yaml").string());
  ASSERT_EQ(paper.scenarios.size(), 5u);
  EXPECT_EQ(paper.camera_sets.size(), 2u);
  // Published sweeps run five seeds per cell (mean and 95 % interval in every table).
  EXPECT_EQ(paper.seeds, (std::vector<int64_t>{1, 2, 3, 4, 5}));
  EXPECT_EQ(expand_grid(paper).runs.size(), 50u);
  EXPECT_EQ(paper.report.compare_column, "camera_set");
  EXPECT_EQ(paper.report.compare_baseline, "stereo");
  EXPECT_FALSE(paper.report.description.empty());
  for (const char* f : {"experiments/paper/paper_short.yaml", "experiments/sweeps/cameras.yaml",
                        "experiments/sweeps/loop500.yaml"}) {
    const SweepSpec s = load_sweep((src / f).string());
    EXPECT_EQ(s.seeds.size(), 5u) << f;
    EXPECT_FALSE(s.report.description.empty()) << f;
  }

  const SweepSpec gmm = load_sweep((src / "experiments/gmm/gmm.yaml").string());
  EXPECT_GE(gmm.evals.size(), 2u);
  EXPECT_GE(gmm.seeds.size(), 2u);  // one sequence to train on, one held out
}

}  // namespace
}  // namespace mcvo::runner

namespace mcvo::runner {
namespace {

// docs/experiments.md carries the generated sweep key table between marker comments: every key
// in the docs exists in the reader with that default and range, and the reverse.
TEST(Sweep, DocumentationTableMatchesTheCode) {
  const std::string code = markdown_key_table(sweep_key_docs());
  test::expect_generated_section(test::source_dir() / "docs/experiments.md", "sweep keys", code,
                                 "`mcvo sweep --print-keys`");
  // The lists of maps are documented entry key by entry key.
  for (const char* key : {"scenarios[i].file", "cameras[i].cameras", "evals[i].align", "report.compare.metrics"})
    EXPECT_NE(code.find(std::string("`") + key + "`"), std::string::npos) << key;
}

}  // namespace
}  // namespace mcvo::runner

namespace mcvo::runner {
namespace {

TEST(SweepFile, ReportTargetsAreReadAndCheckedWithTheirKey) {
  TempDir tmp;
  const auto f = (tmp.path() / "s.yaml").string();
  write_text(f, "scenario: x.yaml\nreport:\n  targets:\n"
                "    - {label: day t_err, where: {lighting: day, num_cameras: 4}, metric: kitti_t_err_pct, max: 1}\n");
  const SweepSpec s = load_sweep(f);
  ASSERT_EQ(s.report.targets.size(), 1u);
  EXPECT_EQ(s.report.targets[0].label, "day t_err");
  EXPECT_EQ(s.report.targets[0].where.at("num_cameras"), "4");
  EXPECT_EQ(s.report.targets[0].max, 1.0);
  write_text(f, "scenario: x.yaml\nreport:\n  targets: [{label: a, metric: realtime_factor, min: 1}]\n");
  test::expect_input_error([&] { load_sweep(f); }, {"s.yaml", "report.targets[0].metric"});
  write_text(f, "scenario: x.yaml\nreport:\n  targets: [{label: a, metric: success_rate}]\n");
  test::expect_input_error([&] { load_sweep(f); }, {"s.yaml", "report.targets[0].max", "bound"});
  write_text(f, "scenario: x.yaml\nreport:\n  targets: [{label: a, metric: success_rate, min: 1, where: {seed: 1}}]\n");
  test::expect_input_error([&] { load_sweep(f); }, {"s.yaml", "report.targets[0].where", "seed"});
  // The shipped loop500 sweep checks issue #6's goals.
  EXPECT_GE(load_sweep((test::source_dir() / "experiments/sweeps/loop500.yaml").string()).report.targets.size(), 4u);
}

}  // namespace
}  // namespace mcvo::runner

namespace mcvo::runner {
namespace {

// bench e2e: each camera count runs `repeat` times, with the VO overrides.
TEST(BenchE2e, SpecRepeatsEachCameraCountWithTheVoOverrides) {
  BenchOptions o;
  o.camera_counts = {2, 4};
  o.repeat = 3;
  o.vo_set = {"mapper.threaded=true"};
  const SweepSpec s = bench_spec(o);
  ASSERT_EQ(s.camera_sets.size(), 6u);
  EXPECT_EQ(s.camera_sets[0].name, "2.r1");
  EXPECT_EQ(s.camera_sets[5].name, "4.r3");
  EXPECT_EQ(s.camera_sets[5].cameras, (std::vector<int>{0, 1, 2, 3}));
  EXPECT_EQ(s.vo_set, o.vo_set);
  o.repeat = 0;
  EXPECT_NE(o.check().find("repeat"), std::string::npos);
}

// One row per count: the median of the runs (odd and even counts), the RTF range, the cost
// relative to the first count, the largest peak memory, and how many runs failed.
TEST(BenchE2e, TableTakesMediansPerCameraCount) {
  auto row = [](const std::string& n, double rtf, double wall, double peak, const std::string& status) {
    ResultRow r;
    r.keys = {{"num_cameras", n}, {"status", status}};
    r.values = {{"realtime_factor", rtf}, {"vo_wall_s", wall}, {"peak_rss_mb", peak}, {"input_duration_s", 3.0},
                {"track_ms_mean", wall}, {"success_rate", 1.0}, {"ate_trans_rmse_m", 0.01}};
    return r;
  };
  const std::vector<ResultRow> rows = {row("2", 1.0, 3.0, 100, "ok"), row("2", 1.5, 2.0, 120, "ok"),
                                       row("2", 0.5, 6.0, 110, "ok"), row("4", 0.4, 7.0, 200, "ok"),
                                       row("4", 0.6, 5.0, 210, "failed:run")};
  const Table t = bench_e2e_table(rows);
  ASSERT_EQ(t.rows.size(), 2u);
  auto cell = [&](size_t r, const std::string& col) {
    const size_t c = std::find(t.header.begin(), t.header.end(), col) - t.header.begin();
    return t.rows[r].at(c);
  };
  EXPECT_EQ(cell(0, "runs"), "3");
  EXPECT_DOUBLE_EQ(std::stod(cell(0, "realtime_factor")), 1.0);
  EXPECT_DOUBLE_EQ(std::stod(cell(0, "realtime_factor_min")), 0.5);
  EXPECT_DOUBLE_EQ(std::stod(cell(0, "realtime_factor_max")), 1.5);
  EXPECT_DOUBLE_EQ(std::stod(cell(0, "vo_wall_s")), 3.0);
  EXPECT_DOUBLE_EQ(std::stod(cell(0, "cost_ratio")), 1.0);
  EXPECT_DOUBLE_EQ(std::stod(cell(0, "peak_rss_mb")), 120);
  EXPECT_EQ(cell(0, "status"), "ok");
  EXPECT_DOUBLE_EQ(std::stod(cell(1, "realtime_factor")), 0.5);  // even count: mean of the middle two
  EXPECT_DOUBLE_EQ(std::stod(cell(1, "cost_ratio")), 2.0);       // median 6 s against 3 s
  EXPECT_EQ(cell(1, "status"), "1 failed");
}

}  // namespace
}  // namespace mcvo::runner
