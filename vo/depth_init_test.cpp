#include "vo/depth_init.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "vo/selection.hpp"
#include "vo/synthetic.hpp"

namespace mcvo::vo {
namespace {

Rig stereo_rig(int w, int h) {
  RigOptions o;
  o.preset = "stereo";
  o.width = w;
  o.height = h;
  return make_rig(o);
}

double percentile(std::vector<double> v, double q) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, static_cast<size_t>(q * v.size()))];
}

// rho |du/drho| of a pinhole: a point on the optical axis seen from a camera displaced sideways
// by t moves fx rho |t| pixels from infinity to rho, and rho du/drho is exactly that; seen from a
// camera displaced along the axis (the epipole on the point) it does not move at all.
TEST(TemporalStereo, ParallaxMatchesThePinholeClosedForm) {
  const Rig rig = stereo_rig(320, 240);
  const Camera& cam = rig.cameras[0].camera;
  const double fx = cam.intrinsics()[0];
  const Vec3 axis = Vec3::UnitZ();
  for (const double rho : {0.05, 0.1, 0.5}) {
    const SE3 sideways(Quat::Identity(), Vec3(-1.0, 0, 0));
    EXPECT_NEAR(inverse_depth_parallax_px(axis, rho, sideways, cam), fx * rho, 1e-9 * fx) << rho;
    const SE3 along(Quat::Identity(), Vec3(0, 0, 1.0));
    EXPECT_NEAR(inverse_depth_parallax_px(axis, rho, along, cam), 0.0, 1e-9) << rho;
  }
  // Off the axis the forward baseline gives parallax growing with the angle to the epipole.
  Vec3 f_off;
  ASSERT_TRUE(cam.unproject(Vec2(300, 120), &f_off));
  const SE3 along(Quat::Identity(), Vec3(0, 0, 1.0));
  EXPECT_GT(inverse_depth_parallax_px(f_off, 0.1, along, cam), 1.0);
}

// Driving 1 m forward through the box scene: the later frame's candidates swept against the
// earlier frame recover their ground-truth depths, and the parallax bound is what removes the
// wrong ones near the focus of expansion.
TEST(TemporalStereo, ForwardMotionRecoversDepthAwayFromTheEpipole) {
  const Rig rig = stereo_rig(320, 240);
  const SyntheticScene scene = make_box_scene(3);
  const SE3 T_w_b_old(Quat::Identity(), Vec3(-20, 0, 0));
  const SE3 T_w_b_new(Quat::Identity(), Vec3(-19, 0, 0));
  const MultiFrame f_old = render_synthetic_frame(scene, rig, T_w_b_old, 0);
  const MultiFrame f_new = render_synthetic_frame(scene, rig, T_w_b_new, 100'000'000);
  VoOptions o;
  const FramePyramids p_old = build_frame_pyramids(f_old, rig, o.pyramid.levels);
  FramePyramids p_new = build_frame_pyramids(f_new, rig, o.pyramid.levels);
  add_gradients(&p_new.cams[0]);
  const Camera& cam = rig.cameras[0].camera;
  const SE3& T_bc = rig.cameras[0].T_body_cam;
  const SE3 T_old_new = (T_w_b_old * T_bc).inverse() * (T_w_b_new * T_bc);
  std::vector<Vec2> px;
  for (const Candidate& c : select_candidates(p_new.cams[0], o.selection)) px.push_back(c.u);
  ASSERT_GT(px.size(), 300u);
  const std::vector<double> truth = groundtruth_depths(*f_new.cameras[0].depth_m, cam, px);

  const auto errors = [&](const std::vector<double>& rho, int* accepted) {
    std::vector<double> e;
    *accepted = 0;
    for (size_t i = 0; i < px.size(); ++i) {
      if (!(rho[i] > 0)) continue;
      ++*accepted;
      if (truth[i] > 0) e.push_back(std::abs(rho[i] - truth[i]) / truth[i]);
    }
    return e;
  };
  DepthOptions bounded = o.depth;
  DepthOptions unbounded = o.depth;
  unbounded.temporal_min_parallax_px = 0.1;
  int n_bounded = 0, n_unbounded = 0;
  const auto e_bounded = errors(temporal_stereo_depths(p_new.cams[0], cam, p_old.cams[0], cam, T_old_new, px, bounded),
                                &n_bounded);
  const auto e_unbounded = errors(
      temporal_stereo_depths(p_new.cams[0], cam, p_old.cams[0], cam, T_old_new, px, unbounded), &n_unbounded);
  const double med = percentile(e_bounded, 0.5), p95 = percentile(e_bounded, 0.95);
  const double p95_unbounded = percentile(e_unbounded, 0.95);
  std::printf("temporal stereo: %zu candidates, accepted %d (bound) / %d (none); rel. rho error median %.4f p95 "
              "%.4f (bound), p95 %.4f (none)\n",
              px.size(), n_bounded, n_unbounded, med, p95, p95_unbounded);
  // Measured: 188 of 379 accepted, median 0.0056, 95th percentile 0.0325 (bound); 291 and p95
  // 0.0377 without it. Bounds about 2x those.
  EXPECT_GT(n_bounded, static_cast<int>(px.size() / 4));
  EXPECT_LT(med, 0.012);
  EXPECT_LT(p95, 0.07);
  EXPECT_LT(n_bounded, n_unbounded);
  EXPECT_LT(p95, p95_unbounded);
}

}  // namespace
}  // namespace mcvo::vo
