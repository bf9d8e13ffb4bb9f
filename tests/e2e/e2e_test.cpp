// End to end: scenario -> renderer (in memory) -> VO (synchronous) -> harness.
// One test per lighting; the thresholds are the values measured at the commit that set them
// (printed by each run) with a margin of about 2x, so a regression fails while noise does not.
#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>

#include "core/test_support.hpp"
#include "experiments/harness/evaluation.hpp"
#include "renderer/stream.hpp"
#include "sim/scenario.hpp"
#include "vo/system.hpp"

namespace mcvo {
namespace {

struct E2eCase {
  std::string lighting;
  std::string preset;         // rig.preset; "" keeps the scenario's (surround-2x2)
  double max_ate_m;           // ATE rmse after aligning the first pose
  double max_endpoint_pct;    // end-point drift in % of the path
};

std::ostream& operator<<(std::ostream& os, const E2eCase& c) {
  return os << (c.preset.empty() ? "" : c.preset + " ") << c.lighting;
}

class EndToEnd : public ::testing::TestWithParam<E2eCase> {};

TEST_P(EndToEnd, RenderTrackScore) {
  const E2eCase& c = GetParam();
  std::vector<std::string> sets = {"lighting=" + c.lighting, "rig.width=320", "rig.height=240", "duration_s=4"};
  if (!c.preset.empty()) sets.push_back("rig.preset=" + c.preset);
  const Scenario scenario =
      load_scenario((test::source_dir() / "experiments/scenarios/default.yaml").string(), sets);
  renderer::RenderedStream stream(scenario);
  const vo::VoOptions options = vo::load_vo_options("", {});
  vo::VoSystem system(stream.rig(), options);

  const auto start = std::chrono::steady_clock::now();
  MultiFrame frame;
  while (stream.next(&frame)) system.process(frame);
  system.finish();
  const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  harness::EvalOptions eval;
  eval.align.method = harness::AlignMethod::kFirst;
  const harness::EvalResult r = harness::evaluate(stream.ground_truth(), system.trajectory(), eval);
  const double success = static_cast<double>(system.trajectory().size()) / stream.ground_truth().size();
  std::printf("e2e %s%s: frames %zu, tracked %zu (success %.3f), resets %d, keyframes %d, ATE %.4f m, "
              "end-point drift %.3f %%, path %.1f m, wall %.1f s (render + VO)\n",
              c.preset.empty() ? "" : (c.preset + " ").c_str(), c.lighting.c_str(), stream.ground_truth().size(), system.trajectory().size(), success,
              system.num_resets(), system.num_keyframes(), r.ate.trans_m.rmse, r.endpoint.pct,
              r.endpoint.path_m, wall_s);
  // Every frame is tracked and nothing is lost in these runs (measured): a single lost frame or
  // reset is a regression.
  EXPECT_EQ(system.trajectory().size(), stream.ground_truth().size());
  EXPECT_EQ(system.num_resets(), 0);
  EXPECT_LE(r.ate.trans_m.rmse, c.max_ate_m);
  EXPECT_LE(r.endpoint.pct, c.max_endpoint_pct);
}

INSTANTIATE_TEST_SUITE_P(Lighting, EndToEnd,
                         // Measured at the commit that set them (320x240, 4 s, 80 frames, 24.5 m, every
                         // frame tracked; the VO repeats bit for bit; photometric calibration, rig
                         // lamps and clipping in the residual): day ATE 0.066 m / end-point 0.67 %
                         // (25 keyframes), nir 0.089 m / 0.66 % (17), unlit 0.051 m / 0.44 % (18). With
                         // the native window solver (default since 26a1d07), at 13fe6f6: day 0.0675 /
                         // 0.68 % (25), nir 0.0616 / 0.35 % (17), unlit 0.0488 / 0.42 % (18), 80 of 80
                         // frames tracked, no reset. Thresholds about twice the worst. (From disk:
                         // tests/scoring.)
                         ::testing::Values(E2eCase{"day", "", 0.14, 1.4}, E2eCase{"nir", "", 0.18, 1.4},
                                           E2eCase{"unlit", "", 0.11, 0.9}),
                         [](const auto& info) { return info.param.lighting; });

// A ring of six cameras without declared stereo pairs (60 degrees apart, 90 degrees wide): depth
// comes from the neighbours' overlapping views (core/rig_overlap.hpp, vo/rig_stereo.hpp). Before
// them every frame of such a rig was lost. Measured when the pairs came in (320x240, 4 s, 80
// frames, 24.5 m, 80 of 80 tracked, no reset): day ATE 0.0132 m / end-point 0.10 % (22 keyframes),
// nir 0.0420 / 0.16 % (21), unlit 0.106 / 0.66 % (25). Thresholds about twice each.
INSTANTIATE_TEST_SUITE_P(RingRig, EndToEnd,
                         ::testing::Values(E2eCase{"day", "ring-6", 0.03, 0.25}, E2eCase{"nir", "ring-6", 0.09, 0.35},
                                           E2eCase{"unlit", "ring-6", 0.22, 1.4}),
                         [](const auto& info) { return "ring6_" + info.param.lighting; });

}  // namespace
}  // namespace mcvo
