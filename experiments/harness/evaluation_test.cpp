#include "experiments/harness/evaluation.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "core/test_support.hpp"
#include "experiments/harness/gmm_report.hpp"
#include "experiments/harness/plots.hpp"

namespace mcvo::harness {
namespace {

std::string ref(const char* f) { return (test::shared_dir() / "reference" / "trajectories" / f).string(); }

void expect_finite_report(const EvalResult& r) {
  const auto j = to_json(r);
  for (const char* k : {"ate_trans_rmse_m", "ate_trans_mean_m", "ate_trans_median_m", "ate_trans_max_m",
                        "ate_rot_rmse_deg", "rpe_trans_rmse_m", "rpe_rot_rmse_deg", "endpoint_drift_pct",
                        "success_rate"}) {
    ASSERT_TRUE(j.contains(k)) << k;
    EXPECT_TRUE(std::isfinite(j[k].get<double>())) << k;
  }
  for (const char* k : {"matched", "resets", "assoc", "align", "kitti_t_err_pct", "kitti_r_err_deg_per_m"}) {
    EXPECT_TRUE(j.contains(k)) << k;
  }
  EXPECT_GT(j["matched"].get<int>(), 100);
}

TEST(Evaluation, Kitti00OrbSlam2GivesPublishedTrel) {
  EvalFiles f;
  f.gt = ref("KITTI_00_gt.txt");
  f.est = ref("KITTI_00_ORB.txt");
  EvalOptions o;
  o.align.method = AlignMethod::kNone;  // the KITTI devkit does not align
  const EvalResult r = evaluate_files(f, o);
  EXPECT_EQ(r.gt_format, "kitti");
  EXPECT_EQ(r.assoc.size(), 4541u);
  ASSERT_TRUE(r.kitti.valid);
  // ORB-SLAM2 (stereo) reports t_rel = 0.70 % on sequence 00, rounded to two decimals, so the
  // devkit's value lies in [0.695, 0.705).
  EXPECT_GE(r.kitti.t_err_pct, 0.695);
  EXPECT_LT(r.kitti.t_err_pct, 0.705);
  // Its rotation drift, published as 0.25 deg/100 m: [0.245, 0.255) deg/100 m.
  EXPECT_GE(r.kitti.r_err_deg_per_m * 100, 0.245);
  EXPECT_LT(r.kitti.r_err_deg_per_m * 100, 0.255);
  expect_finite_report(r);
}

// Each reference file's ATE pinned to an independent computation: evo's association
// (sync.associate_trajectories: for each stamp of the shorter trajectory np.argmin over the other,
// max_diff 0.01 s) or, for interp, lerp/slerp of the ground truth at each estimate stamp (bracket
// <= 0.1 s), then Umeyama as evo's geometry.umeyama_alignment, in numpy float64 (a throwaway
// script; the figures are its output). Repeated stamps are kept, as evo reads them. The
// tolerance, 1e-6 relative, is float64 noise over thousands of poses with a wide margin; a wrong
// pair, a dropped duplicate or another alignment moves the figure by far more (V1_02 with the
// duplicates dropped: 794 pairs).
TEST(Evaluation, EveryReferenceFormatEvaluates) {
  struct Case {
    const char* gt;
    const char* est;
    AlignMethod align;
    AssocMethod assoc;
    size_t matched;
    double ate_rmse_m;
  };
  const Case cases[] = {
      {"KITTI_00_gt.txt", "KITTI_00_SPTAM.txt", AlignMethod::kSe3, AssocMethod::kNearest, 4541, 3.7384879075826114},
      {"fr2_desk_groundtruth.txt", "fr2_desk_ORB.txt", AlignMethod::kSim3, AssocMethod::kNearest, 2174,
       0.006123163030157227},
      {"fr2_desk_groundtruth.txt", "fr2_desk_ORB.txt", AlignMethod::kSim3, AssocMethod::kInterp, 2222,
       0.0061313710058366125},
      {"V102_groundtruth.csv", "V102.txt", AlignMethod::kSe3, AssocMethod::kNearest, 798, 0.09172711520685754},
      {"V102_groundtruth.csv", "V102.txt", AlignMethod::kSim3, AssocMethod::kInterp, 797, 0.0837372686569205},
  };
  for (const auto& c : cases) {
    EvalFiles f;
    f.gt = ref(c.gt);
    f.est = ref(c.est);
    EvalOptions o;
    o.align.method = c.align;
    o.assoc.method = c.assoc;
    const EvalResult r = evaluate_files(f, o);
    SCOPED_TRACE(std::string(c.gt) + " " + to_string(c.assoc));
    expect_finite_report(r);
    EXPECT_EQ(r.assoc.size(), c.matched);
    EXPECT_NEAR(r.ate.trans_m.rmse, c.ate_rmse_m, 1e-6 * c.ate_rmse_m);
  }
}

// Repeated stamps are scored as evo scores them: every row kept and associated on its own,
// counted in the JSON with one warning; --strict-stamps refuses them. evo's definition on these
// files (the same script as above, as evo_ape -a): V1_02 798 pairs, ATE rmse 0.091727115 m;
// fr2/desk 2174 pairs, ATE rmse 0.008118978 m with stamps as float64 seconds (evo's way) and
// 0.0081189256 m with exact stamps (mcvo's way): one estimate stamp, 1311868226.31095, lies
// exactly 1.65 ms from two ground-truth stamps; float64 rounding breaks the tie towards the later,
// exact arithmetic with np.argmin's rule towards the first. The pair count is the same; the pinned
// figure is the exact-stamp one.
TEST(Evaluation, DuplicateStampsAreScoredAsEvo) {
  struct Case {
    const char* gt;
    const char* est;
    int dup_gt, dup_est;
    size_t matched;
    double ate_rmse_m;
  };
  const Case cases[] = {{"fr2_desk_groundtruth.txt", "fr2_desk_ORB.txt", 1, 0, 2174, 0.0081189256},
                        {"V102_groundtruth.csv", "V102.txt", 0, 4, 798, 0.091727115}};
  for (const auto& c : cases) {
    SCOPED_TRACE(c.gt);
    EvalFiles f;
    f.gt = ref(c.gt);
    f.est = ref(c.est);
    const EvalResult r = evaluate_files(f, EvalOptions{});  // se3, nearest, 0.01 s
    EXPECT_EQ(r.assoc.size(), c.matched);
    EXPECT_NEAR(r.ate.trans_m.rmse, c.ate_rmse_m, 1e-9);  // the figures have 9-10 decimals
    const auto j = to_json(r);
    EXPECT_EQ(j["duplicate_stamps_gt"], c.dup_gt);
    EXPECT_EQ(j["duplicate_stamps_est"], c.dup_est);
    EXPECT_EQ(j["duplicates_dropped"], 0);
    int dup_warnings = 0;
    for (const auto& w : r.warnings) dup_warnings += w.find("repeat the previous row's timestamp") != std::string::npos;
    EXPECT_EQ(dup_warnings, 1);
    f.strict_stamps = true;
    test::expect_input_error([&] { evaluate_files(f, EvalOptions{}); }, {c.dup_gt ? c.gt : c.est, "duplicate"});
  }
  EvalFiles f;
  f.gt = ref("fr2_desk_groundtruth.txt");
  f.est = ref("fr2_desk_ORB.txt");
  f.strict_stamps = true;
  test::expect_input_error([&] { evaluate_files(f, EvalOptions{}); },
                           {"fr2_desk_groundtruth.txt", "10863", "duplicate"});
}

TEST(Evaluation, NoTimeOverlapNamesBothFiles) {
  test::TempDir dir;
  const auto gt = dir.path() / "gt.txt";
  const auto est = dir.path() / "est.txt";
  test::write_text(gt, "1 0 0 0 0 0 0 1\n2 1 0 0 0 0 0 1\n3 2 0 0 0 0 0 1\n");
  test::write_text(est, "11 0 0 0 0 0 0 1\n12 1 0 0 0 0 0 1\n13 2 0 0 0 0 0 1\n");
  EvalFiles f;
  f.gt = gt.string();
  f.est = est.string();
  test::expect_input_error([&] { evaluate_files(f, EvalOptions{}); }, {"est.txt", "gt.txt", "overlap"});
}

TEST(Evaluation, DatasetDirectoryAndFramesJoin) {
  test::TempDir dir;
  Trajectory gt;
  for (int i = 0; i < 300; ++i) {
    const double t = 0.01 * i;
    gt.push_back({s_to_ns(t), SE3(Mat3(Eigen::AngleAxisd(0.5 * t, Vec3::UnitZ())),
                                  Vec3(3 * std::cos(t), 2 * std::sin(t), 0.1 * t))});
  }
  const auto gt_path = dir.path() / "ds" / "mav0" / "state_groundtruth_estimate0" / "data.csv";
  std::filesystem::create_directories(gt_path.parent_path());
  write_euroc_groundtruth(gt_path.string(), gt);
  Trajectory est;
  std::string frames = "timestamp_ns,quality,stage,num_observations,inliers\n";
  for (int i = 0; i < 300; i += 10) {
    est.push_back(gt[i]);
    est.back().T_world_body.translation() += Vec3(0.01 * i / 10.0, 0, 0);
    frames += std::to_string(gt[i].t_ns) + "," + (i == 150 ? "lost" : "good") + "," +
              (i == 0 ? "initialising" : "tracking") + "," + std::to_string(100 - i / 10) + ",50\n";
  }
  write_tum((dir.path() / "est.txt").string(), est);
  test::write_text(dir.path() / "frames.csv", frames);
  EvalFiles f;
  f.gt = (dir.path() / "ds").string();
  f.est = (dir.path() / "est.txt").string();
  f.frames = (dir.path() / "frames.csv").string();
  EvalOptions o;
  o.align.method = AlignMethod::kNone;
  const EvalResult r = evaluate_files(f, o);
  EXPECT_EQ(r.gt_format, "euroc");
  EXPECT_EQ(r.assoc.size(), 30u);
  EXPECT_EQ(r.tracking.source, "frames.csv");
  EXPECT_NEAR(r.tracking.success_rate, 29.0 / 30.0, 1e-12);  // the first (initialising) frame has a pose
  EXPECT_EQ(r.tracking.lost_intervals_ns.size(), 1u);
  EXPECT_NEAR(r.ate.trans_m.max, 0.29, 1e-9);
  ASSERT_TRUE(r.per_frame.has("num_observations"));
  ASSERT_TRUE(r.per_frame.has("pos_err_m"));
  EXPECT_EQ(r.per_frame.cell(29, r.per_frame.col("num_observations")), "71");
  EXPECT_NEAR(*r.per_frame.number(29, r.per_frame.col("pos_err_m")), 0.29, 1e-6);
  const auto j = to_json(r);
  EXPECT_EQ(j["assoc"], "nearest");
  EXPECT_EQ(j["align"], "none");
  const std::string md = markdown_table({{"run", j}});
  EXPECT_NE(md.find("| run | 30 | none |"), std::string::npos) << md;
  EXPECT_NE(metrics_csv(j).find("ate_trans_rmse_m"), std::string::npos);
}

TEST(Evaluation, BadFramesTableNamesFileAndLine) {
  test::TempDir dir;
  test::write_text(dir.path() / "frames.csv", "timestamp_ns,quality\n1,good\n2,good,extra\n");
  test::expect_input_error([&] { Table::read_csv((dir.path() / "frames.csv").string()); },
                           {"frames.csv", "3", "cells"});
  test::write_text(dir.path() / "empty.csv", "");
  test::expect_input_error([&] { Table::read_csv((dir.path() / "empty.csv").string()); }, {"empty.csv", "empty"});
}

TEST(Evaluation, TableThatIsADirectoryOrMissingIsNamed) {
  test::TempDir dir;
  test::expect_input_error([&] { Table::read_csv(dir.str()); }, {dir.str(), "directory"});
  test::expect_input_error([&] { Table::read_csv((dir.path() / "none.csv").string()); }, {"none.csv", "not found"});
}

// A straight path: the alignment is degenerate, takes the roll from the orientations and says so
// in the summary, the JSON ("alignment": {"degenerate": true, ...}) and the Markdown table; asked
// to keep Umeyama's roll it reports no rotation error at all.
TEST(Evaluation, StraightPathReportsTheDegenerateAlignment) {
  Trajectory gt, est;
  for (int i = 0; i < 50; ++i) {
    gt.push_back({i * 100'000'000LL, SE3(Quat::Identity(), Vec3(i, 0, 0))});
    est.push_back({i * 100'000'000LL, SE3(Quat::Identity(), Vec3(1.01 * i, 0, 0))});
  }
  EvalResult r = evaluate(gt, est, EvalOptions{});
  EXPECT_TRUE(r.alignment.near_rank_one);
  auto j = to_json(r);
  EXPECT_TRUE(j["align_near_rank_one"].get<bool>());
  EXPECT_TRUE(j["align_degenerate"].get<bool>());
  EXPECT_TRUE(j["alignment"]["degenerate"].get<bool>());
  EXPECT_EQ(j["alignment"]["roll_source"], "orientation");
  EXPECT_EQ(j["alignment"]["method"], "se3");
  EXPECT_NEAR(j["ate_rot_rmse_deg"].get<double>(), 0.0, 1e-9);
  EXPECT_NE(summary_text(r).find("warning: positions nearly collinear"), std::string::npos);
  EXPECT_NE(summary_text(r).find("taken from the orientations"), std::string::npos);
  EXPECT_NE(markdown_table({{"run", j}}).find("se3 (degenerate)"), std::string::npos);
  EvalOptions evo_like;
  evo_like.align.degenerate_roll = DegenerateRoll::kPositions;
  r = evaluate(gt, est, evo_like);
  j = to_json(r);
  EXPECT_FALSE(j["alignment"]["rotation_determined"].get<bool>());
  EXPECT_TRUE(j["ate_rot_rmse_deg"].is_null());
  EXPECT_NE(summary_text(r).find("ATE rot [deg]:   n/a"), std::string::npos);
  EXPECT_EQ(r.per_frame.cell(3, r.per_frame.col("rot_err_deg")), "");
}

Trajectory circle(int n, double wobble = 0) {
  Trajectory t;
  for (int i = 0; i < n; ++i) {
    const double a = 0.1 * i;
    t.push_back({s_to_ns(a), SE3(Quat::Identity(), Vec3(std::cos(a) + wobble * std::sin(5 * a), std::sin(a), 0))});
  }
  return t;
}

TEST(Evaluation, RpeWithoutPairsIsNullNotAPerfectScore) {
  EvalOptions o;
  o.rpe.delta = 1000;  // more frames than the trajectories hold
  const EvalResult r = evaluate(circle(20), circle(20, 0.01), o);
  ASSERT_TRUE(r.rpe.pairs.empty());
  const auto j = to_json(r);
  EXPECT_TRUE(j["rpe_trans_rmse_m"].is_null());
  EXPECT_TRUE(j["rpe_rot_rmse_deg"].is_null());
  EXPECT_EQ(j["rpe_pairs"].get<int>(), 0);
  bool warned = false;
  for (const auto& w : r.warnings) warned |= w.find("no RPE pair") != std::string::npos;
  EXPECT_TRUE(warned);
  EXPECT_NE(summary_text(r).find("n/a"), std::string::npos);
  EXPECT_NE(markdown_table({{"x", j}}).find("n/a"), std::string::npos);
}

TEST(Evaluation, FramesWhoseStampsMissTheEstimateWarn) {
  const Trajectory gt = circle(30), est = circle(30, 0.01);
  std::string same = "timestamp_ns,quality\n", other = same;
  for (const auto& p : est) {
    same += std::to_string(p.t_ns) + ",good\n";
    other += std::to_string(p.t_ns + 3'000'000) + ",good\n";  // another run's clock: 3 ms apart
  }
  test::TempDir dir;
  test::write_text(dir.path() / "same.csv", same);
  test::write_text(dir.path() / "other.csv", other);
  const Table ts = Table::read_csv((dir.path() / "same.csv").string());
  const Table to = Table::read_csv((dir.path() / "other.csv").string());
  auto warned = [](const EvalResult& r) {
    for (const auto& w : r.warnings)
      if (w.find("another run") != std::string::npos) return true;
    return false;
  };
  EXPECT_FALSE(warned(evaluate(gt, est, EvalOptions{}, &ts)));
  EXPECT_TRUE(warned(evaluate(gt, est, EvalOptions{}, &to)));
}

TEST(Evaluation, PlotScriptsWritePngs) {
  if (!std::filesystem::exists("/usr/bin/python3") ||
      std::system("/usr/bin/python3 -c 'import matplotlib' >/dev/null 2>&1") != 0) {
    GTEST_SKIP() << "no /usr/bin/python3 with matplotlib";
  }
  ASSERT_FALSE(plot_script_dir().empty());
  test::TempDir dir;
  Trajectory gt, est;
  std::string frames = "timestamp_ns,quality,stage,num_observations\n";
  for (int i = 0; i < 200; ++i) {
    const double t = 0.1 * i;
    gt.push_back({s_to_ns(t), SE3(Quat::Identity(), Vec3(std::cos(t), std::sin(t), 0))});
    est.push_back({s_to_ns(t), SE3(Mat3(Eigen::AngleAxisd(0.02 * std::sin(3 * t), Vec3::UnitZ())),
                                   Vec3(std::cos(t) + 0.01 * std::sin(7 * t), std::sin(t), 0.001 * i))});
    frames += std::to_string(s_to_ns(t)) + ",good,tracking," + std::to_string(100 + (i * 37) % 50) + "\n";
  }
  test::write_text(dir.path() / "frames.csv", frames);
  const Table ft = Table::read_csv((dir.path() / "frames.csv").string());
  const EvalResult r = evaluate(gt, est, EvalOptions{}, &ft);
  const auto pf = dir.path() / "pf.csv", js = dir.path() / "eval.json";
  test::write_text(pf, r.per_frame.to_csv());
  test::write_text(js, to_json(r).dump());
  std::string note;
  ASSERT_TRUE(run_plot_script("plot_trajectory.py", {pf.string(), js.string(), dir.str()}, &note)) << note;
  EXPECT_TRUE(std::filesystem::exists(dir.path() / "top_view.png"));
  EXPECT_TRUE(std::filesystem::exists(dir.path() / "error_vs_distance.png"));
  ASSERT_TRUE(run_plot_script("plot_drift_box.py", {(dir.path() / "box.png").string(), "a=" + js.string()}, &note))
      << note;
  EXPECT_TRUE(std::filesystem::exists(dir.path() / "box.png"));
  GmmOptions o;
  o.k = 2;
  o.restarts = 1;
  const Table pft = Table::read_csv(pf.string());
  const GmmStudy st = run_gmm_study(pft, {"num_observations", "pos_err_m", "rot_err_deg"}, o);
  test::write_text(dir.path() / "pts.csv", st.points_csv);
  test::write_text(dir.path() / "gmm.json", st.json.dump());
  ASSERT_TRUE(run_plot_script("plot_gmm.py", {(dir.path() / "pts.csv").string(), (dir.path() / "gmm.json").string(),
                                              dir.str()}, &note)) << note;
  EXPECT_TRUE(std::filesystem::exists(dir.path() / "gmm_scatter.png"));
  EXPECT_TRUE(std::filesystem::exists(dir.path() / "observations_hist.png"));
  EXPECT_FALSE(run_plot_script("no_such_script.py", {}, &note));
  EXPECT_NE(note.find("not found"), std::string::npos);
}

}  // namespace
}  // namespace mcvo::harness
