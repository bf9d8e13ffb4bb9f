#include "vo/options.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "core/config.hpp"
#include "core/error.hpp"

namespace mcvo::vo {
namespace {

template <typename T>
std::string bound(const std::string& field, T value, const std::string& expected) {
  std::ostringstream os;
  os << field << " = " << value << ": expected " << expected;
  return os.str();
}

}  // namespace

std::string PyramidOptions::check() const {
  if (levels < 1 || levels > 8) return bound("pyramid.levels", levels, "in [1, 8]");
  if (min_coarsest_side < 1 || min_coarsest_side > 4096)
    return bound("pyramid.min_coarsest_side", min_coarsest_side, "in [1, 4096]");
  if (min_coarsest_side_lit < 1 || min_coarsest_side_lit > 4096)
    return bound("pyramid.min_coarsest_side_lit", min_coarsest_side_lit, "in [1, 4096]");
  return "";
}

int PyramidOptions::levels_for(int width, int height, bool active_illumination) const {
  const int min_side = active_illumination ? min_coarsest_side_lit : min_coarsest_side;
  int n = 1;
  for (int side = std::min(width, height) / 2; n < levels && side >= min_side; side /= 2) ++n;
  return n;
}

std::string SelectionOptions::check() const {
  if (points_per_camera < 10 || points_per_camera > 100000)
    return bound("selection.points_per_camera", points_per_camera, "in [10, 100000]");
  if (block_size < 4 || block_size > 512) return bound("selection.block_size", block_size, "in [4, 512]");
  if (!(gradient_margin >= 0 && gradient_margin <= 255))
    return bound("selection.gradient_margin", gradient_margin, "in [0, 255]");
  if (!(coarse_factor > 0 && coarse_factor <= 1))
    return bound("selection.coarse_factor", coarse_factor, "in (0, 1]");
  if (selection_levels < 1 || selection_levels > 4)
    return bound("selection.selection_levels", selection_levels, "in [1, 4]");
  if (border < 2 || border > 64) return bound("selection.border", border, "in [2, 64]");
  return "";
}

std::string PhotometricOptions::check() const {
  if (!(huber > 0)) return bound("photometric.huber", huber, "> 0");
  if (!(gradient_c > 0)) return bound("photometric.gradient_c", gradient_c, "> 0");
  if (!(outlier_threshold > 0)) return bound("photometric.outlier_threshold", outlier_threshold, "> 0");
  return "";
}

std::string TrackerOptions::check() const {
  if (iterations.empty()) return "tracker.iterations: expected at least one level";
  for (double it : iterations)
    if (!(it >= 0 && it <= 1000 && std::floor(it) == it))
      return bound("tracker.iterations", it, "integers in [0, 1000]");
  if (!(lambda_init >= 0)) return bound("tracker.lambda_init", lambda_init, ">= 0");
  if (!(affine_prior_a >= 0)) return bound("tracker.affine_prior_a", affine_prior_a, ">= 0");
  if (!(affine_prior_b >= 0)) return bound("tracker.affine_prior_b", affine_prior_b, ">= 0");
  if (!(max_affine_a > 0)) return bound("tracker.max_affine_a", max_affine_a, "> 0");
  if (!(outlier_repeat_ratio > 0 && outlier_repeat_ratio <= 1))
    return bound("tracker.outlier_repeat_ratio", outlier_repeat_ratio, "in (0, 1]");
  if (!(min_inlier_ratio >= 0 && min_inlier_ratio <= 1))
    return bound("tracker.min_inlier_ratio", min_inlier_ratio, "in [0, 1]");
  if (min_inliers < 1) return bound("tracker.min_inliers", min_inliers, ">= 1");
  if (!(max_translation_std_m > 0)) return bound("tracker.max_translation_std_m", max_translation_std_m, "> 0");
  if (!(max_rotation_std_deg > 0)) return bound("tracker.max_rotation_std_deg", max_rotation_std_deg, "> 0");
  if (!(rmse_factor >= 1)) return bound("tracker.rmse_factor", rmse_factor, ">= 1");
  if (!(min_good_rmse > 0)) return bound("tracker.min_good_rmse", min_good_rmse, "> 0");
  if (!(rotation_hypothesis_deg > 0 && rotation_hypothesis_deg < 30))
    return bound("tracker.rotation_hypothesis_deg", rotation_hypothesis_deg, "in (0, 30)");
  if (max_hypotheses < 1 || max_hypotheses > 100) return bound("tracker.max_hypotheses", max_hypotheses, "in [1, 100]");
  if (coarse_screen_iterations < 0 || coarse_screen_iterations > 50)
    return bound("tracker.coarse_screen_iterations", coarse_screen_iterations, "in [0, 50]");
  if (!(max_step_m > 0)) return bound("tracker.max_step_m", max_step_m, "> 0");
  return "";
}

std::string KeyframeOptions::check() const {
  if (!(flow > 0)) return bound("keyframes.flow", flow, "> 0");
  if (!(rotation_free_flow > 0)) return bound("keyframes.rotation_free_flow", rotation_free_flow, "> 0");
  if (!(brightness > 0)) return bound("keyframes.brightness", brightness, "> 0");
  if (!(max_interval_s > 0)) return bound("keyframes.max_interval_s", max_interval_s, "> 0");
  if (!(min_inlier_ratio >= 0 && min_inlier_ratio <= 1))
    return bound("keyframes.min_inlier_ratio", min_inlier_ratio, "in [0, 1]");
  return "";
}

std::string DepthOptions::check() const {
  if (source != "mapper" && source != "groundtruth")
    return "depth.source = " + source + ": expected mapper or groundtruth";
  if (!(rho_min > 0)) return bound("depth.rho_min", rho_min, "> 0");
  if (!(rho_max > rho_min)) return bound("depth.rho_max", rho_max, "> depth.rho_min");
  if (!(min_zncc > -1 && min_zncc <= 1)) return bound("depth.min_zncc", min_zncc, "in (-1, 1]");
  if (!(min_margin >= 0)) return bound("depth.min_margin", min_margin, ">= 0");
  if (min_points < 1) return bound("depth.min_points", min_points, ">= 1");
  return "";
}

std::string MapperOptions::check() const {
  if (window < 2 || window > 20) return bound("mapper.window", window, "in [2, 20]");
  if (iterations < 0 || iterations > 100) return bound("mapper.iterations", iterations, "in [0, 100]");
  if (max_points_per_camera < 10) return bound("mapper.max_points_per_camera", max_points_per_camera, ">= 10");
  return "";
}

std::string VoOptions::check() const {
  for (const std::string& s : {pyramid.check(), selection.check(), photometric.check(), tracker.check(),
                               keyframes.check(), depth.check(), mapper.check()})
    if (!s.empty()) return s;
  if (static_cast<int>(tracker.iterations.size()) < pyramid.levels)
    return bound("tracker.iterations", tracker.iterations.size(), "one entry per pyramid level (pyramid.levels)");
  return "";
}

void read_vo_options(ConfigReader& r, VoOptions* o) {
  {
    ConfigReader c = r.child("pyramid", "image pyramid");
    c.read("levels", o->pyramid.levels, "most pyramid levels (each halves the image)", 1, 8);
    c.read("min_coarsest_side", o->pyramid.min_coarsest_side,
           "fewer levels while the coarsest level's smaller side would be below this (pixels)", 1, 4096);
    c.read("min_coarsest_side_lit", o->pyramid.min_coarsest_side_lit,
           "the same with photometric.active_illumination (the rig's light pool dominates coarse levels)", 1, 4096);
    c.finish();
  }
  {
    ConfigReader c = r.child("selection", "point candidates per camera");
    auto& s = o->selection;
    c.read("points_per_camera", s.points_per_camera, "target candidate count per camera at 640x480", 10, 100000);
    c.read("scale_with_area", s.scale_with_area, "scale the target count with image area");
    c.read("block_size", s.block_size, "block of the adaptive gradient threshold (px)", 4, 512);
    c.read("gradient_margin", s.gradient_margin, "threshold above the block median |grad|", 0, 255);
    c.read("coarse_factor", s.coarse_factor, "threshold factor per coarser selection level", 1e-6, 1);
    c.read("selection_levels", s.selection_levels, "selection levels (weaker gradients in larger cells)", 1, 4);
    c.read("border", s.border, "free image border (px)", 2, 64);
    c.read("max_intensity", s.max_intensity,
           "no candidates whose 5x5 support has a value above this (clipped by the sensor)", 1, 1e9);
    c.finish();
  }
  {
    ConfigReader c = r.child("photometric", "photometric residual");
    auto& p = o->photometric;
    c.read("huber", p.huber, "Huber threshold (intensity units)", 1e-9);
    c.read("gradient_c", p.gradient_c, "c of the gradient weight c^2/(c^2+|grad|^2)", 1e-9);
    c.read("outlier_threshold", p.outlier_threshold, "pattern RMS above which a point is an outlier", 1e-9);
    c.read("use_exposure", p.use_exposure, "use the exposure-time ratio when known");
    c.read("white_level", p.white_level, "intensity at which predictions are clipped, as the sensor clips", 1, 1e9);
    c.read("calibration", p.calibration,
           "use the cameras' photometric calibration (response, vignetting) where the rig has one");
    c.read("active_illumination", p.active_illumination,
           "the rig's own light is in the images: the lamps' irradiance ratio E_t/E_h (a lamp at each camera "
           "centre, (d_host/d_target)^2, when the rig lists none)");
    c.read("rig_lamps", p.rig_lamps, "lamps listed in the rig's calibration are on (turns active_illumination on)");
    c.finish();
  }
  {
    ConfigReader c = r.child("tracker", "frame-to-keyframe direct alignment");
    auto& t = o->tracker;
    c.read("iterations", t.iterations, "LM iterations per pyramid level, fine to coarse", 1, 8, 0, 1000);
    c.read("lambda_init", t.lambda_init, "initial LM damping", 0);
    c.read("affine_prior_a", t.affine_prior_a, "prior weight on log-gain a", 0);
    c.read("affine_prior_b", t.affine_prior_b, "prior weight on offset b", 0);
    c.read("max_affine_a", t.max_affine_a, "|a| beyond this is divergence", 1e-9);
    c.read("outlier_repeat_ratio", t.outlier_repeat_ratio, "outlier share that doubles the cut", 1e-9, 1);
    c.read("min_inlier_ratio", t.min_inlier_ratio, "inlier share below which a frame is lost", 0, 1);
    c.read("min_inliers", t.min_inliers, "inlier points below which a frame is lost", 1);
    c.read("max_translation_std_m", t.max_translation_std_m, "pose std beyond which a frame is lost", 1e-9);
    c.read("max_rotation_std_deg", t.max_rotation_std_deg, "rotation std beyond which a frame is lost", 1e-9);
    c.read("rmse_factor", t.rmse_factor, "good if RMSE < factor * last good", 1);
    c.read("min_good_rmse", t.min_good_rmse, "floor of the last good RMSE", 1e-9);
    c.read("rotation_hypothesis_deg", t.rotation_hypothesis_deg, "small-rotation hypothesis angle", 1e-9, 30);
    c.read("max_hypotheses", t.max_hypotheses, "motion hypotheses tried after the first fails", 1, 100);
    c.read("start_speeds_mps", t.start_speeds_mps,
           "forward speeds (body x) tried as hypotheses while no velocity is known (first frame after init)", 0, 20,
           -100, 100);
    c.read("coarse_screen_iterations", t.coarse_screen_iterations, "LM iterations per hypothesis on the coarsest level", 0, 50);
    c.read("max_step_m", t.max_step_m, "translation away from the initial guess (prediction) beyond which tracking diverged", 1e-9);
    c.finish();
  }
  {
    ConfigReader c = r.child("keyframes", "keyframe decision");
    auto& k = o->keyframes;
    c.read("flow", k.flow, "mean flow / image diagonal", 1e-9);
    c.read("rotation_free_flow", k.rotation_free_flow, "rotation-free flow / image diagonal", 1e-9);
    c.read("brightness", k.brightness, "|log-gain change|", 1e-9);
    c.read("max_interval_s", k.max_interval_s, "longest time between keyframes (s)", 1e-9);
    c.read("min_inlier_ratio", k.min_inlier_ratio, "inlier share below which a keyframe is made", 0, 1);
    c.finish();
  }
  {
    ConfigReader c = r.child("depth", "depth of new keyframe points");
    auto& d = o->depth;
    c.read("source", d.source, "where depths come from", {"mapper", "groundtruth"});
    c.read("rho_min", d.rho_min, "smallest inverse distance searched (1/m)", 1e-9);
    c.read("rho_max", d.rho_max, "largest inverse distance searched (1/m)", 1e-9);
    c.read("min_zncc", d.min_zncc, "best stereo match score", -1, 1);
    c.read("min_margin", d.min_margin, "best minus best elsewhere", 0);
    c.read("min_points", d.min_points, "initialised points needed to (re)initialise", 1);
    c.finish();
  }
  {
    ConfigReader c = r.child("mapper", "local mapper");
    auto& m = o->mapper;
    c.read("enabled", m.enabled, "run the sliding-window optimizer");
    c.read("threaded", m.threaded, "run the mapper in its own thread");
    c.read("window", m.window, "keyframes in the window", 2, 20);
    c.read("iterations", m.iterations, "optimizer iterations per keyframe", 0, 100);
    c.read("max_points_per_camera", m.max_points_per_camera, "active points per camera", 10);
    c.finish();
  }
  r.finish();
}

VoOptions load_vo_options(const std::string& path, const std::vector<std::string>& overrides,
                          std::vector<KeyDoc>* docs) {
  YAML::Node root = path.empty() ? YAML::Node(YAML::NodeType::Map) : load_yaml_file(path);
  if (root.IsNull()) root = YAML::Node(YAML::NodeType::Map);
  apply_overrides(root, overrides);
  VoOptions o;
  const std::string file = path.empty() ? std::string("--set") : path;
  ConfigReader reader(root, file, "", docs);
  read_vo_options(reader, &o);
  const std::string err = o.check();
  if (!err.empty()) {
    const std::string key = err.substr(0, err.find(' '));
    throw InputError(file, 0, key, err);
  }
  return o;
}

YAML::Node vo_options_to_yaml(const VoOptions& o) {
  // The reader's own key list: reading nothing into a copy records every value as it stands.
  VoOptions copy = o;
  std::vector<KeyDoc> docs;
  ConfigReader reader(YAML::Node(), "", "", &docs);
  read_vo_options(reader, &copy);
  return key_docs_to_yaml(docs);
}

}  // namespace mcvo::vo
