#include "vo/options.hpp"

#include <cstdlib>
#include <functional>
#include <utility>

#include <gtest/gtest.h>

#include "core/config.hpp"
#include "core/error.hpp"
#include "core/test_support.hpp"

namespace mcvo::vo {
namespace {

TEST(Options, DefaultsPassCheck) { EXPECT_EQ(VoOptions{}.check(), ""); }

TEST(Options, CheckNamesFieldAndBound) {
  VoOptions o;
  o.selection.points_per_camera = 3;
  EXPECT_NE(o.check().find("selection.points_per_camera"), std::string::npos);
  o = VoOptions{};
  o.depth.source = "lidar";
  EXPECT_NE(o.check().find("depth.source"), std::string::npos);
  o = VoOptions{};
  o.pyramid.levels = 6;
  o.tracker.iterations = {1, 2, 3};
  EXPECT_NE(o.check().find("tracker.iterations"), std::string::npos);
}

// check() applies the ranges the reader declares (one declaration): a value the reader refuses
// in a file is refused by check() with the same bound, for a sample of every section.
TEST(Options, CheckUsesTheReadersRanges) {
  const std::vector<std::pair<std::string, std::function<void(VoOptions&)>>> cases = {
      {"pyramid.levels", [](VoOptions& o) { o.pyramid.levels = 9; }},
      {"selection.coarse_factor", [](VoOptions& o) { o.selection.coarse_factor = 0; }},
      {"selection.max_intensity", [](VoOptions& o) { o.selection.max_intensity = 0.5; }},
      {"photometric.white_level", [](VoOptions& o) { o.photometric.white_level = 0; }},
      {"tracker.start_speeds_mps", [](VoOptions& o) { o.tracker.start_speeds_mps = {200}; }},
      {"tracker.iterations", [](VoOptions& o) { o.tracker.iterations = {1, 2, 3, 4, 5, 6, 7, 8, 9}; }},
      {"keyframes.min_inlier_ratio", [](VoOptions& o) { o.keyframes.min_inlier_ratio = 1.5; }},
      {"depth.uniqueness_ratio", [](VoOptions& o) { o.depth.uniqueness_ratio = -0.1; }},
      {"depth.source", [](VoOptions& o) { o.depth.source = "lidar"; }},
      {"mapper.max_points_per_camera", [](VoOptions& o) { o.mapper.max_points_per_camera = 5; }},
  };
  for (const auto& [key, breaks] : cases) {
    VoOptions o;
    breaks(o);
    const std::string why = o.check();
    EXPECT_EQ(why.rfind(key + " = ", 0), 0u) << key << ": " << why;
    // The file reader refuses the same value under the same key.
    const YAML::Node n = vo_options_to_yaml(o);
    const std::string section = key.substr(0, key.find('.')), leaf = key.substr(key.find('.') + 1);
    YAML::Node root(YAML::NodeType::Map);
    root[section][leaf] = n[section][leaf];
    ConfigReader reader(root, "vo.yaml");
    VoOptions fresh;
    test::expect_input_error([&] { read_vo_options(reader, &fresh); }, {key});
  }
  VoOptions o;
  o.tracker.iterations = {8, 10.5, 12, 15, 15};  // not a whole number: the one constraint beyond ranges
  EXPECT_NE(o.check().find("tracker.iterations"), std::string::npos);
}

// docs/vo.md carries the generated key table between marker comments: every key in the docs
// exists in the code with that default and range, and the reverse.
TEST(Options, DocumentationTableMatchesTheCode) {
  test::expect_generated_section(test::source_dir() / "docs/vo.md", "vo keys", markdown_key_table(vo_key_docs()),
                                 "`mcvo run --print-keys`");
}

TEST(Options, YamlOverridesAndSet) {
  test::TempDir dir;
  const auto path = dir.path() / "vo.yaml";
  test::write_text(path, "selection:\n  points_per_camera: 900\nmapper:\n  threaded: true\n");
  const VoOptions o = load_vo_options(path.string(), {"tracker.min_inliers=42"});
  EXPECT_EQ(o.selection.points_per_camera, 900);
  EXPECT_TRUE(o.mapper.threaded);
  EXPECT_EQ(o.tracker.min_inliers, 42);
  EXPECT_EQ(o.pyramid.levels, VoOptions{}.pyramid.levels);
}

TEST(Options, UnknownKeyIsInputErrorWithFileAndLine) {
  test::TempDir dir;
  const auto path = dir.path() / "vo.yaml";
  test::write_text(path, "selection:\n  points_per_camera: 900\n  colour: red\n");
  test::expect_input_error([&] { load_vo_options(path.string(), {}); }, {"vo.yaml", "3", "selection.colour"});
}

TEST(Options, OutOfRangeValueIsInputError) {
  test::TempDir dir;
  const auto path = dir.path() / "vo.yaml";
  test::write_text(path, "depth:\n  source: lidar\n");
  test::expect_input_error([&] { load_vo_options(path.string(), {}); }, {"vo.yaml", "depth.source"});
  test::expect_input_error([&] { load_vo_options("", {"pyramid.levels=0"}); }, {"pyramid.levels"});
}

}  // namespace
}  // namespace mcvo::vo

