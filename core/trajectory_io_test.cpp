#include "core/trajectory_io.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "core/test_support.hpp"

namespace mcvo {
namespace {

Trajectory sample_trajectory() {
  Trajectory tr;
  for (int i = 0; i < 5; ++i) {
    StampedPose sp;
    sp.t_ns = 1403715524907143168LL + i * 5000000LL + 7;  // ns digits that a double would lose
    Vec6 xi;
    xi << 0.1 * i, -0.2 * i, 0.3, 0.05 * i, -0.3 + 0.1 * i, 0.7 * i;
    sp.T_world_body = SE3::exp(xi);
    tr.push_back(sp);
  }
  return tr;
}

void expect_same(const Trajectory& a, const Trajectory& b, double tol) {
  ASSERT_EQ(a.size(), b.size());
  for (size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].t_ns, b[i].t_ns) << i;
    EXPECT_LT((a[i].T_world_body.translation() - b[i].T_world_body.translation()).norm(), tol) << i;
    EXPECT_LT((a[i].T_world_body.inverse() * b[i].T_world_body).rotation_angle(), tol) << i;
  }
}

TEST(TrajectoryIo, TumRoundTripKeepsNanoseconds) {
  test::TempDir dir;
  const auto tr = sample_trajectory();
  const std::string p = (dir.path() / "a.txt").string();
  write_tum(p, tr);
  EXPECT_EQ(detect_trajectory_format(p), TrajectoryFormat::kTum);
  expect_same(read_trajectory(p, TrajectoryFormat::kTum), tr, 1e-8);
}

TEST(TrajectoryIo, EurocRoundTripWithVelocities) {
  test::TempDir dir;
  const auto tr = sample_trajectory();
  std::vector<Vec3> v(tr.size(), Vec3(1, 2, 3));
  const std::string p = (dir.path() / "data.csv").string();
  write_euroc_groundtruth(p, tr, v);
  EXPECT_EQ(detect_trajectory_format(p), TrajectoryFormat::kEuroc);
  expect_same(read_trajectory(p, TrajectoryFormat::kEuroc), tr, 1e-8);
  const std::string text = test::read_text(p);
  EXPECT_NE(text.find(",1.000000000,2.000000000,3.000000000,"), std::string::npos);
}

TEST(TrajectoryIo, KittiRoundTripWithAndWithoutTimes) {
  test::TempDir dir;
  auto tr = sample_trajectory();
  const std::string p = (dir.path() / "poses.txt").string();
  write_kitti(p, tr);
  EXPECT_EQ(detect_trajectory_format(p), TrajectoryFormat::kKitti);
  const auto by_index = read_trajectory(p, TrajectoryFormat::kKitti);
  ASSERT_EQ(by_index.size(), tr.size());
  EXPECT_EQ(by_index[3].t_ns, 300000000);  // 10 Hz default
  test::write_text(dir.path() / "times.txt", "0.0\n0.5\n1.0\n1.5\n2.000000001\n");
  const auto timed = read_trajectory(p, TrajectoryFormat::kKitti, (dir.path() / "times.txt").string());
  EXPECT_EQ(timed[4].t_ns, 2000000001);
  for (size_t i = 0; i < tr.size(); ++i) tr[i].t_ns = timed[i].t_ns;
  expect_same(timed, tr, 1e-8);
}

TEST(TrajectoryIo, EurocQuaternionOrderIsWxyz) {
  test::TempDir dir;
  const auto p = dir.path() / "gt.csv";
  // 90 degrees about z: q_w = q_z = sqrt(1/2).
  test::write_text(p, "#timestamp,p_x,p_y,p_z,q_w,q_x,q_y,q_z\n100,1,2,3,0.70710678,0,0,0.70710678\n");
  const auto tr = read_trajectory(p.string(), TrajectoryFormat::kEuroc);
  ASSERT_EQ(tr.size(), 1u);
  const Vec3 x = tr[0].T_world_body.rotation() * Vec3::UnitX();
  EXPECT_NEAR(x.y(), 1.0, 1e-6);
  EXPECT_EQ(tr[0].t_ns, 100);
}

