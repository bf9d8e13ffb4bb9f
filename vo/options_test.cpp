#include "vo/options.hpp"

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
  p.min_coarsest_side = 1;
  EXPECT_EQ(p.levels_for(320, 240), 5);
}

}  // namespace
}  // namespace mcvo::vo
