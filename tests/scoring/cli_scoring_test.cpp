// Scoring through the command line, as a user runs it: `mcvo run` writes the trajectory in the
// dataset's own convention (KITTI poses.txt), and `mcvo render` -> `mcvo run` -> `mcvo eval`
// from disk, per lighting. The mcvo binary comes from the build (MCVO_BINARY).
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "core/test_support.hpp"

#ifndef MCVO_BINARY
#define MCVO_BINARY "mcvo"
#endif

namespace mcvo {
namespace {
namespace fs = std::filesystem;

int run(const std::string& args, const fs::path& log) {
  const std::string cmd = std::string(MCVO_BINARY) + " " + args + " > '" + log.string() + "' 2>&1";
  return std::system(cmd.c_str());
}

nlohmann::json read_json(const fs::path& p) {
  std::ifstream f(p);
  return nlohmann::json::parse(f);
}

// A KITTI poses file: 12 numbers per line, the row-major 3x4 [R t].
std::vector<Eigen::Matrix4d> read_kitti_poses(const fs::path& p) {
  std::vector<Eigen::Matrix4d> out;
  std::ifstream f(p);
  std::string line;
  while (std::getline(f, line)) {
    std::istringstream ss(line);
    Eigen::Matrix4d T = Eigen::Matrix4d::Identity();
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 4; ++c) ss >> T(r, c);
    EXPECT_FALSE(ss.fail()) << p << ": " << line;
    out.push_back(T);
  }
  return out;
}

// The KITTI odometry devkit (evaluate_odometry.cpp), written out from its definition:
// trajectoryDistances on the ground truth, segments starting every step frames, the last frame
// the first whose distance exceeds start + len, pose_error = inv(inv(P_i) P_j) * inv(Q_i) Q_j,
// t_err = |t(pose_error)| / len, r_err = acos(clamp((tr R - 1) / 2)) / len, mean over all
// segments of all lengths.
struct Devkit {
  double t_err = 0, r_err = 0;
  int segments = 0;
};
Devkit devkit(const std::vector<Eigen::Matrix4d>& gt, const std::vector<Eigen::Matrix4d>& est,
              const std::vector<double>& lengths, int step = 10) {
  std::vector<double> dist = {0.0};
  for (size_t i = 1; i < gt.size(); ++i)
    dist.push_back(dist.back() + (gt[i].block<3, 1>(0, 3) - gt[i - 1].block<3, 1>(0, 3)).norm());
  Devkit d;
  for (size_t first = 0; first < gt.size(); first += step) {
    for (double len : lengths) {
      int last = -1;
      for (size_t i = first; i < dist.size(); ++i)
        if (dist[i] > dist[first] + len) {
          last = static_cast<int>(i);
          break;
        }
      if (last < 0) continue;
      const Eigen::Matrix4d dg = gt[first].inverse() * gt[last], de = est[first].inverse() * est[last];
      const Eigen::Matrix4d E = de.inverse() * dg;
      const double c = 0.5 * (E(0, 0) + E(1, 1) + E(2, 2) - 1.0);
      d.t_err += E.block<3, 1>(0, 3).norm() / len;
      d.r_err += std::acos(std::max(std::min(c, 1.0), -1.0)) / len;
      ++d.segments;
    }
  }
  if (d.segments > 0) {
    d.t_err /= d.segments;
    d.r_err /= d.segments;
  }
  return d;
}

// `mcvo run` on the real KITTI 06 frames writes poses.txt (left camera, one line per frame); the
// devkit's t_err on it against the dataset's own poses.txt equals `mcvo eval`'s. The sequence is
// 60 m long and the devkit's lengths (100..800 m) give no segment, so the devkit's algorithm runs
// unchanged on the lengths `mcvo eval` falls back to: 10 %, 20 %, ..., 80 % of the ground-truth
// path. Equality holds because the KITTI left camera sits at the body origin (same distances) and
// the relative-pose errors of camera and body differ by a fixed rotation (same norms and angles);
// the tolerance covers the 10 digits poses.txt is written with.
TEST(CliScoring, KittiPosesTxtScoredByTheDevkitEqualsEval) {
  const fs::path dataset = test::shared_dir() / "reference" / "kitti06_stereo_0-50";
  if (!fs::exists(dataset / "poses.txt")) GTEST_SKIP() << "no " << dataset;
  test::TempDir dir("mcvo-kitti-cli");
  const fs::path out = dir.path() / "run";
  ASSERT_EQ(run("run '" + dataset.string() + "' --out '" + out.string() + "' --quiet", dir.path() / "run.log"), 0)
      << test::read_text(dir.path() / "run.log");
  ASSERT_EQ(run("eval --gt '" + dataset.string() + "' --est '" + (out / "trajectory.tum").string() + "' --json '" +
                    (dir.path() / "eval.json").string() + "'",
                dir.path() / "eval.log"),
            0)
      << test::read_text(dir.path() / "eval.log");
  const auto gt = read_kitti_poses(dataset / "poses.txt");
  const auto est = read_kitti_poses(out / "poses.txt");
  ASSERT_EQ(gt.size(), 51u);
  ASSERT_EQ(est.size(), gt.size());  // one line per frame
  EXPECT_LT((est[0] - Eigen::Matrix4d::Identity()).norm(), 1e-9);  // world = first left camera
  const nlohmann::json j = read_json(dir.path() / "eval.json");
  ASSERT_EQ(j["frames"], 51);
  ASSERT_EQ(j["valid_frames"], 51);  // every frame tracked: poses.txt holds no repeated pose
  double path = 0;
  for (size_t i = 1; i < gt.size(); ++i) path += (gt[i].block<3, 1>(0, 3) - gt[i - 1].block<3, 1>(0, 3)).norm();
  std::vector<double> lengths;
  for (int p = 10; p <= 80; p += 10) lengths.push_back(p / 100.0 * path);
  EXPECT_EQ(devkit(gt, est, {100, 200, 300, 400, 500, 600, 700, 800}).segments, 0);
  const Devkit d = devkit(gt, est, lengths);
  ASSERT_GT(d.segments, 0);
  EXPECT_EQ(j["kitti_num_segments"], d.segments);
  EXPECT_TRUE(j["kitti_percent_fallback"].get<bool>());
  std::printf("KITTI 06 0-50: devkit on poses.txt t_err %.6f %% r_err %.6f deg/m (%d segments); mcvo eval %.6f %% "
              "%.6f deg/m\n",
              100 * d.t_err, d.r_err * 180 / M_PI, d.segments, j["kitti_t_err_pct"].get<double>(),
              j["kitti_r_err_deg_per_m"].get<double>());
  EXPECT_NEAR(100 * d.t_err, j["kitti_t_err_pct"].get<double>(), 1e-5);
  // r_err agrees to 0.3 % (measured), not to the last digit: KITTI's poses.txt rounds its rotation
  // matrices to 7 digits, so they are orthonormal only to ~1e-7; the devkit takes acos of their
  // raw trace, where a trace error of 1e-7 moves a segment's ~0.4 deg (7.7e-3 rad) angle by about
  // 1e-7 / sin(7.7e-3) = 1.3e-5 rad (0.2 %), while mcvo's reader projects them onto SO(3) first.
  // Bound: 1 %, about 3x the measured difference.
  EXPECT_NEAR(d.r_err * 180 / M_PI, j["kitti_r_err_deg_per_m"].get<double>(),
              0.01 * j["kitti_r_err_deg_per_m"].get<double>());
}

}  // namespace
}  // namespace mcvo