TEST(TrajectoryIo, ReferenceFilesReadInEveryFormat) {
  const auto dir = test::shared_dir() / "reference" / "trajectories";
  struct Case { const char* file; TrajectoryFormat fmt; size_t n; };
  const Case cases[] = {{"KITTI_00_gt.txt", TrajectoryFormat::kKitti, 4541},
                        {"KITTI_00_ORB.txt", TrajectoryFormat::kKitti, 4541},
                        {"fr2_desk_groundtruth.txt", TrajectoryFormat::kTum, 0},
                        {"fr2_desk_ORB.txt", TrajectoryFormat::kTum, 2893},
                        {"V102_groundtruth.csv", TrajectoryFormat::kEuroc, 16702},
                        {"V102.txt", TrajectoryFormat::kTum, 803}};
  for (const auto& c : cases) {
    const std::string p = (dir / c.file).string();
    EXPECT_EQ(detect_trajectory_format(p), c.fmt) << c.file;
    TrajectoryReadOptions o;
    o.keep_first_of_duplicate_stamps = true;
    int dropped = -1;
    const auto tr = read_trajectory(p, c.fmt, o, &dropped);
    // Both real files repeat stamps (checked with `sort | uniq -d`): fr2 gt once, V102.txt 4 times.
    const std::string f = c.file;
    EXPECT_EQ(dropped, f == "fr2_desk_groundtruth.txt" ? 1 : f == "V102.txt" ? 4 : 0) << c.file;
    if (c.n > 0) {
      EXPECT_EQ(tr.size(), c.n) << c.file;
    }
    EXPECT_GT(tr.size(), 100u) << c.file;
  }
}

std::string write_in(const test::TempDir& dir, const std::string& name, const std::string& text) {
  const auto p = dir.path() / name;
  test::write_text(p, text);
  return p.string();
}

TEST(TrajectoryIo, EmptyFileIsAnError) {
  test::TempDir dir;
  const std::string empty = write_in(dir, "empty.txt", "");
  test::expect_input_error([&] { read_trajectory(empty, TrajectoryFormat::kTum); }, {"empty.txt", "empty"});
  test::expect_input_error([&] { read_trajectory(empty, TrajectoryFormat::kKitti); }, {"empty.txt", "empty"});
  test::expect_input_error([&] { read_trajectory(empty, TrajectoryFormat::kEuroc); }, {"empty.txt", "empty"});
  test::expect_input_error([&] { detect_trajectory_format(empty); }, {"empty.txt"});
  const std::string comments = write_in(dir, "comments.txt", "# only a comment\n\n");
  test::expect_input_error([&] { read_trajectory(comments, TrajectoryFormat::kTum); }, {"comments.txt", "empty"});
}

TEST(TrajectoryIo, DirectoryIsNamedNotCalledEmpty) {
  test::TempDir dir;
  for (const auto f : {TrajectoryFormat::kTum, TrajectoryFormat::kKitti, TrajectoryFormat::kEuroc}) {
    try {
      read_trajectory(dir.str(), f);
      ADD_FAILURE() << "expected an InputError";
    } catch (const InputError& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find("directory"), std::string::npos) << what;
      EXPECT_EQ(what.find("empty"), std::string::npos) << what;
    }
  }
  test::expect_input_error([&] { detect_trajectory_format(dir.str()); }, {dir.str(), "directory"});
  test::expect_input_error([&] { read_trajectory((dir.path() / "nope.tum").string(), TrajectoryFormat::kTum); },
                           {"nope.tum", "not found"});
}

TEST(TrajectoryIo, UnsortedTimestampsNameTheLine) {
  test::TempDir dir;
  const std::string unsorted = write_in(dir, "unsorted.txt", "2 0 0 0 0 0 0 1\n1 0 0 0 0 0 0 1\n");
  test::expect_input_error([&] { read_trajectory(unsorted, TrajectoryFormat::kTum); },
                           {"unsorted.txt:2", "increasing"});
  TrajectoryReadOptions keep;
  keep.keep_first_of_duplicate_stamps = true;  // does not excuse unsorted rows
  test::expect_input_error([&] { read_trajectory(unsorted, TrajectoryFormat::kTum, keep); },
                           {"unsorted.txt:2", "increasing"});
}

TEST(TrajectoryIo, DuplicateTimestampsNameTheLine) {
  test::TempDir dir;
  const std::string dup = write_in(dir, "dup.txt", "# c\n1 0 0 0 0 0 0 1\n1 0 0 0 0 0 0 1\n");
  test::expect_input_error([&] { read_trajectory(dup, TrajectoryFormat::kTum); }, {"dup.txt:3", "duplicate"});
  const std::string e = write_in(dir, "e.csv", "#timestamp,a\n5,0,0,0,1,0,0,0\n5,0,0,0,1,0,0,0\n");
  test::expect_input_error([&] { read_trajectory(e, TrajectoryFormat::kEuroc); }, {"e.csv:3", "duplicate"});
  TrajectoryReadOptions keep;
  keep.keep_first_of_duplicate_stamps = true;
  int dropped = 0;
  EXPECT_EQ(read_trajectory(dup, TrajectoryFormat::kTum, keep, &dropped).size(), 1u);
  EXPECT_EQ(dropped, 1);
}

