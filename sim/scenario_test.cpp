#include "sim/scenario.hpp"

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>

#include "core/error.hpp"
#include "core/test_support.hpp"

namespace mcvo {
namespace {

using test::expect_input_error;

Scenario from_text(const std::string& text, const std::vector<std::string>& overrides = {}) {
  return load_scenario_string(text, "test.yaml", overrides);
}

TEST(Scenario, BuiltInDefaults) {
  const Scenario sc = load_scenario("");
  EXPECT_EQ(sc.file, "<defaults>");
  EXPECT_EQ(sc.rig.size(), 4);
  EXPECT_EQ(sc.lighting, "day");
  EXPECT_EQ(sc.trajectory.preset, "loop");
  EXPECT_EQ(sc.seed, 1u);
  const auto times = sc.frame_times_ns();
  ASSERT_EQ(times.size(), static_cast<size_t>(std::round(sc.duration_s * sc.rig.rate_hz)));
  EXPECT_EQ(times[0], 0);
  EXPECT_EQ(times[1], 50'000'000);
  EXPECT_TRUE(sc.renderer_sections.IsMap());
}

TEST(Scenario, ResolvedYamlReproducesTheScenario) {
  const Scenario a = load_scenario((test::source_dir() / "experiments/scenarios/default.yaml").string(),
                                   {"trajectory.speed_mps=7.25", "mocap.jitter_s=0.000123", "scene.block_m=80"});
  const Scenario b = from_text(a.resolved_yaml);
  EXPECT_EQ(a.resolved_yaml, b.resolved_yaml);
  EXPECT_DOUBLE_EQ(b.trajectory.speed_mps, 7.25);
  EXPECT_DOUBLE_EQ(b.mocap.jitter_s, 0.000123);
  EXPECT_EQ(b.renderer_sections["scene"]["block_m"].as<int>(), 80);
  // Every resolved value is written out, so the copy does not depend on code defaults.
  for (const KeyDoc& d : scenario_key_docs()) {
    if (d.key.find("[i]") != std::string::npos || d.key == "rig.cameras") continue;  // lists of maps
    EXPECT_NE(a.resolved_yaml.find(d.key.substr(d.key.rfind('.') + 1) + ":"), std::string::npos) << d.key;
  }
}

TEST(Scenario, OverridesChangeAnyKey) {
  const Scenario sc = load_scenario("", {"rig.preset=ring-3", "lighting=nir", "trajectory.preset=figure8",
                                         "dataset.write_depth=true", "duration_s=2.5"});
  EXPECT_EQ(sc.rig.size(), 3);
  EXPECT_EQ(sc.lighting, "nir");
  EXPECT_EQ(sc.trajectory.preset, "figure8");
  EXPECT_TRUE(sc.write_depth);
  EXPECT_EQ(sc.frame_times_ns().size(), 50u);
  expect_input_error([] { load_scenario("", {"rig.width"}); }, {"--set", "key.path=value"});
}

TEST(Scenario, MistakesNameFileLineAndKey) {
  expect_input_error([] { from_text("duration_s: 5\nrig:\n  widht: 640\n"); },
                     {"test.yaml:3", "rig.widht", "unknown key"});
  expect_input_error([] { from_text("rig:\n  width: wide\n"); }, {"test.yaml:2", "rig.width", "integer"});
  expect_input_error([] { from_text("trajectory:\n  speed_mps: 99\n"); }, {"test.yaml:2", "trajectory.speed_mps", "[0, 60]"});
  expect_input_error([] { from_text("lighting: dusk\n"); }, {"test.yaml:1", "lighting", "day|nir|unlit"});
  expect_input_error([] { from_text("rig:\n  preset: ring-40\n"); }, {"test.yaml:2", "rig.preset", "ring-N"});
  expect_input_error([] { from_text("rig:\n  cameras: []\n"); }, {"test.yaml:2", "rig.cameras", "at least one camera"});
  expect_input_error([] { from_text("trajectory:\n  corner_m: 60\n"); }, {"test.yaml:2", "trajectory.corner_m", "block_m / 2"});
  expect_input_error([] { from_text("trajectory:\n  preset: straight\n  length_m: 50\nduration_s: 20\n"); },
                     {"test.yaml:3", "trajectory.length_m", "lengthen"});
  expect_input_error([] { from_text("mocap:\n  rate_hz: 0\n"); }, {"test.yaml:2", "mocap.rate_hz"});
  expect_input_error([] { load_scenario("/nonexistent/scenario.yaml"); }, {"/nonexistent/scenario.yaml", "not found"});
  expect_input_error([] { from_text("trajectory:\n  preset: waypoints\n  waypoints:\n    - {xy: [0, 0]}\n"); },
                     {"trajectory.waypoints", "at least 2"});
  expect_input_error(
      [] {
        from_text("trajectory:\n  preset: waypoints\n  waypoints:\n    - {xy: [0, 0], t_s: 0}\n"
                  "    - {xy: [10, 0], t_s: 2}\n    - {xy: [20, 0]}\n");
      },
      {"test.yaml:6", "trajectory.waypoints[2].t_s", "every waypoint"});
  // --set values are checked the same way.
  expect_input_error([] { load_scenario("", {"rig.hfov_deg=500"}); }, {"--set", "rig.hfov_deg"});
}

TEST(Scenario, DuplicateKeyInAScenarioFileIsRefused) {
  test::TempDir tmp;
  const auto f = tmp.path() / "s.yaml";
  test::write_text(f, "duration_s: 2\nrig:\n  width: 64\n  height: 48\n  width: 96\n");
  test::expect_input_error([&] { load_scenario(f.string()); }, {"s.yaml:5", "rig.width", "duplicate"});
}

TEST(Scenario, DirectoryAsScenarioPathIsNamed) {
  test::TempDir tmp;
  test::expect_input_error([&] { load_scenario(tmp.str()); }, {tmp.str(), "directory"});
}

TEST(Scenario, LoopFollowsTheScenesStreetGrid) {
  EXPECT_DOUBLE_EQ(from_text("scene:\n  block_m: 100\n").trajectory.block_m, 100.0);
  EXPECT_DOUBLE_EQ(from_text("scene:\n  block_m: 100\ntrajectory:\n  block_m: 100\n").trajectory.block_m, 100.0);
  expect_input_error([] { from_text("scene:\n  block_m: 100\ntrajectory:\n  block_m: 80\n"); },
                     {"test.yaml:4", "trajectory.block_m", "scene.block_m = 100"});
}

TEST(Scenario, RendererSectionsAreKeptRaw) {
  const Scenario sc = from_text("scene:\n  anything: {nested: 3}\nrender:\n  spp: 4\n");
  EXPECT_EQ(sc.renderer_sections["scene"]["anything"]["nested"].as<int>(), 3);
  EXPECT_EQ(sc.renderer_sections["render"]["spp"].as<int>(), 4);
  EXPECT_FALSE(sc.renderer_sections["sensor"].IsDefined());
}

const char* kTwoCameras = R"(rig:
  rate_hz: 15
  cameras:
    - model: pinhole
      width: 320
      height: 240
      intrinsics: [200, 201, 159.5, 119.5]
      T_body_cam: [[0, 0, 1, 0.1], [-1, 0, 0, 0.2], [0, -1, 0, 1.5], [0, 0, 0, 1]]
      stereo_partner: 1
    - model: kannala-brandt
      name: fisheye
      width: 320
      height: 240
      intrinsics: [100, 100, 159.5, 119.5]
      distortion: [0.01, 0.0, 0.0, 0.0]
      max_theta_deg: 100
      xyz: [0.1, -0.3, 1.5]
      quaternion: [0.5, -0.5, 0.5, -0.5]
      stereo_partner: 0
)";

TEST(Scenario, ExplicitCameras) {
  const Scenario sc = from_text(kTwoCameras);
  ASSERT_EQ(sc.rig.size(), 2);
  EXPECT_DOUBLE_EQ(sc.rig.rate_hz, 15.0);
  EXPECT_EQ(sc.rig.cameras[0].name, "cam0");
  EXPECT_EQ(sc.rig.cameras[1].name, "fisheye");
  EXPECT_EQ(sc.rig.cameras[0].camera.intrinsics(), Vec4(200, 201, 159.5, 119.5));
  EXPECT_EQ(sc.rig.cameras[1].camera.model_name(), "kannala-brandt");
  EXPECT_LT((sc.rig.cameras[0].T_body_cam.translation() - Vec3(0.1, 0.2, 1.5)).norm(), 1e-12);
  // Camera z (optical axis) looks along body x.
  EXPECT_LT((sc.rig.cameras[0].T_body_cam.rotation().col(2) - Vec3(1, 0, 0)).norm(), 1e-12);
  EXPECT_LT((sc.rig.cameras[1].T_body_cam.rotation() - sc.rig.cameras[0].T_body_cam.rotation()).norm(), 1e-12);
  const Scenario again = from_text(sc.resolved_yaml);
  EXPECT_EQ(again.resolved_yaml, sc.resolved_yaml);
  EXPECT_LT((again.rig.cameras[1].T_body_cam.matrix() - sc.rig.cameras[1].T_body_cam.matrix()).norm(), 1e-15);
}

TEST(Scenario, TransformAsSixteenNumbers) {
  std::string text = kTwoCameras;
  const std::string nested = "[[0, 0, 1, 0.1], [-1, 0, 0, 0.2], [0, -1, 0, 1.5], [0, 0, 0, 1]]";
  text.replace(text.find(nested), nested.size(), "[0, 0, 1, 0.1, -1, 0, 0, 0.2, 0, -1, 0, 1.5, 0, 0, 0, 1]");
  const Scenario sc = from_text(text);
  EXPECT_LT((sc.rig.cameras[0].T_body_cam.translation() - Vec3(0.1, 0.2, 1.5)).norm(), 1e-12);
  text.replace(text.find("0, 0, 0, 1]"), 11, "0, 0, 1, 1]");
  expect_input_error([&] { from_text(text); }, {"rig.cameras[0].T_body_cam", "last row"});
}

TEST(Scenario, NonOrthonormalRotationIsRejected) {
  std::string text = kTwoCameras;
  text.replace(text.find("[[0, 0, 1, 0.1]"), 15, "[[0, 0, 1.1, 0.1]");
  expect_input_error([&] { from_text(text); }, {"test.yaml:8", "rig.cameras[0].T_body_cam", "rotation"});
  text = kTwoCameras;
  text.replace(text.find("[0.5, -0.5, 0.5, -0.5]"), 22, "[0.5, -0.5, 0.5, -0.4]");
  expect_input_error([&] { from_text(text); }, {"test.yaml:18", "rig.cameras[1].quaternion", "unit"});
  text = kTwoCameras;
  text.replace(text.find("stereo_partner: 1"), 17, "stereo_partnr: 1");
  expect_input_error([&] { from_text(text); }, {"test.yaml:9", "rig.cameras[0].stereo_partnr", "unknown key"});
}

TEST(Scenario, ExampleScenarioFilesLoad) {
  int n = 0;
  for (const auto& e : std::filesystem::directory_iterator(test::source_dir() / "experiments/scenarios")) {
    if (e.path().extension() != ".yaml") continue;
    SCOPED_TRACE(e.path().string());
    const Scenario sc = load_scenario(e.path().string());
    EXPECT_GE(sc.rig.size(), 1);
    EXPECT_EQ(from_text(sc.resolved_yaml).resolved_yaml, sc.resolved_yaml);  // the copy reproduces it
    ++n;
  }
  EXPECT_GE(n, 4);
  const Scenario def = load_scenario((test::source_dir() / "experiments/scenarios/default.yaml").string());
  EXPECT_EQ(def.rig.size(), 4);
  EXPECT_EQ(def.rig.cameras[0].camera.width(), 640);
  EXPECT_DOUBLE_EQ(def.rig.rate_hz, 20.0);
  EXPECT_DOUBLE_EQ(def.trajectory.speed_mps, 10.0);
  EXPECT_EQ(def.lighting, "day");
}

// docs/scenario.md carries the generated key table between marker comments.
TEST(Scenario, DocumentationTableMatchesTheCode) {
  test::expect_generated_section(test::source_dir() / "docs/scenario.md", "sim keys",
                                 markdown_key_table(scenario_key_docs()), "`mcvo scenario keys --markdown`");
}

TEST(Scenario, FlattenListsEveryLeaf) {
  const Scenario sc = load_scenario("");
  const std::string flat = flatten_yaml(YAML::Load(sc.resolved_yaml));
  EXPECT_NE(flat.find("rig.width = 640\n"), std::string::npos);
  EXPECT_NE(flat.find("trajectory.speed_mps = 10\n"), std::string::npos);
  EXPECT_NE(flat.find("rig.kb_coeffs = [0, 0, 0, 0]\n"), std::string::npos);
}

}  // namespace
}  // namespace mcvo
