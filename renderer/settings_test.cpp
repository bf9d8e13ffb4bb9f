#include "renderer/settings.hpp"

#include <gtest/gtest.h>

#include "core/test_support.hpp"

namespace mcvo::renderer {
namespace {

TEST(Settings, DefaultsAreValid) {
  const RenderSettings s = read_render_settings(YAML::Node(YAML::NodeType::Map), "x.yaml", "");
  EXPECT_EQ(s.sensor.check(), "");
  EXPECT_EQ(s.render.check(), "");
  EXPECT_EQ(s.render.spp, 1);
}

TEST(Settings, UnknownKeysAndBadValuesNameFileAndLine) {
  const YAML::Node n = YAML::Load("sensor:\n  gamma: 2.2\n  bogus: 3\n");
  test::expect_input_error([&] { read_render_settings(n, "s.yaml", ""); }, {"s.yaml:3", "sensor.bogus"});
  const YAML::Node m = YAML::Load("lights:\n  street:\n    intensity_w_sr: -1\n");
  test::expect_input_error([&] { read_render_settings(m, "s.yaml", ""); }, {"s.yaml:3", "lights.street.intensity_w_sr"});
  const YAML::Node k = YAML::Load("render:\n  spp: 0\n");
  test::expect_input_error([&] { read_render_settings(k, "s.yaml", ""); }, {"render.spp"});
  const YAML::Node top = YAML::Load("shading: {}\n");
  test::expect_input_error([&] { read_render_settings(top, "s.yaml", ""); }, {"shading"});
}

// docs/renderer.md carries the generated key table between markers; it must match the code.
TEST(Settings, DocumentedKeyTableMatchesTheCode) {
  test::expect_generated_section(test::source_dir() / "docs/renderer.md", "renderer keys",
                                 markdown_key_table(render_key_docs()), "`mcvo render --print-keys`");
}

}  // namespace
}  // namespace mcvo::renderer