namespace mcvo::vo {
namespace {

// The coarsest level keeps its smaller side >= min_coarsest_side (30): 640x480 -> 40x30 (5
// levels), 320x240 -> 40x30 (4), KITTI 1241x376 -> 155x47 (4), and never more than `levels`.
TEST(VoOptions, PyramidLevelsKeepTheCoarsestSide) {
  PyramidOptions p;
  EXPECT_EQ(p.levels_for(640, 480), 5);
  EXPECT_EQ(p.levels_for(320, 240), 4);
  EXPECT_EQ(p.levels_for(1241, 376), 4);
  EXPECT_EQ(p.levels_for(2560, 1920), 5);
  EXPECT_EQ(p.levels_for(50, 40), 1);
  EXPECT_EQ(p.levels_for(320, 240, true), 3);  // lit by the rig: the coarsest stays 80x60
  EXPECT_EQ(p.levels_for(640, 480, true), 4);
  p.min_coarsest_side = 1;
  EXPECT_EQ(p.levels_for(320, 240), 5);
}

}  // namespace
}  // namespace mcvo::vo

namespace mcvo::vo {
namespace {

// run.json's options come from the reader's own key list: every key the reader knows, and
// reading them back gives the same options.
TEST(VoOptions, YamlRoundTripCoversEveryKey) {
  VoOptions o;
  o.pyramid.levels = 4;
  o.keyframes.flow = 0.123;
  o.depth.source = "groundtruth";
  o.tracker.iterations = {3, 4, 5, 6};
  o.mapper.threaded = true;
  const YAML::Node n = vo_options_to_yaml(o);
  std::vector<KeyDoc> docs;
  load_vo_options("", {}, &docs);
  for (const KeyDoc& d : docs) {
    const auto dot = d.key.find('.');
    ASSERT_NE(dot, std::string::npos) << d.key;
    EXPECT_TRUE(n[d.key.substr(0, dot)][d.key.substr(dot + 1)].IsDefined()) << d.key;
  }
  test::TempDir dir;
  const auto path = dir.path() / "vo.yaml";
  YAML::Emitter e;
  e << n;
  test::write_text(path, e.c_str());
  const VoOptions back = load_vo_options(path.string(), {});
  EXPECT_EQ(back.pyramid.levels, 4);
  EXPECT_EQ(back.keyframes.flow, 0.123);
  EXPECT_EQ(back.depth.source, "groundtruth");
  EXPECT_EQ(back.tracker.iterations, o.tracker.iterations);
  EXPECT_TRUE(back.mapper.threaded);
  YAML::Emitter e2;
  e2 << vo_options_to_yaml(back);
  EXPECT_EQ(std::string(e.c_str()), std::string(e2.c_str()));
}

}  // namespace
}  // namespace mcvo::vo
