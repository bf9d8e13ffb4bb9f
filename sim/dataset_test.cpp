#include "sim/dataset.hpp"

#include <gtest/gtest.h>

#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>

#include "core/error.hpp"
#include "core/test_support.hpp"
#include "sim/image_io.hpp"
#include "sim/scenario.hpp"

namespace mcvo {
namespace {
namespace fs = std::filesystem;
using test::expect_input_error;

// Two pinhole stereo cameras and one fisheye, small images.
Rig test_rig() {
  RigOptions o;
  o.preset = "stereo";
  o.width = 64, o.height = 48;
  Rig rig = make_rig(o);
  o.preset = "ring-1";
  o.model = "kannala-brandt";
  o.hfov_deg = 180;
  o.kb_coeffs = {0.01, -0.002, 0, 0};
  RigCamera fish = make_rig(o).cameras[0];
  fish.name = "cam2";
  fish.T_body_cam = SE3(Quat(Eigen::AngleAxisd(M_PI, Vec3::UnitZ())) * fish.T_body_cam.quat(), Vec3(-0.4, 0, 1.5));
  rig.cameras.push_back(fish);
  return rig;
}

MultiFrame test_frame(const Rig& rig, int k, bool depth) {
  MultiFrame f;
  f.t_ns = 50'000'000LL * k;
  for (int i = 0; i < rig.size(); ++i) {
    CameraImage ci;
    ci.image = Image8(rig.cameras[i].camera.width(), rig.cameras[i].camera.height());
    for (int y = 0; y < ci.image.height; ++y)
      for (int x = 0; x < ci.image.width; ++x) ci.image.at(x, y) = static_cast<uint8_t>((x * 7 + y * 3 + k * 11 + i * 50) & 255);
    ci.exposure_s = 0.001 * (k + 1) + 0.0001 * i;
    if (depth) {
      ImageF d(ci.image.width, ci.image.height);
      for (size_t p = 0; p < d.data.size(); ++p) d.data[p] = 1.0f + 0.001f * static_cast<float>(p) + 0.25f * k;
      ci.depth_m = d;
    }
    f.cameras.push_back(ci);
  }
  return f;
}

// Writes a 3-frame dataset at dir and returns the ground truth it stored.
Trajectory write_test_dataset(const fs::path& dir, const Rig& rig, bool depth = true) {
  const Scenario sc = load_scenario("", {"lighting=nir", "duration_s=0.15"});
  const ScriptedTrajectory traj(sc.trajectory);
  DatasetWriter w(dir.string(), rig, sc.resolved_yaml);
  std::vector<int64_t> times;
  for (int k = 0; k < 3; ++k) {
    w.write_frame(test_frame(rig, k, depth));
    times.push_back(50'000'000LL * k);
  }
  const Trajectory gt = sample_ground_truth(traj, times);
  w.finish(gt, sample_velocities(traj, times), simulate_mocap(traj, sc.mocap, sc.duration_ns(), sc.seed));
  return gt;
}

TEST(Dataset, WriteReadRoundTrip) {
  test::TempDir tmp("sim-ds");
  const fs::path dir = tmp.path() / "seq";
  Rig rig = test_rig();
  rig.cameras[1].photometric = {0.75, 2.2};  // one calibrated camera; the others keep the identity
  rig.illuminators = {{Vec3(0.4, 0.1, 1.3), Vec3(1, 0, -0.1).normalized(), 60, std::cos(0.5), std::cos(1.0)},
                      {Vec3(0, 0, 2), Vec3::UnitX(), 5, -1, -1}};
  const Trajectory gt = write_test_dataset(dir, rig);
  for (const char* f : {"mav0/cam0/data.csv", "mav0/cam2/sensor.yaml", "mav0/cam1/exposures.csv", "camchain.yaml",
                        "scenario.yaml", "groundtruth.tum", "mocap.tum", "mav0/state_groundtruth_estimate0/data.csv",
                        "mav0/cam1/data/50000000.png", "mav0/cam2/depth/100000000.exr"})
    EXPECT_TRUE(fs::exists(dir / f)) << f;
  EXPECT_EQ(test::read_text(dir / "mav0/cam0/data.csv").substr(0, 25), "#timestamp [ns],filename\n");

  auto r = DatasetReader::open(dir.string());
  EXPECT_EQ(r->format(), "euroc");
  ASSERT_EQ(r->num_frames(), 3);
  ASSERT_EQ(r->rig().size(), 3);
  EXPECT_DOUBLE_EQ(r->rig().rate_hz, rig.rate_hz);
  EXPECT_EQ(r->lighting(), "nir");
  for (int i = 0; i < 3; ++i) {
    const RigCamera &a = rig.cameras[i], &b = r->rig().cameras[i];
    EXPECT_EQ(b.name, a.name);
    EXPECT_EQ(b.camera.model_name(), a.camera.model_name());
    EXPECT_EQ(b.camera.intrinsics(), a.camera.intrinsics());
    EXPECT_EQ(b.camera.distortion(), a.camera.distortion());
    EXPECT_EQ(b.camera.width(), a.camera.width());
    EXPECT_LT((b.T_body_cam.matrix() - a.T_body_cam.matrix()).norm(), 1e-12) << i;
    EXPECT_EQ(b.stereo_partner, a.stereo_partner);
    EXPECT_EQ(b.photometric.vignetting, a.photometric.vignetting) << i;
    EXPECT_EQ(b.photometric.gamma, a.photometric.gamma) << i;
  }
  ASSERT_EQ(r->rig().illuminators.size(), 2u);
  for (size_t k = 0; k < 2; ++k) {
    const Illuminator &a = rig.illuminators[k], &b = r->rig().illuminators[k];
    EXPECT_EQ(b.position_body, a.position_body);
    EXPECT_LT((b.axis_body - a.axis_body).norm(), 1e-15);
    EXPECT_EQ(b.intensity_w_sr, a.intensity_w_sr);
    EXPECT_EQ(b.cos_inner, a.cos_inner);
    EXPECT_EQ(b.cos_outer, a.cos_outer);
  }
  const auto& kb_in = std::get<KannalaBrandt>(rig.cameras[2].camera.model());
  const auto& kb_out = std::get<KannalaBrandt>(r->rig().cameras[2].camera.model());
  EXPECT_DOUBLE_EQ(kb_out.max_theta, kb_in.max_theta);
  MultiFrame f;
  for (int k = 0; k < 3; ++k) {
    ASSERT_TRUE(r->next(&f));
    const MultiFrame want = test_frame(rig, k, true);
    EXPECT_EQ(f.t_ns, want.t_ns);
    for (int i = 0; i < 3; ++i) {
      EXPECT_EQ(f.cameras[i].image.data, want.cameras[i].image.data) << k << " " << i;
      EXPECT_DOUBLE_EQ(f.cameras[i].exposure_s, want.cameras[i].exposure_s);
      ASSERT_TRUE(f.cameras[i].depth_m.has_value());
      EXPECT_EQ(f.cameras[i].depth_m->data, want.cameras[i].depth_m->data);
    }
  }
  EXPECT_FALSE(r->next(&f));
  ASSERT_TRUE(r->ground_truth().has_value());
  ASSERT_EQ(r->ground_truth()->size(), gt.size());
  for (size_t k = 0; k < gt.size(); ++k) {
    EXPECT_EQ((*r->ground_truth())[k].t_ns, gt[k].t_ns);
    EXPECT_LT(((*r->ground_truth())[k].T_world_body.matrix() - gt[k].T_world_body.matrix()).norm(), 1e-6);
  }
  EXPECT_NE(r->ground_truth_path().find("state_groundtruth_estimate0"), std::string::npos);
  ASSERT_TRUE(r->mocap().has_value());
  EXPECT_EQ(r->mocap()->size(), 18u);  // 0.15 s at 120 Hz
  // The copied scenario reproduces the scenario.
  EXPECT_EQ(load_scenario_string(r->scenario_yaml(), "copy").resolved_yaml, r->scenario_yaml());
}

TEST(Dataset, InterruptedWriterLeavesNoFinalDirectory) {
  test::TempDir tmp("sim-ds");
  const fs::path dir = tmp.path() / "seq";
  const Rig rig = test_rig();
  fs::path staging;
  {
    DatasetWriter w(dir.string(), rig, "lighting: day\n");
    w.write_frame(test_frame(rig, 0, false));
    staging = w.staging_path();
    EXPECT_TRUE(fs::exists(staging));
    EXPECT_FALSE(fs::exists(dir));  // nothing at the final path while writing
  }  // destroyed without finish(), as when an exception unwinds the render
  EXPECT_FALSE(fs::exists(dir));
  EXPECT_FALSE(fs::exists(staging));
  expect_input_error([&] { DatasetReader::open(dir.string()); }, {dir.string(), "not found"});
}

TEST(Dataset, KilledWriterLeavesNoFinalDirectoryAndOldDatasetSurvives) {
  test::TempDir tmp("sim-ds");
  const fs::path dir = tmp.path() / "seq";
  const Rig rig = test_rig();
  write_test_dataset(dir, rig, false);  // an older, complete dataset
  const pid_t pid = fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    // A process that dies mid-write: no destructors, no finish().
    DatasetWriter w(dir.string(), rig, "lighting: unlit\n");
    w.write_frame(test_frame(rig, 0, false));
    _exit(0);
  }
  int status = 0;
  waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFEXITED(status));
  // The old dataset is intact and still opens; the dead run left only a hidden partial folder.
  EXPECT_EQ(DatasetReader::open(dir.string())->lighting(), "nir");
  int partial = 0;
  for (const auto& e : fs::directory_iterator(tmp.path())) {
    const std::string name = e.path().filename().string();
    if (name != "seq") {
      EXPECT_EQ(name.rfind(".seq.partial", 0), 0u) << name;
      ++partial;
    }
  }
  EXPECT_EQ(partial, 1);
}

