#include "vo/mapping/plane_sweep.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>

#include "vo/mapping/test_scene.hpp"

namespace mcvo::vo {
namespace {

using testing::Scene;
using testing::TexturedPlane;

struct SweepStats {
  int total = 0, accepted = 0, within5 = 0, outliers = 0;  // outlier: accepted, error > 5 %
  double median_error = 1.0;  // median relative inverse-distance error of accepted points
  double share_within5() const { return accepted ? double(within5) / accepted : 0.0; }
  double outlier_rate() const { return accepted ? double(outliers) / accepted : 1.0; }
  double acceptance() const { return total ? double(accepted) / total : 0.0; }
};

// Stereo pair along +x (partner 0.5 m to the right of the host, both looking along z = world z).
struct StereoSetup {
  Camera camera = testing::test_pinhole();
  SE3 T_world_host;
  SE3 T_world_partner{Quat::Identity(), Vec3(0.5, 0, 0)};
  SE3 T_partner_host() const { return T_world_partner.inverse() * T_world_host; }
};

std::vector<Vec2> grid_pixels(const Camera& cam, int step, int margin) {
  std::vector<Vec2> px;
  for (int y = margin; y < cam.height() - margin; y += step)
    for (int x = margin; x < cam.width() - margin; x += step) px.emplace_back(x, y);
  return px;
}

SweepStats score(const Scene& scene, const StereoSetup& s, const std::vector<Vec2>& px,
                 const std::vector<PlaneSweepResult>& res, const char* name) {
  SweepStats st;
  std::vector<double> errors;
  for (size_t i = 0; i < px.size(); ++i) {
    const double d = scene.distance(s.camera, s.T_world_host, px[i]);
    if (d <= 0) continue;
    ++st.total;
    if (!res[i].accepted()) continue;
    ++st.accepted;
    const double err = std::abs(res[i].rho * d - 1.0);  // relative inverse-distance error
    if (err < 0.05) ++st.within5; else ++st.outliers;
    errors.push_back(err);
  }
  if (!errors.empty()) {
    std::nth_element(errors.begin(), errors.begin() + errors.size() / 2, errors.end());
    st.median_error = errors[errors.size() / 2];
  }
  std::cout << "[measure] " << name << ": points " << st.total << " accepted "
            << st.acceptance() << " within-5% " << st.share_within5() << " outlier-rate "
            << st.outlier_rate() << " median-error " << st.median_error << "\n";
  return st;
}

Scene fronto_scene(double z) {
  Scene scene;
  TexturedPlane p;
  p.origin = Vec3(0, 0, z);
  scene.planes.push_back(p);
  return scene;
}

Scene slanted_scene() {
  // Plane through (0, 0, 5) turned 45 degrees about the vertical axis: depth 3.5..7 m across.
  Scene scene;
  TexturedPlane p;
  p.origin = Vec3(0, 0, 5);
  p.u_axis = Vec3(std::sqrt(0.5), 0, std::sqrt(0.5));
  p.v_axis = Vec3(0, 1, 0);
  p.seed = 3;
  scene.planes.push_back(p);
  return scene;
}

TEST(PlaneSweep, OptionsCheckNamesField) {
  PlaneSweepOptions o;
  EXPECT_EQ(o.check(), "");
  o.rho_max = 0.001;
  EXPECT_NE(o.check().find("rho_max"), std::string::npos);
  o = PlaneSweepOptions{};
  o.spacing = "log";
  EXPECT_NE(o.check().find("spacing"), std::string::npos);
}

TEST(PlaneSweep, FrontoParallelPlane) {
  const StereoSetup s;
  const Scene scene = fronto_scene(5.0);
  const cv::Mat host = scene.render(s.camera, s.T_world_host, 1, 0, 1.0, 11);
  const cv::Mat partner = scene.render(s.camera, s.T_world_partner, 1, 0, 1.0, 12);
  const std::vector<Vec2> px = grid_pixels(s.camera, 6, 8);
  const auto res = plane_sweep(host, s.camera, partner, s.camera, s.T_partner_host(), px, {});
  const SweepStats st = score(scene, s, px, res, "fronto-parallel 5 m");
  EXPECT_GT(st.acceptance(), 0.85);
  EXPECT_GT(st.share_within5(), 0.98);
  EXPECT_LT(st.outlier_rate(), 0.02);
  EXPECT_LT(st.median_error, 0.01);
}

TEST(PlaneSweep, SlantedPlane) {
  const StereoSetup s;
  const Scene scene = slanted_scene();
  const cv::Mat host = scene.render(s.camera, s.T_world_host, 1, 0, 1.0, 21);
  const cv::Mat partner = scene.render(s.camera, s.T_world_partner, 1, 0, 1.0, 22);
  const std::vector<Vec2> px = grid_pixels(s.camera, 6, 8);
  const auto res = plane_sweep(host, s.camera, partner, s.camera, s.T_partner_host(), px, {});
  const SweepStats st = score(scene, s, px, res, "slanted 45 deg");
  EXPECT_GT(st.acceptance(), 0.7);
  EXPECT_GT(st.share_within5(), 0.97);
  EXPECT_LT(st.outlier_rate(), 0.03);
}

TEST(PlaneSweep, GainAndOffsetChangeBetweenImages) {
  const StereoSetup s;
  const Scene scene = fronto_scene(4.0);
  const cv::Mat host = scene.render(s.camera, s.T_world_host, 1, 0, 1.0, 31);
  // The partner sees 1.8x the gain and +25 offset (different exposure / sensor).
  const cv::Mat partner = scene.render(s.camera, s.T_world_partner, 1.8, 25.0, 1.0, 32);
  const std::vector<Vec2> px = grid_pixels(s.camera, 6, 8);
  const auto res = plane_sweep(host, s.camera, partner, s.camera, s.T_partner_host(), px, {});
  const SweepStats st = score(scene, s, px, res, "gain 1.8 offset 25");
  EXPECT_GT(st.acceptance(), 0.85);
  EXPECT_GT(st.share_within5(), 0.98);
  EXPECT_LT(st.outlier_rate(), 0.02);
  EXPECT_LT(st.median_error, 0.01);
}

TEST(PlaneSweep, TexturelessRegionRejected) {
  const StereoSetup s;
  Scene scene = fronto_scene(5.0);
  scene.planes[0].flat_below_u = 0.0;  // left half (x < 0) constant
  const cv::Mat host = scene.render(s.camera, s.T_world_host, 1, 0, 1.0, 41);
  const cv::Mat partner = scene.render(s.camera, s.T_world_partner, 1, 0, 1.0, 42);
  std::vector<Vec2> flat, textured;
  for (const Vec2& p : grid_pixels(s.camera, 6, 8)) {
    // x on the plane = (u - cx) / f * 5; keep patches clear of the edge at x = 0.
    const double x = (p.x() - s.camera.intrinsics()[2]) / 200.0 * 5.0;
    if (x < -0.15) flat.push_back(p);
    if (x > 0.15) textured.push_back(p);
  }
  const auto rf = plane_sweep(host, s.camera, partner, s.camera, s.T_partner_host(), flat, {});
  int accepted = 0, textureless = 0;
  for (const auto& r : rf) {
    accepted += r.accepted();
    textureless += r.status == SweepStatus::kTextureless;
  }
  EXPECT_EQ(accepted, 0);
  EXPECT_EQ(textureless, static_cast<int>(flat.size()));
  const auto rt = plane_sweep(host, s.camera, partner, s.camera, s.T_partner_host(), textured, {});
  const SweepStats st = score(scene, s, textured, rt, "textured half");
  EXPECT_GT(st.share_within5(), 0.98);
}

TEST(PlaneSweep, OccludedPointsRejected) {
  const StereoSetup s;
  // Far wall at 8 m and a near post at 2 m in front of it (0.6 m wide): the partner, 0.5 m to the
  // right, cannot see a band of the wall the host sees left of the post.
  Scene scene = fronto_scene(8.0);
  TexturedPlane post;
  post.origin = Vec3(0.0, 0, 2.0);
  post.half_u = 0.3;
  post.seed = 9;
  post.cell_m = 0.1;
  scene.planes.push_back(post);
  const cv::Mat host = scene.render(s.camera, s.T_world_host, 1, 0, 1.0, 51);
  const cv::Mat partner = scene.render(s.camera, s.T_world_partner, 1, 0, 1.0, 52);
  std::vector<Vec2> occluded;
  for (const Vec2& p : grid_pixels(s.camera, 3, 8)) {
    const double d = scene.distance(s.camera, s.T_world_host, p);
    Vec3 f(0, 0, 1);
    if (!s.camera.unproject(p, &f)) continue;
    const Vec3 X = d * f;
    // Occluded in the partner if its ray to X hits something clearly nearer; keep points whose
    // whole patch is occluded (3 px margin on the wall side of the band).
    const Vec3 o = s.T_world_partner.translation();
    double dp = 0;
    if (!scene.cast(o, (X - o).normalized(), &dp, nullptr)) continue;
    const double dx = 4.0 * 8.0 / 200.0;  // 4 px on the wall
    const Vec3 Xl = X - Vec3(dx, 0, 0), Xr = X + Vec3(dx, 0, 0);
    double dl = 0, dr = 0;
    scene.cast(o, (Xl - o).normalized(), &dl, nullptr);
    scene.cast(o, (Xr - o).normalized(), &dr, nullptr);
    const bool occ = dp < (X - o).norm() - 0.5 && dl < (Xl - o).norm() - 0.5 &&
                     dr < (Xr - o).norm() - 0.5 && d > 7.0;
    if (occ) occluded.push_back(p);
  }
  ASSERT_GT(occluded.size(), 100u);
  const auto res = plane_sweep(host, s.camera, partner, s.camera, s.T_partner_host(), occluded, {});
  int accepted = 0;
  for (const auto& r : res) accepted += r.accepted();
  const double rate = double(accepted) / occluded.size();
  std::cout << "[measure] occluded: " << occluded.size() << " points, accepted " << rate << "\n";
  EXPECT_LT(rate, 0.05);
}

TEST(PlaneSweep, AdaptivePlaneCountAtRigResolution) {
  // 640x480, f = 320: the full range spans ~320 px of disparity, so 128 fixed planes step 2.5 px
  // and miss narrow ZNCC peaks; steps of at most 1.5 px along the epipolar curve find them.
  StereoSetup s;
  s.camera = testing::test_pinhole(640, 480, 320);
  Scene scene = slanted_scene();
  scene.planes[0].origin = Vec3(0, 0, 6);
  const cv::Mat host = scene.render(s.camera, s.T_world_host, 1, 0, 1.0, 71);
  const cv::Mat partner = scene.render(s.camera, s.T_world_partner, 1.3, 5, 1.0, 72);
  const std::vector<Vec2> px = grid_pixels(s.camera, 13, 10);
  PlaneSweepOptions fixed;
  fixed.max_step_px = 0;
  const SweepStats sf = score(scene, s, px, plane_sweep(host, s.camera, partner, s.camera, s.T_partner_host(), px, fixed),
                              "640x480 fixed 128 planes");
  const SweepStats sa = score(scene, s, px, plane_sweep(host, s.camera, partner, s.camera, s.T_partner_host(), px, {}),
                              "640x480 adaptive <= 1.5 px");
  EXPECT_GT(sa.acceptance(), sf.acceptance() + 0.1);
  EXPECT_GT(sa.share_within5(), 0.99);
  EXPECT_LT(sa.outlier_rate(), 0.01);
}

// Candidates run in parallel tasks that each write only their own result: the output must be
// bit-identical for any thread count.
TEST(PlaneSweep, SameResultForAnyThreadCount) {
  const StereoSetup s;
  const Scene scene = slanted_scene();
  const cv::Mat host = scene.render(s.camera, s.T_world_host, 1, 0, 1.0, 81);
  const cv::Mat partner = scene.render(s.camera, s.T_world_partner, 1.2, 3, 1.0, 82);
  const std::vector<Vec2> px = grid_pixels(s.camera, 4, 8);
  PlaneSweepOptions serial;
  serial.num_threads = 1;
  const auto one = plane_sweep(host, s.camera, partner, s.camera, s.T_partner_host(), px, serial);
  int accepted = 0;
  for (const auto& r : one) accepted += r.accepted();
  ASSERT_GT(accepted, 100);
  for (int threads : {2, 3}) {
    PlaneSweepOptions o;
    o.num_threads = threads;
    const auto many = plane_sweep(host, s.camera, partner, s.camera, s.T_partner_host(), px, o);
    ASSERT_EQ(many.size(), one.size());
    for (size_t i = 0; i < one.size(); ++i) {
      EXPECT_EQ(many[i].status, one[i].status) << i;
      // Bitwise: == on doubles is exact.
      EXPECT_EQ(many[i].rho, one[i].rho) << i;
      EXPECT_EQ(many[i].score, one[i].score) << i;
      EXPECT_EQ(many[i].second_score, one[i].second_score) << i;
      EXPECT_EQ(many[i].partner_uv, one[i].partner_uv) << i;
    }
  }
}

// The caller's pyramid (vo/pyramid's 2x2 means) and the levels plane_sweep makes itself give the
// same result.
TEST(PlaneSweep, GivenPyramidLevelsEqualOwnLevels) {
  const StereoSetup s;
  const Scene scene = fronto_scene(5.0);
  const cv::Mat host = scene.render(s.camera, s.T_world_host, 1, 0, 1.0, 91);
  const cv::Mat partner = scene.render(s.camera, s.T_world_partner, 1, 0, 1.0, 92);
  const std::vector<Vec2> px = grid_pixels(s.camera, 7, 8);
  auto halve = [](const cv::Mat& im) {
    cv::Mat out(im.rows / 2, im.cols / 2, CV_32F);
    for (int y = 0; y < out.rows; ++y)
      for (int x = 0; x < out.cols; ++x)
        out.at<float>(y, x) = 0.25f * (im.at<float>(2 * y, 2 * x) + im.at<float>(2 * y, 2 * x + 1) +
                                       im.at<float>(2 * y + 1, 2 * x) + im.at<float>(2 * y + 1, 2 * x + 1));
    return out;
  };
  const std::vector<cv::Mat> hl{host, halve(host)}, pl{partner, halve(partner)};
  const auto own = plane_sweep(host, s.camera, partner, s.camera, s.T_partner_host(), px, {});
  const auto given = plane_sweep(host, s.camera, partner, s.camera, s.T_partner_host(), px, {}, &hl, &pl);
  ASSERT_EQ(own.size(), given.size());
  for (size_t i = 0; i < own.size(); ++i) {
    EXPECT_EQ(own[i].status, given[i].status) << i;
    EXPECT_EQ(own[i].rho, given[i].rho) << i;
  }
}

TEST(PlaneSweep, FisheyeRoomBeyondSixtyDegrees) {
  // Equidistant fisheye, 180 degree field of view, in a textured room: bearings far off-axis.
  KannalaBrandt kb;
  kb.fx = kb.fy = 160.0 / (M_PI / 2);
  kb.cx = 159.5;
  kb.cy = 119.5;
  kb.max_theta = M_PI / 2;
  StereoSetup s;
  s.camera = Camera(kb, 320, 240);
  Scene scene;
  auto plane = [&](Vec3 o, Vec3 u, Vec3 v, uint32_t seed) {
    TexturedPlane p;
    p.origin = o;
    p.u_axis = u;
    p.v_axis = v;
    p.seed = seed;
    scene.planes.push_back(p);
  };
  plane(Vec3(0, 0, 4), Vec3(1, 0, 0), Vec3(0, 1, 0), 1);     // front wall
  plane(Vec3(-3, 0, 0), Vec3(0, 0, 1), Vec3(0, 1, 0), 2);    // left wall
  plane(Vec3(3, 0, 0), Vec3(0, 0, 1), Vec3(0, -1, 0), 3);    // right wall
  plane(Vec3(0, 1.5, 0), Vec3(1, 0, 0), Vec3(0, 0, 1), 4);   // floor
  plane(Vec3(0, -2.0, 0), Vec3(1, 0, 0), Vec3(0, 0, -1), 5); // ceiling
  const cv::Mat host = scene.render(s.camera, s.T_world_host, 1, 0, 1.0, 61);
  const cv::Mat partner = scene.render(s.camera, s.T_world_partner, 1, 0, 1.0, 62);
  std::vector<Vec2> wide;
  for (const Vec2& p : grid_pixels(s.camera, 5, 8)) {
    Vec3 f;
    if (s.camera.unproject(p, &f) && std::acos(f.z()) > 60.0 * M_PI / 180.0 && std::acos(f.z()) < 85.0 * M_PI / 180.0)
      wide.push_back(p);
  }
  ASSERT_GT(wide.size(), 200u);
  const auto res = plane_sweep(host, s.camera, partner, s.camera, s.T_partner_host(), wide, {});
  const SweepStats st = score(scene, s, wide, res, "fisheye 60-85 deg off-axis");
  EXPECT_GT(st.acceptance(), 0.85);
  EXPECT_GT(st.share_within5(), 0.95);
  EXPECT_LT(st.outlier_rate(), 0.05);
}

}  // namespace
}  // namespace mcvo::vo
