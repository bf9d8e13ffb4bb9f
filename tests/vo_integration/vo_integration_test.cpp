// The tracker on rendered city frames: 4-camera rig (surround-2x2, 320x240), 10 m/s at 20 Hz,
// ground-truth keyframe depths (depth.source = groundtruth), window optimizer off, so that the
// numbers measure the direct alignment alone. Relative pose keyframe -> frame against the
// renderer's exact poses: median and 95th percentile within twice the measured values.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ostream>

#include "renderer/stream.hpp"
#include "sim/scenario.hpp"
#include "vo/depth_init.hpp"
#include "vo/pyramid.hpp"
#include "vo/selection.hpp"
#include "vo/system.hpp"

namespace mcvo::vo {
namespace {

struct Errors {
  std::vector<double> t_m, r_deg;
  int tracked = 0, frames = 0, keyframes = 0;
};

// The q-quantile (nearest rank) of v; 1e9 for an empty v, so that a bound on it fails.
double quantile(std::vector<double> v, double q) {
  if (v.empty()) return 1e9;
  std::sort(v.begin(), v.end());
  const size_t rank = static_cast<size_t>(std::ceil(q * static_cast<double>(v.size())));
  return v[std::clamp<size_t>(rank, 1, v.size()) - 1];
}
double median(const std::vector<double>& v) { return quantile(v, 0.5); }

Errors run(const std::string& lighting, bool active_illumination, double duration_s = 1.5) {
  const Scenario sc = load_scenario(
      "", {"rig.preset=surround-2x2", "rig.width=320", "rig.height=240", "trajectory.preset=straight",
           "trajectory.start_speed_mps=10", "trajectory.speed_mps=10", "duration_s=" + std::to_string(duration_s),
           "dataset.write_depth=true", "lighting=" + lighting});
  renderer::RenderedStream stream(sc);
  VoOptions o;
  o.depth.source = "groundtruth";
  o.mapper.enabled = false;
  o.photometric.active_illumination = active_illumination;
  VoSystem vo(stream.rig(), o);
  MultiFrame f;
  Errors e;
  std::vector<SE3> truth;
  while (stream.next(&f)) {
    truth.push_back(stream.ground_truth()[truth.size()].T_world_body);
    vo.process(f);
  }
  const auto& st = vo.statuses();
  if (std::getenv("MCVO_VO_DEBUG"))
    for (const auto& x : st)
      std::fprintf(stderr, "%s %s kf %d is_kf %d inl %d rmse %.2f hyp %d ms %.1f %s\n", to_string(x.quality),
                   to_string(x.stage), x.keyframe_id, x.is_keyframe, x.inliers, x.photometric_rmse,
                   x.hypotheses_tried, x.track_ms, x.failure.c_str());
  e.frames = static_cast<int>(st.size());
  // Keyframe index by id.
  std::vector<int> kf_frame;
  for (size_t k = 0; k < st.size(); ++k)
    if (st[k].is_keyframe) {
      if (static_cast<int>(kf_frame.size()) <= st[k].keyframe_id) kf_frame.resize(st[k].keyframe_id + 1, -1);
      kf_frame[st[k].keyframe_id] = static_cast<int>(k);
      ++e.keyframes;
    }
  for (size_t k = 0; k < st.size(); ++k) {
    if (!st[k].has_pose) continue;
    ++e.tracked;
    if (st[k].tracked_against < 0) continue;
    const int h = kf_frame[st[k].tracked_against];
    const SE3 est = st[h].T_world_body.inverse() * st[k].T_world_body;
    const SE3 gt = truth[h].inverse() * truth[k];
    const SE3 d = est.inverse() * gt;
    e.t_m.push_back(d.translation().norm());
    if (std::getenv("MCVO_VO_DEBUG")) std::fprintf(stderr, "frame %zu vs kf frame %d: %.4f m (%.4f %.4f %.4f)\n", k, h, d.translation().norm(), d.translation().x(), d.translation().y(), d.translation().z());
    e.r_deg.push_back(d.rotation_angle() * 180.0 / M_PI);
  }
  std::printf("vo_integration %s: tracked %d of %d, %d keyframes, keyframe->frame error median %.4f m, %.4f deg, "
              "95th percentile %.4f m, %.4f deg\n",
              lighting.c_str(), e.tracked, e.frames, e.keyframes, median(e.t_m), median(e.r_deg), quantile(e.t_m, 0.95),
              quantile(e.r_deg, 0.95));
  return e;
}

// Measured at the commit that enabled both (320x240, 30 frames, keyframes every ~2 frames):
// day median 4.1 mm / 0.007 deg, nir 6.0 mm / 0.012 deg, every frame tracked. Before: day
// 2.3 cm / 0.020 deg (the cameras' cos^4 vignetting left to the affine parameters, a quarter of
// the points on clipped pixels), nir 0.99 m (the pool of light that moves with the rig, modelled
// as a lamp at each camera centre, held the estimate at zero motion).
// Measured at 306e64c (median / 95th percentile): day 4.0 mm / 11.1 mm, 0.0071 / 0.0162 deg; nir
// 6.4 mm / 17.1 mm, 0.0120 / 0.0221 deg. Bounds: twice those, per lighting.
struct PoseBounds {
  std::string lighting;
  double median_m, median_deg, p95_m, p95_deg;
};

std::ostream& operator<<(std::ostream& os, const PoseBounds& b) { return os << b.lighting; }

class RelativePoseWithGroundTruthDepth : public ::testing::TestWithParam<PoseBounds> {};

TEST_P(RelativePoseWithGroundTruthDepth, MedianAnd95thPercentileWithinTwiceTheMeasured) {
  const PoseBounds& b = GetParam();
  const Errors e = run(b.lighting, b.lighting == "nir");
  EXPECT_EQ(e.tracked, e.frames);
  ASSERT_GE(e.t_m.size(), 20u);  // 30 frames, half of them keyframes: 15 tracked against one
  EXPECT_LT(median(e.t_m), b.median_m);
  EXPECT_LT(median(e.r_deg), b.median_deg);
  EXPECT_LT(quantile(e.t_m, 0.95), b.p95_m);
  EXPECT_LT(quantile(e.r_deg, 0.95), b.p95_deg);
}

INSTANTIATE_TEST_SUITE_P(Lighting, RelativePoseWithGroundTruthDepth,
                         ::testing::Values(PoseBounds{"day", 0.008, 0.015, 0.022, 0.032},
                                           PoseBounds{"nir", 0.013, 0.024, 0.034, 0.044}),
                         [](const auto& info) { return info.param.lighting; });

// Stereo depth initialisation (the system's path: candidates, then the partner match) on rendered
// city frames against the renderer's exact depth, every camera with a partner, a few frames of
// the default drive. Share of accepted points within 5 % inverse-depth error, and the outlier rate
// (accepted points off by more than 25 %), per lighting. Thresholds from the measured figures
// (printed) with a margin.
struct StereoFigures {
  int candidates = 0, accepted = 0, within5 = 0, outliers = 0;
};

StereoFigures stereo_on_rendered(const std::string& lighting) {
  const Scenario sc = load_scenario("", {"rig.preset=surround-2x2", "rig.width=320", "rig.height=240",
                                         "duration_s=2", "dataset.write_depth=true", "lighting=" + lighting});
  renderer::RenderedStream stream(sc);
  const VoOptions o;
  const Rig& rig = stream.rig();
  const int levels = o.pyramid.levels_for(rig.cameras[0].camera.width(), rig.cameras[0].camera.height());
  StereoFigures fig;
  MultiFrame f;
  for (int k = 0; stream.next(&f); ++k) {
    if (k % 10 != 5) continue;  // frames 5, 15, ...: standstill to moving
    const FramePyramids pyr = build_frame_pyramids(f, rig, levels);
    for (int c = 0; c < rig.size(); ++c) {
      if (rig.cameras[c].stereo_partner < 0 || !f.cameras[c].depth_m) continue;
      std::vector<Vec2> px;
      for (const auto& cd : select_candidates(pyr.cams[c], o.selection)) px.push_back(cd.u);
      const auto rho = partner_stereo_depths(pyr, rig, c, px, o.depth);
      const auto truth = groundtruth_depths(*f.cameras[c].depth_m, rig.cameras[c].camera, px);
      for (size_t i = 0; i < px.size(); ++i) {
        if (!(truth[i] > 0)) continue;  // no single true depth (edge) or no surface
        ++fig.candidates;
        if (!(rho[i] > 0)) continue;
        ++fig.accepted;
        const double e = std::abs(rho[i] - truth[i]) / truth[i];
        fig.within5 += e <= 0.05;
        fig.outliers += e > 0.25;
      }
    }
  }
  std::printf("stereo %s: %d candidates with a true depth, %d accepted (%.1f %%), %.1f %% of them within 5 %% "
              "inverse-depth error, %.1f %% outliers (> 25 %%)\n",
              lighting.c_str(), fig.candidates, fig.accepted, 100.0 * fig.accepted / std::max(1, fig.candidates),
              100.0 * fig.within5 / std::max(1, fig.accepted), 100.0 * fig.outliers / std::max(1, fig.accepted));
  return fig;
}

class StereoOnRendered
    : public ::testing::TestWithParam<std::tuple<std::string, double, double, double>> {};

TEST_P(StereoOnRendered, InverseDepthAgainstGroundTruth) {
  const auto& [lighting, min_accepted, min_within5, max_outliers] = GetParam();
  const StereoFigures f = stereo_on_rendered(lighting);
  ASSERT_GT(f.candidates, 3000);  // measured 3,751-4,163: 16 camera images of about 240 points
  EXPECT_GE(static_cast<double>(f.accepted) / f.candidates, min_accepted);
  EXPECT_GE(static_cast<double>(f.within5) / f.accepted, min_within5);
  EXPECT_LE(static_cast<double>(f.outliers) / f.accepted, max_outliers);
}

INSTANTIATE_TEST_SUITE_P(Lighting, StereoOnRendered,
                         // Measured (4 frames x 4 cameras, 320x240) after candidates left clipped
                         // pixels alone: day 75.9 % accepted, 83.1 % within 5 %, 1.9 % outliers; nir
                         // 43.7 %, 82.7 %, 0.7 %; unlit 50.3 %, 74.8 %, 1.7 % (at the commit that added
                         // the test: 84.9 / 2.4, 86.5 / 0.3, 78.1 / 1.1). Thresholds: about 15 points
                         // below the accepted share (the same at 306e64c: 3159 of 4163, 1655 of
                         // 3788, 1888 of 3751), about 10 points below the share within 5 %, about
                         // twice the outlier rate.
                         ::testing::Values(std::make_tuple(std::string("day"), 0.60, 0.73, 0.04),
                                           std::make_tuple(std::string("nir"), 0.30, 0.73, 0.015),
                                           std::make_tuple(std::string("unlit"), 0.35, 0.65, 0.035)),
                         [](const auto& info) { return std::get<0>(info.param); });

}  // namespace
}  // namespace mcvo::vo