TEST(Dataset, BadPhotometricCalibrationNamesFileLineAndKey) {
  test::TempDir tmp("sim-ds");
  const fs::path dir = tmp.path() / "seq";
  write_test_dataset(dir, test_rig(), false);
  const fs::path yaml = dir / "mav0/cam1/sensor.yaml";
  const std::string text = test::read_text(yaml);
  ASSERT_NE(text.find("vignetting_cos4: 0\n"), std::string::npos);
  std::string bad = text;
  bad.replace(bad.find("vignetting_cos4: 0\n"), 19, "vignetting_cos4: 1.5\n");
  test::write_text(yaml, bad);
  expect_input_error([&] { DatasetReader::open(dir.string()); }, {"cam1/sensor.yaml", "vignetting_cos4", "[0, 1]"});
  bad = text;
  bad.replace(bad.find("response_gamma: 1\n"), 18, "response_gamma: fast\n");
  test::write_text(yaml, bad);
  expect_input_error([&] { DatasetReader::open(dir.string()); }, {"cam1/sensor.yaml", "response_gamma", "[0.2, 5]"});
}

TEST(Dataset, BadIlluminatorsNameFileLineAndKey) {
  test::TempDir tmp("sim-ds");
  const fs::path dir = tmp.path() / "seq";
  write_test_dataset(dir, test_rig(), false);
  const fs::path yaml = dir / "mav0/body.yaml";
  EXPECT_NE(test::read_text(yaml).find("illuminators: []"), std::string::npos);
  EXPECT_TRUE(DatasetReader::open(dir.string())->rig().illuminators.empty());
  test::write_text(yaml, "comment: x\nilluminators:\n  - position: [0, 0, 1]\n    axis: [1, 0, 0]\n"
                         "    intensity_w_sr: 5\n    cos_inner: 0.9\n");
  expect_input_error([&] { DatasetReader::open(dir.string()); }, {"body.yaml:3", "illuminators[0].cos_outer"});
  test::write_text(yaml, "illuminators:\n  - position: [0, 0]\n    axis: [1, 0, 0]\n");
  expect_input_error([&] { DatasetReader::open(dir.string()); }, {"body.yaml", "position", "3 numbers"});
  test::write_text(yaml, "illuminators:\n  - {position: [0, 0, 1], axis: [1, 0, 0], intensity_w_sr: 5, "
                         "cos_inner: 0.5, cos_outer: 0.9}\n");
  expect_input_error([&] { DatasetReader::open(dir.string()); },
                     {"body.yaml:2", "illuminators[0].cos_outer", "cos_outer < cos_inner"});
  test::write_text(yaml, "illuminators:\n  - {position: [0, 0, 1], axis: [1, 0, 0], intensity_w_sr: -5, "
                         "cos_inner: 0.9, cos_outer: 0.5}\n");
  expect_input_error([&] { DatasetReader::open(dir.string()); }, {"body.yaml:2", "illuminators[0].intensity_w_sr"});
}

