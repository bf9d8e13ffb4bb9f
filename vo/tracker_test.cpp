#include "vo/tracker.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "vo/depth_init.hpp"
#include "vo/photometric.hpp"
#include "vo/selection.hpp"
#include "vo/synthetic.hpp"

namespace mcvo::vo {
namespace {

Rig test_rig(const std::string& preset, int w, int h, const std::string& model = "pinhole") {
  RigOptions o;
  o.preset = preset;
  o.width = w;
  o.height = h;
  o.model = model;
  if (model == "kannala-brandt") {
    o.hfov_deg = 150;
    o.kb_coeffs = {0.01, -0.002, 0.0, 0.0};
  }
  return make_rig(o);
}

// A keyframe from a synthetic frame with ground-truth depths.
Keyframe make_keyframe(const Rig& rig, const MultiFrame& f, const VoOptions& o) {
  Keyframe kf;
  kf.id = 0;
  kf.t_ns = f.t_ns;
  kf.pyramids = build_frame_pyramids(f, rig, o.pyramid.levels);
  kf.points.resize(rig.size());
  kf.affine.resize(rig.size());
  for (int c = 0; c < rig.size(); ++c) {
    const auto cands = select_candidates(kf.pyramids.cams[c], o.selection);
    std::vector<Vec2> px;
    for (const auto& cd : cands) px.push_back(cd.u);
    const auto rho = groundtruth_depths(*f.cameras[c].depth_m, rig.cameras[c].camera, px);
    for (size_t i = 0; i < px.size(); ++i) {
      MapPoint p;
      p.id = static_cast<int>(i);
      p.u = px[i];
      rig.cameras[c].camera.unproject(px[i], &p.bearing);
      p.rho = rho[i];
      p.active = rho[i] > 0;
      kf.points[c].push_back(p);
    }
  }
  return kf;
}

// Analytic Jacobians of the pattern residual against central differences, for the left
// perturbation of T_target_host and for (a, b), pinhole and fisheye, with and without the
// active-illumination factor.
void check_jacobians(const std::string& model, bool active_illumination, bool vignetting = false,
                     bool lamps = false) {
  Rig rig = test_rig("surround-1x2", 160, 120, model);
  if (lamps) {
    // Two spots ahead of the rig and to its side (cones whose edges cross the view) and a point lamp.
    rig.illuminators = {{Vec3(0.4, 0.1, 1.3), Vec3(1, 0.1, -0.1).normalized(), 60, std::cos(0.3), std::cos(0.7)},
                        {Vec3(0.2, 0.4, 1.2), Vec3(0.6, 1, -0.05).normalized(), 40, std::cos(0.2), std::cos(0.9)},
                        {Vec3(0, 0, 2.0), Vec3::UnitX(), 10, -1, -1}};
  }
  for (auto& c : rig.cameras) c.photometric.vignetting = vignetting ? 1.0 : 0.0;
  const PhotometricModel photometric(rig, 1);
  const auto vmaps = photometric.vignetting(0);
  const cv::Mat* vmap = vmaps ? &(*vmaps)[0] : nullptr;
  ASSERT_EQ(vmap != nullptr, vignetting);
  const SyntheticScene scene = make_box_scene(3);
  const SE3 T_w_h(so3_exp(Vec3(0.01, -0.02, 0.1)), Vec3(-5, 0.3, 0));
  const SE3 T_th = SE3::exp((Vec6() << -0.3, 0.05, 0.02, 0.01, -0.01, 0.02).finished());
  const SE3 T_w_t = T_w_h * T_th.inverse();
  const MultiFrame ft = render_synthetic_frame(scene, rig, T_w_t, 0);
  const MultiFrame fh = render_synthetic_frame(scene, rig, T_w_h, 0);
  const int cam = 0;
  const FramePyramids ph = build_frame_pyramids(fh, rig, 1), pt = build_frame_pyramids(ft, rig, 1);
  const Camera& camera = rig.cameras[cam].camera;
  const SE3 T_cb = rig.cameras[cam].T_body_cam.inverse();
  const std::vector<CameraLamp> cam_lamps = lamps_in_camera(rig.illuminators, T_cb);
  TargetPhotometry photometry;
  photometry.vignetting = vmap;
  photometry.exposure_ratio = 1.3;
  photometry.active_illumination = active_illumination;
  photometry.lamps = &cam_lamps;
  const Vec2 affine(0.1, -3.0);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> ux(20, 140), uy(20, 100);
  int checked = 0;
  for (int trial = 0; trial < 200 && checked < 25; ++trial) {
    RefPoint p;
    p.u = Vec2(ux(rng), uy(rng));
    camera.unproject(p.u, &p.bearing);
    p.rho = 1.0 / (4.0 + 6.0 * ux(rng) / 160.0);
    if (lamps) {
      // A tilted surface facing the camera; the host irradiance from the same lamps.
      p.normal = (-p.bearing + Vec3(0.4 * std::sin(trial), 0.3 * std::cos(trial), 0)).normalized();
      p.host_irradiance = lamp_irradiance(cam_lamps, p.bearing / p.rho, p.normal);
      if (!(p.host_irradiance > 0)) continue;
    }
    for (int k = 0; k < 8; ++k) {
      float v;
      ASSERT_TRUE(sample_bilinear(ph.cams[cam].image[0], p.u.x() + kPattern[k][0], p.u.y() + kPattern[k][1], &v));
      p.host[k] = v;
    }
    PointResidual r0;
    if (!evaluate_point(p, T_cb, T_th, rig.cameras[cam].T_body_cam, camera, pt.cams[cam].image[0], photometry, affine, &r0))
      continue;
    // Central differences are only meaningful away from the kinks of bilinear interpolation.
    const double fx = r0.u_target.x() - std::floor(r0.u_target.x()), fy = r0.u_target.y() - std::floor(r0.u_target.y());
    if (fx < 0.02 || fx > 0.98 || fy < 0.02 || fy > 0.98) continue;
    const double h = 1e-4;
    bool ok = true;
    Eigen::Matrix<double, 8, 6> num_pose;
    for (int d = 0; d < 6 && ok; ++d) {
      Vec6 e = Vec6::Zero();
      e[d] = h;
      PointResidual rp, rm;
      ok = evaluate_point(p, T_cb, SE3::exp(e) * T_th, rig.cameras[cam].T_body_cam, camera, pt.cams[cam].image[0],
                          photometry, affine, &rp, false) &&
           evaluate_point(p, T_cb, SE3::exp(-e) * T_th, rig.cameras[cam].T_body_cam, camera, pt.cams[cam].image[0],
                          photometry, affine, &rm, false);
      for (int k = 0; k < 8 && ok; ++k) num_pose(k, d) = (rp.r[k] - rm.r[k]) / (2 * h);
    }
    if (!ok) continue;
    Eigen::Matrix<double, 8, 2> num_aff;
    for (int d = 0; d < 2; ++d) {
      Vec2 e = Vec2::Zero();
      e[d] = 1e-4;
      PointResidual rp, rm;
      ASSERT_TRUE(evaluate_point(p, T_cb, T_th, rig.cameras[cam].T_body_cam, camera, pt.cams[cam].image[0], photometry,
                                 affine + e, &rp, false));
      ASSERT_TRUE(evaluate_point(p, T_cb, T_th, rig.cameras[cam].T_body_cam, camera, pt.cams[cam].image[0], photometry,
                                 affine - e, &rm, false));
      for (int k = 0; k < 8; ++k) num_aff(k, d) = (rp.r[k] - rm.r[k]) / 2e-4;
    }
    const double scale = std::max(1.0, r0.d_r_d_pose.cwiseAbs().maxCoeff());
    EXPECT_LT((num_pose - r0.d_r_d_pose).cwiseAbs().maxCoeff(), 2e-3 * scale)
        << "numeric\n" << num_pose << "\nanalytic\n" << r0.d_r_d_pose;
    EXPECT_LT((num_aff - r0.d_r_d_affine).cwiseAbs().maxCoeff(), 1e-4 * std::max(1.0, r0.d_r_d_affine.cwiseAbs().maxCoeff()));
    ++checked;
  }
  EXPECT_GE(checked, 15);
}

TEST(Tracker, JacobiansMatchCentralDifferencesPinhole) { check_jacobians("pinhole", false); }
TEST(Tracker, JacobiansMatchCentralDifferencesFisheye) { check_jacobians("kannala-brandt", false); }
TEST(Tracker, JacobiansMatchCentralDifferencesActiveIllumination) { check_jacobians("pinhole", true); }
TEST(Tracker, JacobiansMatchCentralDifferencesVignetting) { check_jacobians("pinhole", true, true); }
TEST(Tracker, JacobiansMatchCentralDifferencesFisheyeVignetting) { check_jacobians("kannala-brandt", false, true); }
TEST(Tracker, JacobiansMatchCentralDifferencesRigLamps) { check_jacobians("pinhole", true, true, true); }
TEST(Tracker, JacobiansMatchCentralDifferencesFisheyeRigLamps) { check_jacobians("kannala-brandt", true, false, true); }

// The packed fast path builds the same normal equations as the per-point reference
// (evaluate_point summed point by point): the fast path works in float per pattern pixel, so
// agreement to 1e-4 relative (float's 6e-8 times the few thousand terms per entry, with margin).
void check_fast_path(bool active_illumination, bool vignetting, bool lamps, const std::string& model = "pinhole") {
  Rig rig = test_rig("surround-1x2", 320, 240, model);
  if (lamps) {
    rig.illuminators = {{Vec3(0.4, 0.1, 1.3), Vec3(1, 0.1, -0.1).normalized(), 60, std::cos(0.3), std::cos(0.7)},
                        {Vec3(0, 0, 2.0), Vec3::UnitX(), 10, -1, -1}};
  }
  for (auto& c : rig.cameras) c.photometric.vignetting = vignetting ? 1.0 : 0.0;
  VoOptions o;
  o.photometric.active_illumination = active_illumination;
  const PhotometricModel photometric(rig, o.pyramid.levels);
  const SyntheticScene scene = make_box_scene(3);
  const SE3 T_w_h(so3_exp(Vec3(0.01, -0.02, 0.1)), Vec3(-5, 0.3, 0));
  const SE3 T_th = SE3::exp((Vec6() << -0.3, 0.05, 0.02, 0.01, -0.01, 0.02).finished());
  const MultiFrame fh = render_synthetic_frame(scene, rig, T_w_h, 0);
  const MultiFrame ft = render_synthetic_frame(scene, rig, T_w_h * T_th.inverse(), 1);
  Keyframe kf = make_keyframe(rig, fh, o);
  kf.pyramids = build_frame_pyramids(fh, rig, o.pyramid.levels, &photometric);
  for (int c = 0; c < rig.size(); ++c)
    for (auto& p : kf.points[c]) p.normal = lamps ? (-p.bearing + Vec3(0.2, 0.1, 0)).normalized() : Vec3::Zero();
  Tracker tracker(rig, o.photometric, o.tracker);
  tracker.set_reference(kf);
  const FramePyramids pt = build_frame_pyramids(ft, rig, o.pyramid.levels, &photometric);
  TrackState s;
  s.T_target_host = T_th * SE3::exp((Vec6() << 0.01, 0, -0.005, 0.001, 0.002, 0).finished());
  s.affine = {Vec2(0.05, 2.0), Vec2(-0.03, -1.0)};
  for (int level = 0; level < tracker.num_levels(); ++level) {
    const auto fast = tracker.linearize(level, pt, s, false);
    const auto ref = tracker.linearize(level, pt, s, true);
    ASSERT_GT(ref.inlier_points, 20) << "level " << level;
    EXPECT_EQ(fast.points, ref.points) << "level " << level;
    EXPECT_EQ(fast.inlier_points, ref.inlier_points) << "level " << level;
    EXPECT_NEAR(fast.energy, ref.energy, 1e-4 * ref.energy) << "level " << level;
    const double hs = ref.H.cwiseAbs().maxCoeff(), bs = ref.b.cwiseAbs().maxCoeff();
    EXPECT_LT((fast.H - ref.H).cwiseAbs().maxCoeff(), 1e-4 * hs) << "level " << level << "\n" << fast.H - ref.H;
    EXPECT_LT((fast.b - ref.b).cwiseAbs().maxCoeff(), 1e-4 * bs) << "level " << level;
  }
}

TEST(Tracker, FastPathMatchesReferencePath) { check_fast_path(false, false, false); }
TEST(Tracker, FastPathMatchesReferencePathVignetting) { check_fast_path(false, true, false); }
TEST(Tracker, FastPathMatchesReferencePathActiveIllumination) { check_fast_path(true, true, false); }
TEST(Tracker, FastPathMatchesReferencePathRigLamps) { check_fast_path(true, true, true); }
TEST(Tracker, FastPathMatchesReferencePathFisheye) { check_fast_path(false, true, false, "kannala-brandt"); }

struct PoseError {
  double t_m, r_deg;
};
PoseError pose_error(const SE3& a, const SE3& b) {
  const SE3 d = a.inverse() * b;
  return {d.translation().norm(), d.rotation_angle() * 180.0 / M_PI};
}

// A 4-camera rig 0.5 m forward (10 m/s at 20 Hz), a little sideways and a 1 degree yaw from a
// keyframe with ground-truth depths, with a different gain and offset per camera.
struct FourCameraStep {
  Rig rig = test_rig("surround-2x2", 320, 240);
  VoOptions o;
  SE3 T_h_t{so3_exp(Vec3(0.002, -0.003, 1.0 * M_PI / 180)), Vec3(0.5, 0.03, 0.01)};
  Keyframe kf;
  FramePyramids target;
  TrackState init;
  FourCameraStep() {
    const SyntheticScene scene = make_box_scene(11);
    const SE3 T_w_h(Quat::Identity(), Vec3(-10, 0.5, 0));
    const MultiFrame fh = render_synthetic_frame(scene, rig, T_w_h, 0);
    SyntheticRenderOptions ro;
    MultiFrame ft = render_synthetic_frame(scene, rig, T_w_h * T_h_t, 50'000'000, ro);
    // Per-camera brightness change the affine model must absorb.
    for (int c = 0; c < rig.size(); ++c) {
      ro.gain = gain(c);
      ro.offset = 3.0 * c - 4;
      ft.cameras[c] = render_synthetic(scene, rig.cameras[c].camera, T_w_h * T_h_t * rig.cameras[c].T_body_cam, ro);
    }
    kf = make_keyframe(rig, fh, o);
    target = build_frame_pyramids(ft, rig, o.pyramid.levels);
    init.T_target_host = SE3::identity();
    init.affine.assign(rig.size(), Vec2::Zero());
  }
  static double gain(int c) { return 1.0 + 0.05 * (c - 1.5); }
};

// Known relative pose recovered from a zero-motion start.
TEST(Tracker, RecoversKnownRelativePoseFourCameras) {
  const FourCameraStep step;
  Tracker tracker(step.rig, step.o.photometric, step.o.tracker);
  tracker.set_reference(step.kf);
  EXPECT_GT(tracker.reference_points(), 4 * 300);
  const TrackResult res = tracker.track(step.target, step.init);
  ASSERT_TRUE(res.ok) << res.failure;
  const PoseError e = pose_error(res.state.T_target_host, step.T_h_t.inverse());
  EXPECT_LT(e.t_m, 0.01);
  EXPECT_LT(e.r_deg, 0.05);
  EXPECT_GT(res.inlier_points, 0.9 * res.num_points);
  // Gains relative to camera 0: bilinear sampling of the target at sub-pixel positions attenuates
  // the texture's contrast by a few percent against the host's integer pixels, which biases every
  // camera's absolute gain alike; the ratios between cameras stay (within 2.5 %).
  for (int c = 1; c < step.rig.size(); ++c) {
    const double g = FourCameraStep::gain(c) / FourCameraStep::gain(0);
    EXPECT_NEAR(std::exp(res.state.affine[c].x() - res.state.affine[0].x()), g, 0.025) << "camera " << c;
  }
}

// The chunks' sums are added in a fixed order: one thread, two or three give the same bits, in the
// normal equations of every level and in the tracked state.
TEST(Tracker, ThreadCountDoesNotChangeTheResult) {
  const FourCameraStep step;
  std::vector<TrackResult> results;
  std::vector<std::vector<Tracker::Linearization>> lins;
  for (int threads : {1, 2, 3}) {
    TrackerOptions to = step.o.tracker;
    to.num_threads = threads;
    Tracker tracker(step.rig, step.o.photometric, to);
    tracker.set_reference(step.kf);
    results.push_back(tracker.track(step.target, step.init));
    lins.emplace_back();
    for (int l = 0; l < tracker.num_levels(); ++l) lins.back().push_back(tracker.linearize(l, step.target, step.init, false));
  }
  ASSERT_TRUE(results[0].ok) << results[0].failure;
  for (size_t i = 1; i < results.size(); ++i) {
    const TrackResult& a = results[0];
    const TrackResult& b = results[i];
    EXPECT_EQ(a.state.T_target_host.matrix(), b.state.T_target_host.matrix()) << "run " << i;
    for (size_t c = 0; c < a.state.affine.size(); ++c) EXPECT_EQ(a.state.affine[c], b.state.affine[c]);
    EXPECT_EQ(a.rmse, b.rmse);
    EXPECT_EQ(a.mean_flow, b.mean_flow);
    EXPECT_EQ(a.mean_flow_rotation_free, b.mean_flow_rotation_free);
    EXPECT_EQ(a.inlier_points, b.inlier_points);
    EXPECT_EQ(a.num_points, b.num_points);
    for (size_t l = 0; l < lins[0].size(); ++l) {
      EXPECT_EQ(lins[0][l].H, lins[i][l].H) << "level " << l;
      EXPECT_EQ(lins[0][l].b, lins[i][l].b) << "level " << l;
      EXPECT_EQ(lins[0][l].energy, lins[i][l].energy) << "level " << l;
    }
  }
}

TEST(Tracker, BlackFrameIsLostNotConfident) {
  const Rig rig = test_rig("surround-1x2", 320, 240);
  VoOptions o;
  const SyntheticScene scene = make_box_scene(5);
  const MultiFrame fh = render_synthetic_frame(scene, rig, SE3(Quat::Identity(), Vec3(-5, 0, 0)), 0);
  SyntheticRenderOptions ro;
  ro.black = true;
  const MultiFrame ft = render_synthetic_frame(scene, rig, SE3(Quat::Identity(), Vec3(-4.5, 0, 0)), 1, ro);
  Tracker tracker(rig, o.photometric, o.tracker);
  tracker.set_reference(make_keyframe(rig, fh, o));
  TrackState init;
  init.affine.assign(rig.size(), Vec2::Zero());
  const TrackResult res = tracker.track(build_frame_pyramids(ft, rig, o.pyramid.levels), init);
  EXPECT_FALSE(res.ok);
  EXPECT_FALSE(res.failure.empty());
}

}  // namespace
}  // namespace mcvo::vo