TEST(TrajectoryIo, NanAndNonNumbersNameTheLine) {
  test::TempDir dir;
  const std::string nan = write_in(dir, "nan.txt", "1 0 0 0 0 0 0 1\n2 nan 0 0 0 0 0 1\n");
  test::expect_input_error([&] { read_trajectory(nan, TrajectoryFormat::kTum); }, {"nan.txt:2", "tx"});
  const std::string word = write_in(dir, "word.txt", "1 0 0 0 0 0 0 1\n2 0 0 x 0 0 0 1\n");
  test::expect_input_error([&] { read_trajectory(word, TrajectoryFormat::kTum); }, {"word.txt:2", "'x'"});
  const std::string kn = write_in(dir, "kn.txt", "1 0 0 0 0 1 0 0 0 0 1 inf\n");
  test::expect_input_error([&] { read_trajectory(kn, TrajectoryFormat::kKitti); }, {"kn.txt:1", "finite"});
  const std::string q = write_in(dir, "q.txt", "1 0 0 0 0 0 0 0\n");
  test::expect_input_error([&] { read_trajectory(q, TrajectoryFormat::kTum); }, {"q.txt:1", "quaternion"});
  const std::string krot = write_in(dir, "krot.txt", "1 0 0 0 0 2 0 0 0 0 1 0\n");
  test::expect_input_error([&] { read_trajectory(krot, TrajectoryFormat::kKitti); }, {"krot.txt:1", "rotation"});
}

TEST(TrajectoryIo, WrongColumnCountNamesTheLine) {
  test::TempDir dir;
  const std::string cols = write_in(dir, "cols.txt", "1 0 0 0 0 0 0 1\n2 0 0 0 0 0 1\n");
  test::expect_input_error([&] { read_trajectory(cols, TrajectoryFormat::kTum); }, {"cols.txt:2", "columns"});
  const std::string kcols = write_in(dir, "k.txt", "1 0 0 0 0 1 0 0 0 0 1 0\n1 0 0 0 0 1 0 0 0 0 1\n");
  test::expect_input_error([&] { read_trajectory(kcols, TrajectoryFormat::kKitti); }, {"k.txt:2", "columns"});
  const std::string e = write_in(dir, "e.csv", "#timestamp,a\n5,0,0,0,1,0,0,0,1\n6,0,0,0,1,0,0,0\n");
  test::expect_input_error([&] { read_trajectory(e, TrajectoryFormat::kEuroc); }, {"e.csv:3", "columns"});
  const std::string odd = write_in(dir, "odd.txt", "1 2 3 4 5\n");
  test::expect_input_error([&] { detect_trajectory_format(odd); }, {"odd.txt:1", "columns"});
  const std::string times = write_in(dir, "times.txt", "0\n0.1\n");
  const std::string k1 = write_in(dir, "k1.txt", "1 0 0 0 0 1 0 0 0 0 1 0\n");
  test::expect_input_error([&] { read_trajectory(k1, TrajectoryFormat::kKitti, times); }, {"times.txt", "1 poses"});
  test::expect_input_error([&] { parse_trajectory_format("foo", "--gt-format"); }, {"--gt-format", "foo"});
}

}  // namespace
}  // namespace mcvo

// Regression found by fuzzing (tests/fuzz/regressions/fuzz_trajectory-seconds_overflow): a TUM
// stamp with 10 digits of whole seconds (9311868163.8697) overflowed int64 nanoseconds.
namespace mcvo {
namespace {

TEST(TrajectoryIo, FuzzRegressionTenDigitSecondsAreAnInputError) {
  test::TempDir tmp("traj-overflow");
  const auto file = tmp.path() / "est.tum";
  test::write_text(file, "9311868163.8697 0 0 0 0 0 0 1\n");
  test::expect_input_error([&] { read_trajectory(file.string(), TrajectoryFormat::kTum); },
                           {"est.tum:1", "timestamp", "9e9"});
  test::write_text(file, "8999999999.5 0 0 0 0 0 0 1\n");  // the largest accepted seconds still read exactly
  EXPECT_EQ(read_trajectory(file.string(), TrajectoryFormat::kTum)[0].t_ns, 8'999'999'999'500'000'000);
}

}  // namespace
}  // namespace mcvo