TEST(Dataset, MismatchedCamerasNameTheFile) {
  test::TempDir tmp("sim-ds");
  const fs::path dir = tmp.path() / "seq";
  const Rig rig = test_rig();
  write_test_dataset(dir, rig, false);
  // Drop the last line of cam1's list.
  const fs::path csv = dir / "mav0/cam1/data.csv";
  std::string text = test::read_text(csv);
  text = text.substr(0, text.rfind("100000000,"));
  test::write_text(csv, text);
  expect_input_error([&] { DatasetReader::open(dir.string()); }, {"cam1/data.csv", "2 images", "cam0/data.csv"});
  // A differing timestamp.
  test::write_text(csv, "#timestamp [ns],filename\n0,0.png\n50000001,50000000.png\n100000000,100000000.png\n");
  expect_input_error([&] { DatasetReader::open(dir.string()); }, {"cam1/data.csv", "50000001"});
  // A missing image.
  test::write_text(csv, "#timestamp [ns],filename\n0,0.png\n50000000,50000000.png\n100000000,100000000.png\n");
  fs::remove(dir / "mav0/cam2/data/50000000.png");
  expect_input_error([&] { DatasetReader::open(dir.string()); }, {"cam2/data/50000000.png", "missing"});
}

TEST(Dataset, EurocSensorYamlAndRadtan) {
  test::TempDir tmp("sim-ds");
  const fs::path dir = tmp.path() / "euroc";
  // As the real EuRoC files are written (cam0 of MH_01), but with a tiny image.
  const std::string sensor =
      "# General sensor definitions.\nsensor_type: camera\ncomment: VI-Sensor cam0 (MT9M034)\n\n"
      "# Sensor extrinsics wrt. the body-frame.\nT_BS:\n  cols: 4\n  rows: 4\n"
      "  data: [0.0148655429818, -0.999880929698, 0.00414029679422, -0.0216401454975,\n"
      "         0.999557249008, 0.0149672133247, 0.025715529948, -0.064676986768,\n"
      "        -0.0257744366974, 0.00375618835797, 0.999660727178, 0.00981073058949,\n"
      "         0.0, 0.0, 0.0, 1.0]\n\n"
      "# Camera specific definitions.\nrate_hz: 20\nresolution: [16, 8]\ncamera_model: pinhole\n"
      "intrinsics: [458.654, 457.296, 367.215, 248.375] #fu, fv, cu, cv\n"
      "distortion_model: radial-tangential\n";
  for (int i = 0; i < 2; ++i) {
    const fs::path cam = dir / ("mav0/cam" + std::to_string(i));
    test::write_text(cam / "sensor.yaml", sensor + "distortion_coefficients: [0.0, 0.0, 0.0, 0.0]\n");
    test::write_text(cam / "data.csv", "#timestamp [ns],filename\n1403636579763555584,1403636579763555584.png\n");
    fs::create_directories(cam / "data");
    write_png8((cam / "data/1403636579763555584.png").string(), Image8(16, 8, 100));
  }
  auto r = DatasetReader::open(dir.string());
  ASSERT_EQ(r->rig().size(), 2);
  EXPECT_EQ(r->rig().cameras[0].camera.model_name(), "pinhole");  // zero radtan = pinhole
  EXPECT_EQ(r->rig().cameras[0].stereo_partner, 1);
  EXPECT_NEAR(r->rig().cameras[0].T_body_cam.translation().x(), -0.0216401454975, 1e-12);
  EXPECT_EQ(r->timestamps()[0], 1403636579763555584LL);
  EXPECT_FALSE(r->ground_truth().has_value());
  EXPECT_EQ(r->lighting(), "");
  test::write_text(dir / "mav0/cam1/sensor.yaml",
                   sensor + "distortion_coefficients: [-0.28340811, 0.07395907, 0.00019359, 1.76187114e-05]\n");
  expect_input_error([&] { DatasetReader::open(dir.string()); },
                     {"cam1/sensor.yaml:19", "distortion_model", "radial-tangential", "rectify"});
  std::string bad = sensor;
  bad.replace(bad.find("0.0148655429818"), 15, "0.5148655429818");
  test::write_text(dir / "mav0/cam1/sensor.yaml", bad + "distortion_coefficients: [0, 0, 0, 0]\n");
  expect_input_error([&] { DatasetReader::open(dir.string()); }, {"cam1/sensor.yaml:6", "T_BS", "rotation"});
}

