// Analytic scenes (pbrt-style): each lighting term against its closed form.
#include "renderer/renderer.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include <OpenImageIO/imageio.h>

#include "core/test_support.hpp"
#include "scenes/city.hpp"

namespace mcvo::renderer {
namespace {

using scenes::SceneDesc;

// A rig of one pinhole camera W x H (odd sizes put a pixel centre on the axis).
Rig one_camera(int W, int H, double f, const SE3& T_body_cam) {
  Rig rig;
  RigCamera c;
  c.name = "cam0";
  c.camera = Camera(Pinhole{f, f, (W - 1) / 2.0, (H - 1) / 2.0}, W, H);
  c.T_body_cam = T_body_cam;
  rig.cameras.push_back(c);
  return rig;
}
// Camera z along world -z (looking straight down), image x along world x.
SE3 looking_down(const Vec3& centre) {
  Mat3 R;
  R.col(0) = Vec3(1, 0, 0);
  R.col(1) = Vec3(0, -1, 0);
  R.col(2) = Vec3(0, 0, -1);
  return SE3(R, centre);
}

SceneDesc grey_plane(float albedo, double half = 500.0) {
  SceneDesc s;
  scenes::add_standard_materials(&s);
  scenes::Material m;
  m.name = "grey";
  m.albedo_vis = m.albedo_nir = albedo;
  scenes::Object o;
  o.material = s.add_material(m);
  const int id = s.add_object(o);
  s.add_quad(Vec3(-half, -half, 0), Vec3(half, -half, 0), Vec3(half, half, 0), Vec3(-half, half, 0), id);
  return s;
}

RenderSettings dark_settings() {
  RenderSettings rs;
  rs.lights.sun.sky_zenith_w_m2_sr = rs.lights.sun.sky_horizon_w_m2_sr = 0.0;
  rs.lights.sun.ground_albedo = 0.0;
  rs.lights.street.moon_irradiance_w_m2 = 0.0;
  rs.lights.street.night_sky_w_m2_sr = 0.0;
  return rs;
}

// Where the pixel-centre ray of the camera hits z = 0.
Vec3 ground_point(const Rig& rig, int x, int y) {
  Vec3 b = Vec3::Zero();
  rig.cameras[0].camera.unproject(Vec2(x, y), &b);
  const SE3& T = rig.cameras[0].T_body_cam;
  const Vec3 d = T.rotation() * b, o = T.translation();
  return o + d * (-o.z() / d.z());
}

TEST(Renderer, LambertianPlaneUnderTheSun) {
  for (double elevation : {30.0, 55.0, 80.0}) {
    RenderSettings rs = dark_settings();
    rs.lights.sun.elevation_deg = elevation;
    rs.lights.sun.irradiance_w_m2 = 700.0;
    const Rig rig = one_camera(33, 25, 30, looking_down(Vec3(0, 0, 5)));
    Renderer r(grey_plane(0.5f), rig, Lighting::kDay, rs);
    ImageF L;
    r.render(0, {SE3()}, SE3(), &L);
    const double expected = 0.5 * 700.0 * std::sin(elevation * M_PI / 180) / M_PI;
    for (float v : L.data) ASSERT_NEAR(v, expected, 0.01 * expected) << "elevation " << elevation;
  }
}

// An image texture tiles the plane (planar mapping, scale_m = one repeat): a uniform white image
// gives the Lambertian closed form everywhere, also outside the first repeat [0, 1) and at
// negative coordinates (OpenImageIO's default wrap is black there).
TEST(Renderer, ImageTextureRepeatsOverThePlane) {
  test::TempDir dir;
  const std::string path = (dir.path() / "white.png").string();
  {
    auto out = OIIO::ImageOutput::create(path);
    ASSERT_TRUE(out);
    const OIIO::ImageSpec spec(4, 4, 3, OIIO::TypeDesc::UINT8);
    ASSERT_TRUE(out->open(path, spec));
    const std::vector<unsigned char> px(4 * 4 * 3, 255);
    ASSERT_TRUE(out->write_image(OIIO::TypeDesc::UINT8, px.data()));
    out->close();
  }
  SceneDesc s;
  scenes::add_standard_materials(&s);
  scenes::Material m;
  m.name = "poster";
  m.pattern = scenes::Pattern::kImage;
  m.texture = path;
  m.scale_m = 0.5f;
  m.albedo_vis = m.albedo_nir = 0.5f;
  scenes::Object o;
  o.material = s.add_material(m);
  const int id = s.add_object(o);
  s.add_quad(Vec3(-50, -50, 0), Vec3(50, -50, 0), Vec3(50, 50, 0), Vec3(-50, 50, 0), id);
  RenderSettings rs = dark_settings();
  rs.lights.sun.elevation_deg = 60.0;
  rs.lights.sun.irradiance_w_m2 = 700.0;
  const Rig rig = one_camera(33, 25, 30, looking_down(Vec3(0.3, -0.2, 5)));  // sees about +-2.7 m
  Renderer r(s, rig, Lighting::kDay, rs);
  ImageF L;
  r.render(0, {SE3()}, SE3(), &L);
  const double expected = 0.5 * 700.0 * std::sin(60.0 * M_PI / 180) / M_PI;
  for (int y = 0; y < L.height; ++y)
    for (int x = 0; x < L.width; ++x)
      ASSERT_NEAR(L.at(x, y), expected, 0.01 * expected) << "pixel " << x << ", " << y << " (ground "
                                                           << ground_point(rig, x, y).transpose() << ")";
}

TEST(Renderer, PointLightFollowsInverseSquareAndCosineLaws) {
  for (double d : {2.0, 5.0, 10.0, 20.0}) {
    RenderSettings rs = dark_settings();
    SceneDesc s = grey_plane(0.4f);
    scenes::Lamp lamp;
    lamp.position = Vec3(0.3, -0.2, d);
    lamp.intensity_vis_w_sr = 50.0;
    lamp.reach_m = 1e4;
    s.lamps.push_back(lamp);
    const Rig rig = one_camera(41, 41, 25, looking_down(Vec3(0, 0, 30)));
    Renderer r(std::move(s), rig, Lighting::kUnlit, rs);
    ImageF L;
    r.render(0, {SE3()}, SE3(), &L);
    for (int y = 0; y < 41; ++y)
      for (int x = 0; x < 41; ++x) {
        const Vec3 p = ground_point(rig, x, y);
        const Vec3 v = lamp.position - p;
        const double E = 50.0 * (v.z() / v.norm()) / v.squaredNorm();
        const double expected = 0.4 * E / M_PI;
        ASSERT_NEAR(L.at(x, y), expected, 0.01 * expected) << "d " << d << " pixel " << x << "," << y;
      }
  }
}

TEST(Renderer, BlockerCastsTheGeometricShadow) {
  RenderSettings rs = dark_settings();
  SceneDesc s = grey_plane(0.5f);
  scenes::Object o;
  o.material = s.find_material("grey");
  s.add_box(Vec3(-1, -1, 4.9), Vec3(1, 1, 5.1), s.add_object(o));
  scenes::Lamp lamp;
  lamp.position = Vec3(0, 0, 10);
  lamp.intensity_vis_w_sr = 20.0;
  lamp.reach_m = 1e4;
  s.lamps.push_back(lamp);
  // Camera between blocker and ground: sees the ground only. Shadow = [-2, 2]^2 (similar
  // triangles: lamp 10 m up, blocker half-way, top face at 5.1 m: 10/(10-5.1) * 1).
  const double shadow_half = 10.0 / (10.0 - 5.1);
  const Rig rig = one_camera(81, 81, 20, looking_down(Vec3(0.1, 0.05, 3)));
  Renderer r(std::move(s), rig, Lighting::kUnlit, rs);
  ImageF L;
  r.render(0, {SE3()}, SE3(), &L);
  int in_shadow = 0, lit = 0;
  for (int y = 0; y < 81; ++y)
    for (int x = 0; x < 81; ++x) {
      const Vec3 p = ground_point(rig, x, y);
      const double m = std::max(std::fabs(p.x()), std::fabs(p.y()));
      const Vec3 v = lamp.position - p;
      const double expected = 0.5 / M_PI * 20.0 * (v.z() / v.norm()) / v.squaredNorm();
      if (m < shadow_half - 0.05) {
        ASSERT_EQ(L.at(x, y), 0.0f) << x << "," << y;
        ++in_shadow;
      } else if (m > shadow_half + 0.05) {
        ASSERT_NEAR(L.at(x, y), expected, 0.01 * expected) << x << "," << y;
        ++lit;
      }
    }
  EXPECT_GT(in_shadow, 300);
  EXPECT_GT(lit, 300);
}

TEST(Renderer, NirIlluminatorLightsWhatItPointsAt) {
  RenderSettings rs = dark_settings();
  rs.lights.nir.count = 1;
  rs.lights.nir.radius_m = 0.0;
  rs.lights.nir.height_m = 3.0;
  rs.lights.nir.pitch_deg = 90.0;  // straight down
  rs.lights.nir.cone_deg = 20.0;
  rs.lights.nir.edge_deg = 10.0;
  rs.lights.nir.intensity_w_sr = 30.0;
  const Rig rig = one_camera(61, 61, 15, looking_down(Vec3(0, 0, 3)));
  Renderer r(grey_plane(0.6f), rig, Lighting::kNir, rs);
  ImageF L;
  r.render(0, {SE3()}, SE3(), &L);
  for (int y = 0; y < 61; y += 3)
    for (int x = 0; x < 61; x += 3) {
      const Vec3 p = ground_point(rig, x, y);
      const Vec3 v = Vec3(0, 0, 3) - p;
      const double angle = std::acos(v.z() / v.norm()) * 180 / M_PI;
      const double E = 30.0 * (v.z() / v.norm()) / v.squaredNorm();
      if (angle < 19.5) {
        ASSERT_NEAR(L.at(x, y), 0.6 * E / M_PI, 0.01 * 0.6 * E / M_PI);
      }
      if (angle > 30.5) {
        ASSERT_EQ(L.at(x, y), 0.0f);
      }
    }
}

// Two cameras' depth maps give the same world point for the same surface point.
TEST(Renderer, DepthMapsOfTwoCamerasAgree) {
  SceneDesc s = grey_plane(0.5f);
  scenes::Object o;
  o.material = s.find_material("grey");
  s.add_box(Vec3(8, -20, 0), Vec3(12, 20, 15), s.add_object(o));
  s.add_box(Vec3(4, -1, 0), Vec3(5, 0.5, 2), s.add_object(o));
  // Body frame: x forward; cameras look forward (camera z = body x), 0.5 m apart, one yawed.
  Mat3 R;
  R.col(0) = Vec3(0, -1, 0);
  R.col(1) = Vec3(0, 0, -1);
  R.col(2) = Vec3(1, 0, 0);
  Rig rig;
  for (int k = 0; k < 2; ++k) {
    RigCamera c;
    c.name = "cam" + std::to_string(k);
    c.camera = Camera(Pinhole{200, 200, 79.5, 59.5}, 160, 120);
    const Mat3 yaw = Eigen::AngleAxisd(k ? 0.15 : 0.0, Vec3::UnitZ()).toRotationMatrix();
    c.T_body_cam = SE3(yaw * R, Vec3(0, k ? -0.5 : 0.0, 1.5));
    rig.cameras.push_back(c);
  }
  RenderSettings rs;
  Renderer r(std::move(s), rig, Lighting::kDay, rs);
  const SE3 T_wb(Quat(Eigen::AngleAxisd(0.05, Vec3::UnitZ())), Vec3(0.3, 0.2, 0));
  ImageF L0, L1, D0, D1;
  r.render(0, {T_wb}, T_wb, &L0, &D0);
  r.render(1, {T_wb}, T_wb, &L1, &D1);
  const SE3 T_wc0 = T_wb * rig.cameras[0].T_body_cam, T_wc1 = T_wb * rig.cameras[1].T_body_cam;
  const Camera& c0 = rig.cameras[0].camera;
  const Camera& c1 = rig.cameras[1].camera;
  auto back = [](const Camera& c, const SE3& T, const Vec2& uv, double z) {
    Vec3 b = Vec3::Zero();
    c.unproject(uv, &b);
    return T * (b / b.z() * z);
  };
  int checked = 0, occluded = 0;
  double worst = 0;
  for (int y = 1; y < 119; ++y)
    for (int x = 1; x < 159; ++x) {
      const double z0 = D0.at(x, y);
      if (!(z0 > 0)) continue;
      const Vec3 X = back(c0, T_wc0, Vec2(x, y), z0);
      Vec2 uv;
      if (!c1.project_to_image(T_wc1.inverse() * X, &uv, 2.0)) continue;
      // Inverse depth is affine in the pixel coordinates on a plane: interpolate it bilinearly
      // where the 4x4 neighbourhood lies on one plane (zero second differences).
      const int ix = static_cast<int>(std::floor(uv.x())), iy = static_cast<int>(std::floor(uv.y()));
      bool planar = true;
      for (int yy = iy - 1; yy <= iy + 2 && planar; ++yy)
        for (int xx = ix - 1; xx <= ix + 2 && planar; ++xx) {
          if (!(D1.at(xx, yy) > 0)) planar = false;
        }
      if (!planar) continue;
      auto inv = [&](int xx, int yy) { return 1.0 / D1.at(xx, yy); };
      for (int yy = iy; yy <= iy + 1 && planar; ++yy)
        for (int xx = ix; xx <= ix + 1 && planar; ++xx) {
          const double sx = inv(xx - 1, yy) - 2 * inv(xx, yy) + inv(xx + 1, yy);
          const double sy = inv(xx, yy - 1) - 2 * inv(xx, yy) + inv(xx, yy + 1);
          if (std::fabs(sx) > 1e-5 * inv(xx, yy) || std::fabs(sy) > 1e-5 * inv(xx, yy)) planar = false;
        }
      if (!planar) continue;
      const double fx = uv.x() - ix, fy = uv.y() - iy;
      const double w = (1 - fx) * (1 - fy) * inv(ix, iy) + fx * (1 - fy) * inv(ix + 1, iy) +
                       (1 - fx) * fy * inv(ix, iy + 1) + fx * fy * inv(ix + 1, iy + 1);
      // Points hidden from cam1 behind a nearer surface are not the same surface point.
      const double z_in_c1 = (T_wc1.inverse() * X).z();
      if (1.0 / w < 0.95 * z_in_c1) {
        ++occluded;
        continue;
      }
      const Vec3 X1 = back(c1, T_wc1, uv, 1.0 / w);
      const double rel = (X1 - X).norm() / (X - T_wc0.translation()).norm();
      worst = std::max(worst, rel);
      ++checked;
    }
  EXPECT_GT(checked, 5000);
  EXPECT_LT(occluded, checked / 4);  // the near box hides a strip of the wall from cam1
  EXPECT_LT(worst, 1e-4) << checked << " points, " << occluded << " occluded";
}

TEST(Renderer, DetectsACameraInsideAWall) {
  SceneDesc s = grey_plane(0.5f);
  scenes::Object o;
  o.material = s.find_material("grey");
  s.add_box(Vec3(5, -5, 0), Vec3(15, 5, 10), s.add_object(o));
  const Rig rig = one_camera(9, 9, 5, looking_down(Vec3(0, 0, 2)));
  Renderer r(std::move(s), rig, Lighting::kDay, RenderSettings{});
  EXPECT_TRUE(r.inside_geometry(Vec3(10, 0, 2)));
  EXPECT_FALSE(r.inside_geometry(Vec3(0, 0, 2)));
  EXPECT_FALSE(r.inside_geometry(Vec3(4.9, 0, 2)));
}

// Same bytes whatever the number of threads (a city, supersampling and motion blur on).
TEST(Renderer, OneAndTwoThreadsGiveTheSameBytes) {
  scenes::CityOptions co;
  co.margin_blocks = 0;
  scenes::Bounds region;
  region.extend(Vec3(0, 0, 0));
  region.extend(Vec3(80, 10, 0));
  SceneDesc city;
  scenes::generate_city(co, region, &city);
  Mat3 R;
  R.col(0) = Vec3(0, -1, 0);
  R.col(1) = Vec3(0, 0, -1);
  R.col(2) = Vec3(1, 0, 0);
  const Rig rig = one_camera(96, 72, 60, SE3(R, Vec3(0, 0, 1.6)));
  std::vector<SE3> poses = {SE3(Quat::Identity(), Vec3(10, 0, 0)), SE3(Quat::Identity(), Vec3(10.2, 0, 0))};
  for (Lighting lighting : {Lighting::kDay, Lighting::kUnlit}) {
    std::vector<uint8_t> bytes[2];
    std::vector<float> rad[2];
    for (int threads : {1, 2}) {
      RenderSettings rs;
      rs.render.threads = threads;
      rs.render.spp = 2;
      Renderer r(city, rig, lighting, rs);
      ImageF L;
      r.render(0, poses, poses[0], &L);
      Sensor sensor(rs.sensor, r.band());
      Image8 img;
      r.execute([&] { sensor.expose(L, r.vignette(0), Exposure{0.001, 2.0}, 1234, &img); });
      bytes[threads - 1] = img.data;
      rad[threads - 1] = L.data;
    }
    EXPECT_TRUE(bytes[0] == bytes[1]) << lighting_name(lighting);
    EXPECT_TRUE(rad[0] == rad[1]) << lighting_name(lighting);
  }
}

}  // namespace
}  // namespace mcvo::renderer
