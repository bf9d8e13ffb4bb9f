#include "scenes/scene.hpp"

#include <gtest/gtest.h>

#include "core/test_support.hpp"
#include "scenes/scene_config.hpp"

namespace mcvo::scenes {
namespace {

TEST(Scene, BoxHasOutwardNormals) {
  SceneDesc s;
  add_standard_materials(&s);
  Object o;
  s.add_box(Vec3(0, 0, 0), Vec3(1, 2, 3), s.add_object(o));
  ASSERT_EQ(s.triangles.size(), 12u);
  const Vec3f c(0.5f, 1.0f, 1.5f);
  for (const auto& t : s.triangles) {
    const Vec3f a = s.vertices[t[0]], b = s.vertices[t[1]], d = s.vertices[t[2]];
    const Vec3f n = (b - a).cross(d - a);
    EXPECT_GT(n.dot((a + b + d) / 3.0f - c), 0.0f);
  }
  EXPECT_EQ(s.check(), "");
}

TEST(Scene, CheckFindsBadIndex) {
  SceneDesc s;
  add_standard_materials(&s);
  s.add_object(Object{});
  s.vertices = {Vec3f::Zero(), Vec3f::UnitX()};
  s.triangles = {{0, 1, 2}};
  s.triangle_object = {0};
  EXPECT_NE(s.check().find("missing vertex"), std::string::npos);
}

TEST(SceneConfig, ReadsExplicitObjectsAndRejectsUnknownKeys) {
  const YAML::Node n = YAML::Load(
      "generator: none\n"
      "objects:\n"
      "  - {type: box, min: [0, 0, 0], max: [1, 1, 1], material: brick}\n"
      "  - {type: plane, centre: [0, 0, 0], normal: [0, 0, 1], size: [4, 4], material: asphalt}\n");
  SceneOptions o = read_scene_options(n, "s.yaml", "");
  SceneDesc s = build_scene(o, Bounds{});
  EXPECT_EQ(s.triangles.size(), 14u);
  test::expect_input_error(
      [] { read_scene_options(YAML::Load("generator: none\nbogus: 1\n"), "s.yaml", ""); }, {"s.yaml", "bogus"});
  test::expect_input_error(
      [] {
        read_scene_options(YAML::Load("objects:\n  - {type: box, min: [0,0,0], max: [1,1,1], material: nope}\n"),
                           "s.yaml", "");
      },
      {"material", "nope"});
}

TEST(SceneConfig, CityRangeErrorNamesTheKeyAtFaultNotBlockM) {
  test::expect_input_error(
      [] { read_scene_options(YAML::Load("block_m: 80\nheight_min_m: 40\nheight_max_m: 20\n"), "s.yaml", ""); },
      {"s.yaml:2", "scene.height_min_m", "min <= max"});
  // Only the maximum is in the file: it is the one named.
  test::expect_input_error([] { read_scene_options(YAML::Load("height_max_m: 2\n"), "s.yaml", ""); },
                           {"s.yaml:1", "scene.height_max_m"});
  try {
    read_scene_options(YAML::Load("height_min_m: 40\nheight_max_m: 20\n"), "s.yaml", "");
    ADD_FAILURE() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.key().find("block_m"), std::string::npos) << e.what();
  }
}

TEST(SceneConfig, MissingMeshAndTextureFilesAreInputErrors) {
  test::expect_input_error(
      [] { read_scene_options(YAML::Load("objects:\n  - {type: mesh, file: missing.obj}\n"), "s.yaml", "/tmp"); },
      {"s.yaml", "missing.obj"});
  test::expect_input_error(
      [] {
        read_scene_options(YAML::Load("materials:\n  - {name: poster, pattern: image, texture: nope.png}\n"),
                           "s.yaml", "/tmp");
      },
      {"texture", "nope.png"});
}

TEST(ObjLoader, ReadsPolygonsAndRejectsDegenerateMeshes) {
  test::TempDir dir;
  test::write_text(dir.path() / "quad.obj", "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nvt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\nf 1/1 2/2 3/3 4/4\n");
  ObjMesh m = load_obj((dir.path() / "quad.obj").string());
  EXPECT_EQ(m.triangles.size(), 2u);
  EXPECT_EQ(m.uvs.size(), m.vertices.size());
  test::write_text(dir.path() / "flat.obj", "v 0 0 0\nv 1 0 0\nv 2 0 0\nf 1 2 3\n");
  test::expect_input_error([&] { load_obj((dir.path() / "flat.obj").string()); }, {"flat.obj", "degenerate"});
  test::write_text(dir.path() / "bad.obj", "v 0 0 0\nf 1 2 3\n");
  test::expect_input_error([&] { load_obj((dir.path() / "bad.obj").string()); }, {"bad.obj:2", "missing vertex"});
}

// A convex pentagon with relative (negative) indices: three triangles covering its area exactly.
TEST(ObjLoader, TriangulatesPolygonsWithRelativeIndices) {
  test::TempDir dir;
  test::write_text(dir.path() / "penta.obj", "v 0 0 0\nv 2 0 0\nv 3 1 0\nv 1 2 0\nv -1 1 0\nf -5 -4 -3 -2 -1\n");
  const ObjMesh m = load_obj((dir.path() / "penta.obj").string());
  ASSERT_EQ(m.triangles.size(), 3u);
  EXPECT_TRUE(m.uvs.empty());
  double area = 0;
  for (const auto& t : m.triangles)
    area += 0.5 * static_cast<double>((m.vertices[t[1]] - m.vertices[t[0]]).cross(m.vertices[t[2]] - m.vertices[t[0]]).norm());
  // Shoelace area of (0,0) (2,0) (3,1) (1,2) (-1,1): 5.
  EXPECT_NEAR(area, 5.0, 1e-5);
}

}  // namespace
}  // namespace mcvo::scenes