TEST(Dataset, KittiReferenceSequence) {
  const fs::path dir = test::shared_dir() / "reference/kitti06_stereo_0-50";
  if (!fs::exists(dir)) GTEST_SKIP() << "no " << dir;
  auto r = DatasetReader::open(dir.string());
  EXPECT_EQ(r->format(), "kitti");
  ASSERT_EQ(r->num_frames(), 51);
  ASSERT_EQ(r->rig().size(), 2);
  const RigCamera &c0 = r->rig().cameras[0], &c1 = r->rig().cameras[1];
  EXPECT_NEAR((c1.T_body_cam.translation() - c0.T_body_cam.translation()).norm(), 379.8145 / 707.0912, 1e-9);
  EXPECT_NEAR(c1.T_body_cam.translation().y(), -0.537, 0.001);  // right camera: body -y
  EXPECT_EQ(c0.camera.intrinsics(), Vec4(707.0912, 707.0912, 601.8873, 183.1104));
  EXPECT_EQ(c0.camera.width(), 1226);
  EXPECT_EQ(c0.stereo_partner, 1);
  EXPECT_DOUBLE_EQ(r->rig().rate_hz, 10.0);
  EXPECT_EQ(r->timestamps()[50], 5'000'000'000LL);
  ASSERT_TRUE(r->ground_truth().has_value());
  const Trajectory& gt = *r->ground_truth();
  ASSERT_EQ(gt.size(), 51u);
  EXPECT_LT(gt[0].T_world_body.log().norm(), 1e-6);
  // The car drives ~60 m forward: body x, on a nearly level road (z up small).
  const Vec3 end = gt[50].T_world_body.translation();
  EXPECT_GT(end.x(), 50);
  EXPECT_LT(std::abs(end.z()), 0.05 * end.x());
  // Body z stays up along the sequence.
  EXPECT_GT(gt[50].T_world_body.rotation()(2, 2), 0.99);
  MultiFrame f;
  ASSERT_TRUE(r->next(&f));
  EXPECT_EQ(f.cameras.size(), 2u);
  EXPECT_EQ(f.cameras[1].image.width, 1226);
  EXPECT_EQ(f.cameras[1].image.height, 370);
}

TEST(Dataset, KittiMismatchNamesTheFolder) {
  test::TempDir tmp("sim-kitti");
  const fs::path dir = tmp.path();
  test::write_text(dir / "calib.txt",
                   "P0: 100 0 32 0 0 100 24 0 0 0 1 0\nP1: 100 0 32 -50 0 100 24 0 0 0 1 0\n"
                   "P2: 100 0 32 0 0 100 24 0 0 0 1 0\nTr: 1 0 0 0 0 1 0 0 0 0 1 0\n");
  fs::create_directories(dir / "image_0");
  fs::create_directories(dir / "image_1");
  for (int k = 0; k < 3; ++k) {
    char name[16];
    std::snprintf(name, sizeof name, "%06d.png", k);
    write_png8((dir / "image_0" / name).string(), Image8(64, 48, 10));
    if (k < 2) write_png8((dir / "image_1" / name).string(), Image8(64, 48, 10));
  }
  expect_input_error([&] { DatasetReader::open(dir.string()); }, {"image_1", "2 images", "3"});
  write_png8((dir / "image_1/000002.png").string(), Image8(64, 48, 10));
  test::write_text(dir / "times.txt", "0.0\n0.05\n0.1\n");
  auto r = DatasetReader::open(dir.string());
  EXPECT_NEAR((r->rig().cameras[1].T_body_cam.translation()).norm(), 0.5, 1e-12);
  EXPECT_NEAR(r->rig().rate_hz, 20.0, 1e-9);
  EXPECT_EQ(r->timestamps()[2], 100'000'000);
  test::write_text(dir / "times.txt", "0.0\n0.05\n");
  expect_input_error([&] { DatasetReader::open(dir.string()); }, {"times.txt", "2 times"});
}

// The dataset of write_test_dataset with cam0's exposures.csv replaced by `text`.
void expect_exposures_refused(const std::string& text, std::initializer_list<std::string> fragments) {
  test::TempDir tmp("sim-ds");
  const fs::path dir = tmp.path() / "seq";
  write_test_dataset(dir, test_rig(), false);
  test::write_text(dir / "mav0/cam0/exposures.csv", text);
  expect_input_error([&] { DatasetReader::open(dir.string()); }, fragments);
}

TEST(Dataset, ExposuresMustCoverEveryImageExactlyOnce) {
  const std::string head = "#timestamp [ns],exposure [s]\n";
  expect_exposures_refused(head + "0,0.001\n50000000,0.002\n", {"cam0/exposures.csv", "100000000", "data.csv line"});
  expect_exposures_refused(head + "0,0.001\n50000000,0.002\n100000000,0.003\n7,0.004\n",
                           {"cam0/exposures.csv:5", "timestamp", "7"});
  expect_exposures_refused(head + "0,0.001\n0,0.001\n50000000,0.002\n100000000,0.003\n",
                           {"cam0/exposures.csv:3", "line 2 already"});
}

TEST(Dataset, ExposuresMustBeFiniteAndNotNegative) {
  const std::string head = "#timestamp [ns],exposure [s]\n", rest = "50000000,0.002\n100000000,0.003\n";
  expect_exposures_refused(head + "0,nan\n" + rest, {"cam0/exposures.csv:2", "exposure", "nan"});
  expect_exposures_refused(head + "0,-5\n" + rest, {"cam0/exposures.csv:2", "exposure", "-5"});
  expect_exposures_refused(head + "0,1e999\n" + rest, {"cam0/exposures.csv:2", "exposure", "1e999"});
  expect_exposures_refused(head + "0,fast\n" + rest, {"cam0/exposures.csv:2", "exposure"});
}

TEST(Dataset, ExposuresReadBackWhenComplete) {
  test::TempDir tmp("sim-ds");
  const fs::path dir = tmp.path() / "seq";
  write_test_dataset(dir, test_rig(), false);
  MultiFrame f;
  auto r = DatasetReader::open(dir.string());
  r->read_frame(2, &f);
  EXPECT_DOUBLE_EQ(f.cameras[1].exposure_s, 0.003 + 0.0001);
}

TEST(Dataset, SensorYamlResolutionErrorNamesItsOwnLineAndKey) {
  test::TempDir tmp("sim-ds");
  const fs::path dir = tmp.path() / "seq";
  write_test_dataset(dir, test_rig(), false);
  const fs::path yaml = dir / "mav0/cam1/sensor.yaml";
  std::string text = test::read_text(yaml);
  const size_t at = text.find("resolution: [64, 48]");
  ASSERT_NE(at, std::string::npos);
  const int line = 1 + static_cast<int>(std::count(text.begin(), text.begin() + at, '\n'));
  text.replace(at, 20, "resolution: [0, 0]");
  test::write_text(yaml, text);
  expect_input_error([&] { DatasetReader::open(dir.string()); },
                     {"cam1/sensor.yaml:" + std::to_string(line) + ":", "key 'resolution'", "[8, 16384]"});
}

TEST(Dataset, SensorYamlScalarsThatAreNotNumbersNameTheKey) {
  test::TempDir tmp("sim-ds");
  const fs::path dir = tmp.path() / "seq";
  write_test_dataset(dir, test_rig(), false);
  const fs::path yaml = dir / "mav0/cam0/sensor.yaml";
  const std::string text = test::read_text(yaml);
  test::write_text(yaml, text + "rate_hz: fast\n");  // also a duplicate key: that is named first
  expect_input_error([&] { DatasetReader::open(dir.string()); }, {"cam0/sensor.yaml", "rate_hz", "duplicate"});
  std::string bad = text;
  bad.replace(bad.find("stereo_partner: 1"), 17, "stereo_partner: x");
  test::write_text(yaml, bad);
  expect_input_error([&] { DatasetReader::open(dir.string()); }, {"cam0/sensor.yaml", "stereo_partner"});
  bad = text;
  bad.replace(bad.find("camera_model: pinhole"), 21, "camera_model: [a]");
  test::write_text(yaml, bad);  // was read as the default, pinhole
  expect_input_error([&] { DatasetReader::open(dir.string()); }, {"cam0/sensor.yaml", "camera_model", "single value"});
}

TEST(Dataset, DirectoryInPlaceOfAFileIsNamed) {
  test::TempDir tmp("sim-ds");
  const fs::path dir = tmp.path() / "seq";
  write_test_dataset(dir, test_rig(), false);
  fs::remove(dir / "mav0/cam0/sensor.yaml");
  fs::create_directories(dir / "mav0/cam0/sensor.yaml");
  expect_input_error([&] { DatasetReader::open(dir.string()); }, {"cam0/sensor.yaml", "directory"});
}

// crc32 (PNG's polynomial), for hand-made PNG chunks.
uint32_t png_crc(const std::string& bytes) {
  uint32_t c = 0xFFFFFFFFu;
  for (unsigned char b : bytes) {
    c ^= b;
    for (int k = 0; k < 8; ++k) c = (c >> 1) ^ (0xEDB88320u & (0u - (c & 1u)));
  }
  return c ^ 0xFFFFFFFFu;
}
std::string be32(uint32_t v) {
  return {static_cast<char>(v >> 24), static_cast<char>(v >> 16), static_cast<char>(v >> 8), static_cast<char>(v)};
}
std::string png_chunk(const std::string& type, const std::string& data) {
  return be32(static_cast<uint32_t>(data.size())) + type + data + be32(png_crc(type + data));
}
// A valid PNG header claiming w x h 8-bit grey pixels, with no image data worth the name.
std::string png_claiming(uint32_t w, uint32_t h) {
  const std::string ihdr = be32(w) + be32(h) + std::string("\x08\x00\x00\x00\x00", 5);
  return std::string("\x89PNG\r\n\x1a\n", 8) + png_chunk("IHDR", ihdr) + png_chunk("IDAT", std::string(60, '\0')) +
         png_chunk("IEND", "");
}

TEST(Dataset, HugeImageHeaderIsRefusedBeforeDecoding) {
  test::TempDir tmp("sim-ds");
  const fs::path dir = tmp.path() / "seq";
  write_test_dataset(dir, test_rig(), false);
  const fs::path png = dir / "mav0/cam1/data/50000000.png";
  test::write_text(png, png_claiming(1000000, 1000000));
  auto r = DatasetReader::open(dir.string());
  MultiFrame f;
  expect_input_error([&] { r->read_frame(1, &f); }, {"cam1/data/50000000.png", "1000000x1000000", "cam1/sensor.yaml"});
  // Read alone (no calibration to compare with), the header is refused too.
  expect_input_error([&] { read_image8(png.string()); }, {"50000000.png", "1000000x1000000"});
}

TEST(Dataset, CorruptPngIsOneCleanErrorWithoutLibpngNoise) {
  test::TempDir tmp("sim-png");
  // A 32x24 PNG whose image data fails its CRC: libpng prints "libpng error: IDAT: CRC error".
  std::string raw;
  for (int y = 0; y < 24; ++y) raw += std::string(1, '\0') + std::string(32, '\x80');
  std::string idat = png_chunk("IDAT", std::string("\x78\x01", 2) + raw);  // not even valid zlib: still an error
  idat.replace(idat.size() - 4, 4, std::string(4, '\0'));
  const std::string ihdr = be32(32) + be32(24) + std::string("\x08\x00\x00\x00\x00", 5);
  const fs::path png = tmp.path() / "bad.png";
  test::write_text(png, std::string("\x89PNG\r\n\x1a\n", 8) + png_chunk("IHDR", ihdr) + idat + png_chunk("IEND", ""));
  // Capture what reaches file descriptor 2 while the image is read.
  const fs::path err = tmp.path() / "stderr.txt";
  std::fflush(stderr);
  const int saved = ::dup(2);
  const int fd = ::open(err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  ASSERT_GE(fd, 0);
  ::dup2(fd, 2);
  ::close(fd);
  std::string message;
  try {
    read_image8(png.string());
  } catch (const InputError& e) {
    message = e.what();
  }
  std::fflush(stderr);
  ::dup2(saved, 2);
  ::close(saved);
  EXPECT_NE(message.find("bad.png"), std::string::npos) << message;
  EXPECT_EQ(message.find('\n'), std::string::npos) << message;
  EXPECT_EQ(test::read_text(err), "");
}

TEST(Dataset, KittiCalibrationNamesTheMissingMatrix) {
  test::TempDir tmp("sim-kitti");
  const fs::path dir = tmp.path();
  fs::create_directories(dir / "image_0");
  fs::create_directories(dir / "image_1");
  write_png8((dir / "image_0/000000.png").string(), Image8(64, 48, 10));
  write_png8((dir / "image_1/000000.png").string(), Image8(64, 48, 10));
  test::write_text(dir / "calib.txt", "P0: 100 0 32 0 0 100 24 0 0 0 1 0\nP2: 100 0 32 0 0 100 24 0 0 0 1 0\n");
  expect_input_error([&] { DatasetReader::open(dir.string()); }, {"calib.txt", "key 'P1'", "P1 is not given"});
  test::write_text(dir / "calib.txt", "P0: 100 0 32 0 0 100 24 0 0 0 1 0\nP1: 100 0 32 -50 0 100 24 0 0 0 1 1e999\n");
  expect_input_error([&] { DatasetReader::open(dir.string()); }, {"calib.txt:2", "P1", "1e999"});
  test::write_text(dir / "calib.txt", "P0: 100 0 32 0 0 100 24 0 0 0 1 0\nP1: 100 0 32 -50 0 100 24 0 0 0 1 0\n");
  test::write_text(dir / "times.txt", "0.0\nsoon\n");
  write_png8((dir / "image_0/000001.png").string(), Image8(64, 48, 10));
  write_png8((dir / "image_1/000001.png").string(), Image8(64, 48, 10));
  expect_input_error([&] { DatasetReader::open(dir.string()); }, {"times.txt:2", "soon"});
  test::write_text(dir / "times.txt", "0.1\n0.0\n");
  expect_input_error([&] { DatasetReader::open(dir.string()); }, {"times.txt:2", "increase"});
}

}  // namespace
}  // namespace mcvo

// Regression found by fuzzing (tests/fuzz/regressions/fuzz_kitti-times_span_overflow): times.txt
// spanning -9e9 .. 9e9 s overflowed int64 nanoseconds while computing the frame rate.
namespace mcvo {
namespace {

TEST(Dataset, FuzzRegressionKittiTimesSpanDoesNotOverflow) {
  test::TempDir tmp("sim-kitti-span");
  const fs::path dir = tmp.path();
  test::write_text(dir / "calib.txt", "P0: 32 0 32 0 0 32 24 0 0 0 1 0\nP1: 32 0 32 -16 0 32 24 0 0 0 1 0\n");
  for (const char* side : {"image_0", "image_1"}) {
    fs::create_directories(dir / side);
    for (const char* name : {"000000.png", "000001.png", "000002.png"})
      write_png8((dir / side / name).string(), Image8(8, 8, 100));
  }
  test::write_text(dir / "times.txt", "-9e9\n0\n9e9\n");
  const auto r = DatasetReader::open(dir.string());
  EXPECT_NEAR(r->rig().rate_hz, 2.0 / 1.8e10, 1e-20);
  EXPECT_EQ(r->timestamps().back(), 9'000'000'000'000'000'000);
}

}  // namespace
}  // namespace mcvo
