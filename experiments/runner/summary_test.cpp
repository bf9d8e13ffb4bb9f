#include "experiments/runner/summary.hpp"

#include <cmath>
#include <limits>
#include <map>
#include <cstdlib>
#include <sstream>

#include "core/test_support.hpp"
#include "experiments/runner/experiments.hpp"
#include "experiments/runner/report.hpp"

namespace fs = std::filesystem;
using mcvo::test::read_text;
using mcvo::test::TempDir;
using mcvo::test::write_text;

namespace mcvo::runner {
namespace {

ResultRow fixture_row(const std::string& lighting, const std::string& seed, const std::string& status,
                      double success, double drift) {
  ResultRow r;
  for (const auto& k : kKeyColumns) r.keys[k] = "";
  for (const auto& m : kMetricColumns) r.values[m] = std::nan("");
  r.keys["scenario"] = "base";
  r.keys["lighting"] = lighting;
  r.keys["camera_set"] = "2";
  r.keys["num_cameras"] = "2";
  r.keys["eval"] = "gt";
  r.keys["seed"] = seed;
  r.keys["status"] = status;
  r.values["success_rate"] = success;
  r.values["endpoint_drift_pct"] = drift;
  return r;
}

std::string cell(const Table& t, size_t row, const std::string& col) {
  const int c = t.column(col);
  EXPECT_GE(c, 0) << col;
  return c >= 0 ? t.rows.at(row).at(c) : "";
}

TEST(Summary, AggregateAveragesSeedsAndCountsFailedRunsAsZeroSuccess) {
  const std::vector<ResultRow> rows = {
      fixture_row("day", "1", "ok", 1.0, 2.0),
      fixture_row("night", "1", "ok", 0.25, 8.0),
      fixture_row("day", "2", "ok", 0.5, 4.0),
      fixture_row("day", "3", "failed:run", std::nan(""), std::nan("")),
      fixture_row("day", "4", "ok", 0.9, 9.0),
  };
  const Table t = aggregate(rows);
  ASSERT_EQ(t.rows.size(), 2u);  // day and night, in order of first appearance
  EXPECT_EQ(cell(t, 0, "lighting"), "day");
  EXPECT_EQ(cell(t, 0, "n_runs"), "4");
  EXPECT_EQ(cell(t, 0, "n_failed"), "1");
  EXPECT_EQ(cell(t, 0, "success_rate"), format_value((1.0 + 0.5 + 0.0 + 0.9) / 4.0));
  EXPECT_EQ(cell(t, 0, "endpoint_drift_pct"), format_value(5.0));  // over the three finished runs
  EXPECT_EQ(cell(t, 0, "endpoint_drift_pct_median"), "4");
  EXPECT_EQ(cell(t, 0, "ate_trans_rmse_m"), "");  // nobody reported it
  EXPECT_EQ(cell(t, 1, "lighting"), "night");
  EXPECT_EQ(cell(t, 1, "success_rate"), "0.25");
  EXPECT_EQ(cell(t, 1, "endpoint_drift_pct_median"), "8");
}

TEST(Summary, AggregateGivesA95PercentStudentTIntervalOverSeeds) {
  const std::vector<ResultRow> rows = {
      fixture_row("day", "1", "ok", 1.0, 2.0),
      fixture_row("day", "2", "ok", 0.5, 4.0),
      fixture_row("day", "3", "failed:run", std::nan(""), std::nan("")),
      fixture_row("day", "4", "ok", 0.9, 9.0),
      fixture_row("night", "1", "ok", 0.25, 8.0),
  };
  const Table t = aggregate(rows);
  EXPECT_EQ(cell(t, 0, "n_seeds"), "4");
  // drift over the three finished runs {2, 4, 9}: mean 5, s = sqrt(13), t_{0.975,2} = 4.302652730.
  EXPECT_EQ(cell(t, 0, "endpoint_drift_pct_n"), "3");
  EXPECT_EQ(cell(t, 0, "endpoint_drift_pct_ci95"), format_value(4.302652730 * std::sqrt(13.0) / std::sqrt(3.0)));
  // success over all four runs, the failed one as 0: {1, 0.5, 0, 0.9}, t_{0.975,3} = 3.182446305.
  const std::vector<double> s = {1.0, 0.5, 0.0, 0.9};
  const double mean = 0.6;
  double ss = 0;
  for (double v : s) ss += (v - mean) * (v - mean);
  EXPECT_EQ(cell(t, 0, "success_rate_n"), "4");
  EXPECT_EQ(cell(t, 0, "success_rate_ci95"), format_value(3.182446305 * std::sqrt(ss / 3.0) / 2.0));
  // One run: a mean and no interval.
  EXPECT_EQ(cell(t, 1, "endpoint_drift_pct_n"), "1");
  EXPECT_EQ(cell(t, 1, "endpoint_drift_pct_ci95"), "");
  EXPECT_EQ(interval_cell(t, 1, "endpoint_drift_pct"), "8 (n=1)");
  // 4.3027 * 3.6056 / 1.7321 = 8.96, shown to 2 significant digits.
  EXPECT_EQ(interval_cell(t, 0, "endpoint_drift_pct"), "5 ± 9");
  EXPECT_EQ(interval_cell(t, 0, "ate_trans_rmse_m"), "");  // nobody reported it
}

TEST(Summary, AggregateCountsDegenerateAlignmentsAndNamesTheBinary) {
  std::vector<ResultRow> rows = {fixture_row("day", "1", "ok", 1.0, 2.0), fixture_row("day", "2", "ok", 1.0, 3.0)};
  rows[0].keys["alignment"] = "degenerate";
  rows[0].keys["binary"] = rows[1].keys["binary"] = "abc1234";
  Table t = aggregate(rows);
  EXPECT_EQ(cell(t, 0, "n_alignment_degenerate"), "1");
  EXPECT_EQ(cell(t, 0, "binary"), "abc1234");
  rows[1].keys["binary"] = "def5678";
  t = aggregate(rows);
  EXPECT_EQ(cell(t, 0, "binary"), "mixed");
}

TEST(Summary, CsvRoundTripsQuotesCommasAndEmptyCells) {
  TempDir tmp;
  Table t;
  t.header = {"a", "b,c", "d"};
  t.rows = {{"1", "say \"hi\"", ""}, {"x,y", "", "3.5"}};
  write_text(tmp.path() / "t.csv", to_csv(t));
  const Table back = read_csv(tmp.path() / "t.csv");
  EXPECT_EQ(back.header, t.header);
  EXPECT_EQ(back.rows, t.rows);
  write_text(tmp.path() / "bad.csv", "a,b\n1,2\n3\n");
  test::expect_input_error([&] { read_csv(tmp.path() / "bad.csv"); }, {"bad.csv:3", "2 columns"});
  EXPECT_DOUBLE_EQ(column_mean(back, "d"), 3.5);
  EXPECT_TRUE(std::isnan(column_mean(back, "zzz")));
}

TEST(Summary, ReadRunTakesEvalRunAndJobFiles) {
  TempDir tmp;
  const fs::path run = tmp.path() / "r";
  write_text(run / "job.json",
             R"({"id":"run/x","status":"ok","failed_command":"","wall_s":3,"steps":[)"
             R"({"name":"run","command":"mcvo run","exit_code":0,"wall_s":2,"peak_rss_mb":123.5},)"
             R"({"name":"eval-gt","command":"mcvo eval","exit_code":0,"wall_s":1,"peak_rss_mb":10}]})");
  write_text(run / "eval_gt.json", R"({"ate_trans_rmse_m": 0.25, "success_rate": 0.75, "kitti_t_err_pct": null, "resets": 2})");
  write_text(run / "vo" / "run.json", R"({"realtime_factor": 1.5, "wall_s": 6.5, "input_duration_s": 10})");
  write_text(run / "vo" / "frames.csv", "timestamp_ns,quality,track_ms\n0,good,10\n1,bad,20\n");
  const ResultRow r = read_run(run, "gt");
  EXPECT_EQ(r.keys.at("status"), "ok");
  EXPECT_DOUBLE_EQ(r.values.at("ate_trans_rmse_m"), 0.25);
  EXPECT_DOUBLE_EQ(r.values.at("success_rate"), 0.75);
  EXPECT_DOUBLE_EQ(r.values.at("resets"), 2);
  EXPECT_TRUE(std::isnan(r.values.at("kitti_t_err_pct")));
  EXPECT_DOUBLE_EQ(r.values.at("realtime_factor"), 1.5);
  EXPECT_DOUBLE_EQ(r.values.at("vo_wall_s"), 6.5);
  EXPECT_DOUBLE_EQ(r.values.at("track_ms_mean"), 15.0);
  EXPECT_DOUBLE_EQ(r.values.at("peak_rss_mb"), 123.5);
  // Another evaluation whose file is absent: the run finished but that score is missing.
  EXPECT_EQ(read_run(run, "mocap").keys.at("status"), "failed:no-eval-json");
  EXPECT_EQ(read_run(tmp.path() / "none", "gt").keys.at("status"), "missing");
}

// The whole sweep path against a stand-in mcvo (experiments/runner/testdata/fake_mcvo.sh).
class FakeSweep : public ::testing::Test {
 protected:
  void SetUp() override {
    calls_ = tmp_.path() / "calls.txt";
    ::setenv("FAKE_MCVO_CALLS", calls_.c_str(), 1);
    write_text(tmp_.path() / "scenario.yaml", "lighting: day\n");
    spec_.name = "fake";
    spec_.scenario = (tmp_.path() / "scenario.yaml").string();
    spec_.lightings = {"day", "unlit"};
    spec_.seeds = {1, 2};
    spec_.camera_sets = {CameraSet{"2", {0, 1}}, CameraSet{"4", {0, 1, 2, 3}}, CameraSet{"all", {}}};
    ro_.out = tmp_.path() / "results";
    ro_.work = tmp_.path() / "work";
    ro_.mcvo = test::source_dir() / "experiments/runner/testdata/fake_mcvo.sh";
    ro_.jobs = 2;
    ro_.python = "";  // plots are tested with the script itself
  }
  void TearDown() override {
    ::unsetenv("FAKE_MCVO_CALLS");
    ::unsetenv("FAKE_MCVO_FAIL_UNLIT");
    ::unsetenv("FAKE_MCVO_ID");
  }
  int calls(const std::string& prefix) const {
    if (!fs::exists(calls_)) return 0;
    std::istringstream s(read_text(calls_));
    int n = 0;
    for (std::string line; std::getline(s, line);) n += line.rfind(prefix, 0) == 0;
    return n;
  }
  TempDir tmp_;
  fs::path calls_;
  SweepSpec spec_;
  SweepRunOptions ro_;
};

TEST_F(FakeSweep, RendersOncePerDatasetRunsEverySubsetAndSummarises) {
  const SweepResult res = run_sweep(spec_, ro_);
  EXPECT_EQ(res.failed_jobs, 0);
  EXPECT_EQ(calls("render"), 4);
  EXPECT_EQ(calls("run"), 12);
  EXPECT_EQ(calls("eval"), 12);
  const Table summary = read_csv(ro_.out / "summary.csv");
  ASSERT_EQ(summary.rows.size(), 12u);
  // Values follow the fake's formulas: success = N / 10, drift = 10 / N + seed.
  for (size_t i = 0; i < summary.rows.size(); ++i) {
    const int n = std::stoi(cell(summary, i, "num_cameras"));
    const int seed = std::stoi(cell(summary, i, "seed"));
    EXPECT_EQ(cell(summary, i, "status"), "ok");
    EXPECT_EQ(cell(summary, i, "success_rate"), format_value(n / 10.0));
    EXPECT_EQ(cell(summary, i, "endpoint_drift_pct"), format_value(10.0 / n + seed));
    EXPECT_EQ(cell(summary, i, "track_ms_mean"), format_value(10.0 * n));
  }
  EXPECT_EQ(cell(summary, 2, "num_cameras"), "10");  // "all" = every camera folder of the dataset
  const Table agg = read_csv(ro_.out / "aggregate.csv");
  ASSERT_EQ(agg.rows.size(), 6u);  // 2 lightings x 3 camera sets
  EXPECT_EQ(cell(agg, 0, "lighting"), "day");
  EXPECT_EQ(cell(agg, 0, "num_cameras"), "2");
  EXPECT_EQ(cell(agg, 0, "n_runs"), "2");
  EXPECT_EQ(cell(agg, 0, "endpoint_drift_pct"), format_value(10.0 / 2 + 1.5));
  EXPECT_EQ(cell(agg, 3, "lighting"), "unlit");
  EXPECT_EQ(cell(agg, 3, "resets"), "1");
  EXPECT_TRUE(fs::exists(ro_.out / "README.md"));
  EXPECT_TRUE(fs::exists(ro_.out / "index.html"));
  // Datasets stay in the work folder, never in results.
  EXPECT_FALSE(fs::exists(ro_.out / "datasets"));
  EXPECT_TRUE(fs::is_directory(ro_.work / "datasets" / "base_day_s1" / "dataset" / "mav0" / "cam9"));
}

TEST_F(FakeSweep, RerunRedoesOnlyWhatIsMissing) {
  // Everything but the measured memory is deterministic.
  auto stable = [&] {
    std::vector<std::string> keep = kKeyColumns;
    keep.insert(keep.end(), {"success_rate", "endpoint_drift_pct", "track_ms_mean", "realtime_factor"});
    return select_columns(read_csv(ro_.out / "summary.csv"), keep, keep).rows;
  };
  run_sweep(spec_, ro_);
  const auto first = stable();
  run_sweep(spec_, ro_);
  EXPECT_EQ(calls("render"), 4);
  EXPECT_EQ(calls("run"), 12);
  // Lose one run and simulate a kill in the middle of another (a stale staging folder).
  fs::remove_all(ro_.work / "runs" / "base_unlit_s2_c4");
  fs::create_directories(ro_.work / "runs" / "base_unlit_s2_c4.tmp-999999999-1" / "vo");
  run_sweep(spec_, ro_);
  EXPECT_EQ(calls("render"), 4);
  EXPECT_EQ(calls("run"), 13);
  EXPECT_FALSE(fs::exists(ro_.work / "runs" / "base_unlit_s2_c4.tmp-999999999-1"));
  EXPECT_EQ(stable(), first);
}

TEST_F(FakeSweep, ReportShowsMeansWithIntervalsOverSeeds) {
  run_sweep(spec_, ro_);
  const std::string md = read_text(ro_.out / "README.md");
  // Two seeds of drift 10/N + seed: {6, 7} for N = 2, mean 6.5, s = 1/sqrt(2), half-width
  // t_{0.975,1} s / sqrt(2) = 12.706 / 2 = 6.4.
  EXPECT_NE(md.find("| 6.5 ± 6.4 |"), std::string::npos) << md;
  EXPECT_NE(md.find("95 % Student-t interval"), std::string::npos);
  EXPECT_NE(md.find("with the binary `fake1`"), std::string::npos) << md;
  EXPECT_EQ(cell(read_csv(ro_.out / "summary.csv"), 0, "binary"), "fake1");
  // A single seed: "(n=1)", never an interval.
  spec_.seeds = {1};
  ro_.out = tmp_.path() / "results1";
  ro_.work = tmp_.path() / "work1";
  run_sweep(spec_, ro_);
  const std::string md1 = read_text(ro_.out / "README.md");
  EXPECT_NE(md1.find("| 6 (n=1) |"), std::string::npos) << md1;
  std::istringstream lines(md1);
  for (std::string line; std::getline(lines, line);) {
    if (!line.empty() && line[0] == '|') EXPECT_EQ(line.find("±"), std::string::npos) << line;
  }
}

TEST_F(FakeSweep, ComparisonAndDescriptionAreGeneratedFromTheSpecAndTheRuns) {
  spec_.report.description = {"Two lightings, two seeds, three camera sets."};
  spec_.report.compare_column = "num_cameras";
  spec_.report.compare_baseline = "2";
  spec_.report.compare_metrics = {"ate_trans_rmse_m", "endpoint_drift_pct"};
  run_sweep(spec_, ro_);
  const std::string md = read_text(ro_.out / "README.md");
  EXPECT_NE(md.find("## What was run\n\nTwo lightings, two seeds, three camera sets."), std::string::npos) << md;
  EXPECT_NE(md.find("## Comparison with num_cameras 2"), std::string::npos) << md;
  // ATE = 1/N in both seeds (no spread): 0.5 against 0.25 (N = 4) and 0.1 (N = 10), per lighting.
  EXPECT_NE(md.find("ATE m: lower with num_cameras 4, 10 than with 2 in 4 of 4 comparisons (4 with disjoint "
                    "95 % intervals); ratio 2-5x."),
            std::string::npos)
      << md;
  EXPECT_NE(md.find("| day | 4 | 0.5 ± 0 | 0.25 ± 0 | 2x | disjoint |"), std::string::npos) << md;
  // Drift 10/N + seed: seeds 1 and 2 spread it by 0.5, t_{0.975,1} = 12.7: the intervals overlap.
  EXPECT_NE(md.find("| day | 4 | 6.5 ± 6.4 | 4 ± 6.4 | 1.62x | overlap |"), std::string::npos) << md;
}

TEST_F(FakeSweep, TargetsAreCheckedAgainstTheAggregate) {
  auto target = [](std::string label, std::map<std::string, std::string> where, std::string metric, double max,
                   double min) {
    ReportTarget t;
    t.label = std::move(label);
    t.where = std::move(where);
    t.metric = std::move(metric);
    t.max = max;
    t.min = min;
    return t;
  };
  const double inf = std::numeric_limits<double>::infinity();
  spec_.report.targets = {
      target("ATE day 4", {{"lighting", "day"}, {"num_cameras", "4"}}, "ate_trans_rmse_m", 0.3, -inf),
      target("drift day 2", {{"lighting", "day"}, {"num_cameras", "2"}}, "endpoint_drift_pct", 7.0, -inf),
      target("success unlit 2", {{"lighting", "unlit"}, {"num_cameras", "2"}}, "success_rate", inf, 0.9),
      target("dusk", {{"lighting", "dusk"}}, "success_rate", inf, 0.5)};
  run_sweep(spec_, ro_);
  const std::string md = read_text(ro_.out / "README.md");
  // ATE = 1/4 in both seeds; drift 6.5 ± 6.4 (its interval reaches past 7); success = 2/10.
  EXPECT_NE(md.find("| ATE day 4 | base, day, 4, 4 | 0.25 ± 0 | <= 0.3 | met, interval inside |"), std::string::npos)
      << md;
  EXPECT_NE(md.find("| drift day 2 | base, day, 2, 2 | 6.5 ± 6.4 | <= 7 | met |"), std::string::npos) << md;
  EXPECT_NE(md.find("| success unlit 2 | base, unlit, 2, 2 | 0.2 ± 0 | >= 0.9 | not met |"), std::string::npos)
      << md;
  EXPECT_NE(md.find("| dusk |   |   | >= 0.5 | no run |"), std::string::npos) << md;  // empty cells
}

TEST_F(FakeSweep, JobsOfAnotherBinaryAreRedoneAndTheReportSaysSo) {
  run_sweep(spec_, ro_);
  EXPECT_EQ(calls("run"), 12);
  // Same command lines, another binary: nothing is reused.
  ::setenv("FAKE_MCVO_ID", "2", 1);
  SweepResult res = run_sweep(spec_, ro_);
  EXPECT_EQ(calls("render"), 8);
  EXPECT_EQ(calls("run"), 24);
  int redone = 0;
  for (const auto& o : res.outcomes) redone += o.redone_other_binary ? 1 : 0;
  EXPECT_EQ(redone, 16);
  EXPECT_NE(read_text(ro_.out / "README.md").find("16 finished by another binary were redone"), std::string::npos);
  EXPECT_EQ(cell(read_csv(ro_.out / "summary.csv"), 0, "binary"), "fake2");
  // The same binary again: everything is reused, and the report says from which binary.
  res = run_sweep(spec_, ro_);
  EXPECT_EQ(calls("run"), 24);
  const std::string md = read_text(ro_.out / "README.md");
  EXPECT_NE(md.find("16 of 16 jobs were finished by an earlier invocation of this same binary"), std::string::npos)
      << md;
  EXPECT_NE(md.find("`fake2`"), std::string::npos);
  ::unsetenv("FAKE_MCVO_ID");
}

TEST_F(FakeSweep, FailedRunsAreReportedCountedAndRetriedOnRequest) {
  ::setenv("FAKE_MCVO_FAIL_UNLIT", "1", 1);
  SweepResult res = run_sweep(spec_, ro_);
  EXPECT_EQ(res.failed_jobs, 6);
  const Table agg = read_csv(ro_.out / "aggregate.csv");
  EXPECT_EQ(cell(agg, 3, "n_failed"), "2");
  EXPECT_EQ(cell(agg, 3, "success_rate"), "0");
  EXPECT_NE(read_text(ro_.out / "README.md").find("Failures"), std::string::npos);
  ::unsetenv("FAKE_MCVO_FAIL_UNLIT");
  res = run_sweep(spec_, ro_);
  EXPECT_EQ(res.failed_jobs, 6);  // recorded failures stand without --retry-failed
  ro_.retry_failed = true;
  res = run_sweep(spec_, ro_);
  EXPECT_EQ(res.failed_jobs, 0);
  EXPECT_EQ(calls("render"), 4);
}

TEST_F(FakeSweep, BlockedRunsWhenTheRenderFails) {
  spec_.set = {"scene.render_fail=1"};
  const SweepResult res = run_sweep(spec_, ro_);
  EXPECT_EQ(res.failed_jobs, 16);
  EXPECT_EQ(calls("run"), 0);
  const Table summary = read_csv(ro_.out / "summary.csv");
  EXPECT_EQ(cell(summary, 0, "status"), "blocked");
}

}  // namespace
}  // namespace mcvo::runner
