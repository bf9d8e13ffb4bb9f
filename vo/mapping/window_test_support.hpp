#pragma once
// The synthetic windows of the window-optimizer tests (window_optimizer_test.cpp,
// native_solver_test.cpp): a stereo rig in a textured room, keyframes along a gentle path, points
// at the strongest gradient of each cell with their exact inverse distance.
#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "vo/mapping/test_scene.hpp"
#include "vo/mapping/window_optimizer.hpp"

namespace mcvo::vo::testing {

// Forward-looking stereo pair on the body (x forward, y left, z up), 0.5 m baseline.
inline Rig stereo_rig() {
  Mat3 R_body_cam;
  R_body_cam.col(0) = Vec3(0, -1, 0);  // camera x = right
  R_body_cam.col(1) = Vec3(0, 0, -1);  // camera y = down
  R_body_cam.col(2) = Vec3(1, 0, 0);   // camera z = forward
  Rig rig;
  for (int c = 0; c < 2; ++c) {
    RigCamera rc;
    rc.name = "cam" + std::to_string(c);
    rc.camera = testing::test_pinhole();
    rc.T_body_cam = SE3(R_body_cam, Vec3(0, c == 0 ? 0.25 : -0.25, 0));
    rc.stereo_partner = 1 - c;
    rig.cameras.push_back(rc);
  }
  return rig;
}

// A room: front wall 7 m ahead, side walls 2.5 m left/right, floor and ceiling.
inline Scene room() {
  Scene s;
  auto plane = [&](Vec3 o, Vec3 u, Vec3 v, uint32_t seed) {
    TexturedPlane p;
    p.origin = o;
    p.u_axis = u;
    p.v_axis = v;
    p.seed = seed;
    s.planes.push_back(p);
  };
  plane(Vec3(7, 0, 0), Vec3(0, 1, 0), Vec3(0, 0, 1), 1);
  plane(Vec3(0, 2.5, 0), Vec3(1, 0, 0), Vec3(0, 0, 1), 2);
  plane(Vec3(0, -2.5, 0), Vec3(1, 0, 0), Vec3(0, 0, -1), 3);
  plane(Vec3(0, 0, -1.4), Vec3(1, 0, 0), Vec3(0, -1, 0), 4);
  plane(Vec3(0, 0, 1.8), Vec3(1, 0, 0), Vec3(0, 1, 0), 5);
  return s;
}

inline SE3 yaw_pose(double x, double y, double yaw_deg) {
  return SE3(so3_exp(Vec3(0, 0, yaw_deg * M_PI / 180.0)), Vec3(x, y, 0));
}

struct SyntheticWindow {
  Rig rig = stereo_rig();
  Scene scene = room();
  std::vector<WindowKeyframe> keyframes;  // ground truth
  std::vector<WindowPoint> points;        // ground truth rho
};

// Keyframes along a gentle forward path; per host camera the strongest-gradient pixel of each
// 16x16 cell becomes a point with its exact inverse distance.
inline SyntheticWindow make_window(int num_keyframes) {
  SyntheticWindow w;
  for (int k = 0; k < num_keyframes; ++k) {
    WindowKeyframe kf;
    kf.id = 100 + k;
    kf.T_world_body = yaw_pose(0.25 * k, 0.04 * std::sin(k), k % 2 ? 1.5 : -1.0);
    for (int c = 0; c < w.rig.size(); ++c) {
      const SE3 T_wc = kf.T_world_body * w.rig.cameras[c].T_body_cam;
      kf.images.push_back(w.scene.render(w.rig.cameras[c].camera, T_wc, 1.0, 0.0, 1.0, 1000 + 10 * k + c));
      kf.affine.push_back({});
      kf.exposure_s.push_back(0.01);
    }
    w.keyframes.push_back(kf);
  }
  for (const WindowKeyframe& kf : w.keyframes)
    for (int c = 0; c < w.rig.size(); ++c) {
      const cv::Mat& img = kf.images[c];
      const Camera& cam = w.rig.cameras[c].camera;
      for (int y0 = 8; y0 + 16 <= img.rows - 8; y0 += 16)
        for (int x0 = 8; x0 + 16 <= img.cols - 8; x0 += 16) {
          double best = 0;
          Vec2 uv;
          for (int y = y0; y < y0 + 16; ++y)
            for (int x = x0; x < x0 + 16; ++x) {
              const double gx = 0.5 * (img.at<float>(y, x + 1) - img.at<float>(y, x - 1));
              const double gy = 0.5 * (img.at<float>(y + 1, x) - img.at<float>(y - 1, x));
              if (gx * gx + gy * gy > best) {
                best = gx * gx + gy * gy;
                uv = Vec2(x, y);
              }
            }
          if (best < 64) continue;
          const double d = w.scene.distance(cam, kf.T_world_body * w.rig.cameras[c].T_body_cam, uv);
          if (d <= 0) continue;
          WindowPoint p;
          p.host_keyframe_id = kf.id;
          p.host_camera = c;
          p.uv = uv;
          p.rho = 1.0 / d;
          w.points.push_back(p);
        }
    }
  return w;
}

// V per pixel of the natural cos^4 fall-off (share 1) of a camera.
inline cv::Mat cos4_vignetting(const Camera& cam) {
  cv::Mat v(cam.height(), cam.width(), CV_32F, cv::Scalar(1.0f));
  for (int y = 0; y < cam.height(); ++y)
    for (int x = 0; x < cam.width(); ++x) {
      Vec3 b;
      if (cam.unproject(Vec2(x, y), &b)) v.at<float>(y, x) = static_cast<float>(vignetting_factor(1.0, b));
    }
  return v;
}

struct PoseErrors {
  double max_translation_m = 0, max_rotation_deg = 0;
};

inline PoseErrors pose_errors(const std::vector<WindowKeyframe>& a, const std::vector<WindowKeyframe>& b) {
  PoseErrors e;
  for (size_t k = 0; k < a.size(); ++k) {
    const SE3 d = a[k].T_world_body.inverse() * b[k].T_world_body;
    e.max_translation_m = std::max(e.max_translation_m, d.translation().norm());
    e.max_rotation_deg = std::max(e.max_rotation_deg, d.rotation_angle() * 180.0 / M_PI);
  }
  return e;
}

inline double median_rho_error(const std::vector<WindowPoint>& truth, const std::vector<WindowPoint>& est) {
  std::vector<double> e;
  for (size_t i = 0; i < truth.size(); ++i) e.push_back(std::abs(est[i].rho / truth[i].rho - 1.0));
  std::nth_element(e.begin(), e.begin() + e.size() / 2, e.end());
  return e[e.size() / 2];
}

inline void perturb(std::vector<WindowKeyframe>& kfs, std::vector<WindowPoint>& pts, uint32_t seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> n(0.0, 1.0);
  for (size_t k = 1; k < kfs.size(); ++k) {
    Vec6 d;
    for (int i = 0; i < 3; ++i) d(i) = 0.015 * n(rng);                // 1.5 cm per axis
    for (int i = 3; i < 6; ++i) d(i) = 0.2 * M_PI / 180.0 * n(rng);   // 0.2 deg per axis
    kfs[k].T_world_body = SE3::exp(d) * kfs[k].T_world_body;
  }
  for (WindowPoint& p : pts) p.rho *= 1.0 + 0.05 * n(rng);
}

// The images of a window as a camera with the natural cos^4 fall-off takes them, with the map.
inline void vignette(SyntheticWindow* w) {
  for (WindowKeyframe& kf : w->keyframes) {
    kf.vignetting.clear();
    for (int c = 0; c < w->rig.size(); ++c) {
      const cv::Mat v = cos4_vignetting(w->rig.cameras[c].camera);
      kf.images[c] = kf.images[c].mul(v);
      kf.vignetting.push_back(v);
    }
  }
}

}  // namespace mcvo::vo::testing
