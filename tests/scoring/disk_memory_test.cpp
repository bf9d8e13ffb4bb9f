// `mcvo render` -> `mcvo run` -> `mcvo eval` from disk, per lighting, and what the disk round trip
// changes against the in-memory e2e path (tests/e2e): the images, exposure times and the rig as
// the VO sees them. Thresholds are the measured figures with a margin of about 2x.
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>

#include "core/test_support.hpp"
#include "experiments/harness/evaluation.hpp"
#include "renderer/stream.hpp"
#include "sim/dataset.hpp"
#include "sim/scenario.hpp"
#include "vo/system.hpp"

#ifndef MCVO_BINARY
#define MCVO_BINARY "mcvo"
#endif

namespace mcvo {
namespace {
namespace fs = std::filesystem;

struct DiskCase {
  std::string lighting;
  double max_ate_m;
  double max_endpoint_pct;
};
std::ostream& operator<<(std::ostream& os, const DiskCase& c) { return os << c.lighting; }

int run(const std::string& args, const fs::path& log) {
  const std::string cmd = std::string(MCVO_BINARY) + " " + args + " > '" + log.string() + "' 2>&1";
  return std::system(cmd.c_str());
}

std::vector<std::string> scenario_sets(const std::string& lighting) {
  return {"lighting=" + lighting, "rig.width=320", "rig.height=240", "duration_s=4"};  // as tests/e2e
}

harness::EvalResult score(const Trajectory& gt, const Trajectory& est) {
  harness::EvalOptions o;
  o.align.method = harness::AlignMethod::kFirst;
  return harness::evaluate(gt, est, o);
}

Trajectory run_vo(const Rig& rig, const std::vector<MultiFrame>& frames) {
  vo::VoSystem system(rig, vo::load_vo_options("", {}));
  for (const auto& f : frames) system.process(f);
  system.finish();
  return system.trajectory();
}

class DiskRoundTrip : public ::testing::TestWithParam<DiskCase> {};

TEST_P(DiskRoundTrip, RenderRunEvalFromDisk) {
  const DiskCase& c = GetParam();
  const fs::path scenario_file = test::source_dir() / "experiments/scenarios/default.yaml";
  test::TempDir dir("mcvo-disk");
  const fs::path ds = dir.path() / "ds", out = dir.path() / "run", js = dir.path() / "eval.json";
  std::string sets;
  for (const auto& s : scenario_sets(c.lighting)) sets += " --set " + s;
  ASSERT_EQ(run("render '" + scenario_file.string() + "' --out '" + ds.string() + "'" + sets, dir.path() / "r.log"), 0)
      << test::read_text(dir.path() / "r.log");
  ASSERT_EQ(run("run '" + ds.string() + "' --out '" + out.string() + "' --quiet", dir.path() / "v.log"), 0)
      << test::read_text(dir.path() / "v.log");
  ASSERT_EQ(run("eval --gt '" + ds.string() + "' --est '" + (out / "trajectory.tum").string() + "' --frames '" +
                    (out / "frames.csv").string() + "' --align first --json '" + js.string() + "'",
                dir.path() / "e.log"),
            0)
      << test::read_text(dir.path() / "e.log");
  std::ifstream jf(js);
  const nlohmann::json j = nlohmann::json::parse(jf);

  // The same scenario in memory, and the dataset as the VO reads it.
  const Scenario scenario = load_scenario(scenario_file.string(), scenario_sets(c.lighting));
  renderer::RenderedStream stream(scenario);
  auto reader = DatasetReader::open(ds.string());
  ASSERT_EQ(reader->num_frames(), stream.num_frames());
  std::vector<MultiFrame> mem, disk;
  MultiFrame f;
  while (stream.next(&f)) mem.push_back(f);
  while (reader->next(&f)) disk.push_back(f);
  ASSERT_EQ(mem.size(), disk.size());
  size_t image_bytes_differ = 0;
  double max_exposure_diff = 0;
  for (size_t k = 0; k < mem.size(); ++k) {
    ASSERT_EQ(mem[k].t_ns, disk[k].t_ns);
    for (size_t i = 0; i < mem[k].cameras.size(); ++i) {
      image_bytes_differ += mem[k].cameras[i].image.data != disk[k].cameras[i].image.data;
      max_exposure_diff =
          std::max(max_exposure_diff, std::abs(mem[k].cameras[i].exposure_s - disk[k].cameras[i].exposure_s));
    }
  }
  // The dataset carries the renderer's images and exposure times exactly.
  EXPECT_EQ(image_bytes_differ, 0u);
  EXPECT_EQ(max_exposure_diff, 0.0);
  // The rig does not: T_body_cam goes through sensor.yaml's 4x4 matrix (SE3 -> R -> text -> R ->
  // quaternion), which changes last bits of the rotation.
  double max_T_diff = 0;
  const Rig& rm = stream.rig();
  const Rig& rd = reader->rig();
  ASSERT_EQ(rm.size(), rd.size());
  for (int i = 0; i < rm.size(); ++i)
    max_T_diff = std::max(max_T_diff, (rm.cameras[i].T_body_cam.matrix() - rd.cameras[i].T_body_cam.matrix())
                                          .cwiseAbs()
                                          .maxCoeff());

  // The VO on the in-memory frames with either rig: the disk rig reproduces the disk run.
  const Trajectory t_mem = run_vo(rm, mem);
  const Trajectory t_mem_disk_rig = run_vo(rd, mem);
  const harness::EvalResult e_mem = score(stream.ground_truth(), t_mem);
  const harness::EvalResult e_mix = score(stream.ground_truth(), t_mem_disk_rig);
  std::printf("disk %s: frames %d, valid %d, resets %d, ATE %.4f m, end-point %.3f %% | memory ATE %.4f m, "
              "end-point %.3f %% | memory frames + disk rig ATE %.4f m, end-point %.3f %% | images differing %zu, "
              "max exposure diff %g s, max T_body_cam diff %g\n",
              c.lighting.c_str(), j["frames"].get<int>(), j["valid_frames"].get<int>(), j["resets"].get<int>(),
              j["ate_trans_rmse_m"].get<double>(), j["endpoint_drift_pct"].get<double>(), e_mem.ate.trans_m.rmse,
              e_mem.endpoint.pct, e_mix.ate.trans_m.rmse, e_mix.endpoint.pct, image_bytes_differ, max_exposure_diff,
              max_T_diff);

  // Images and exposures are equal, so the VO's input differs from the in-memory one only in
  // the rig: the in-memory frames with the rig read from disk give the disk run's figures.
  EXPECT_LE(max_T_diff, 1e-15);  // measured 2.2e-16: one ulp of a rotation entry
  EXPECT_NEAR(e_mix.ate.trans_m.rmse, j["ate_trans_rmse_m"].get<double>(), 1e-6);
  EXPECT_NEAR(e_mix.endpoint.pct, j["endpoint_drift_pct"].get<double>(), 1e-4);

  EXPECT_EQ(j["resets"], 0);
  EXPECT_EQ(j["valid_frames"], j["frames"]);  // every frame tracked
  EXPECT_LE(j["ate_trans_rmse_m"].get<double>(), c.max_ate_m);
  EXPECT_LE(j["endpoint_drift_pct"].get<double>(), c.max_endpoint_pct);
}

INSTANTIATE_TEST_SUITE_P(Lighting, DiskRoundTrip,
                         // Measured (320x240, 4 s, 80 frames, every frame tracked, no reset), from disk
                         // / in memory, ATE m and end-point %: day 0.0662 / 0.672 and 0.0659 / 0.669,
                         // nir 0.0781 / 0.431 and 0.0774 / 0.420, unlit 0.0495 / 0.431 and 0.0552 / 0.438;
                         // a build of an hour earlier (other VO changes) gave day 0.0677 / 0.687, nir
                         // 0.0629 / 0.349, unlit 0.0422 / 0.361 from disk. Bounds about twice the larger.
                         ::testing::Values(DiskCase{"day", 0.14, 1.4}, DiskCase{"nir", 0.16, 0.9},
                                           DiskCase{"unlit", 0.11, 0.9}),
                         [](const auto& info) { return info.param.lighting; });

}  // namespace
}  // namespace mcvo
