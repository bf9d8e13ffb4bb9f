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

// Each section's ranges are declared once, in its read_* function below: the YAML reader applies
// them to the file, check() applies them to the values (ConfigReader::checking), and the docs
// table is generated from the same calls.
namespace {
void read_pyramid(ConfigReader& c, PyramidOptions& p);
void read_selection(ConfigReader& c, SelectionOptions& s);
void read_photometric(ConfigReader& c, PhotometricOptions& p);
void read_tracker(ConfigReader& c, TrackerOptions& t);
void read_keyframes(ConfigReader& c, KeyframeOptions& k);
void read_depth(ConfigReader& c, DepthOptions& d);
void read_mapper(ConfigReader& c, MapperOptions& m);
}  // namespace

std::string PyramidOptions::check() const { return check_by_reader(*this, "pyramid", read_pyramid); }

int PyramidOptions::levels_for(int width, int height, bool active_illumination) const {
  const int min_side = active_illumination ? min_coarsest_side_lit : min_coarsest_side;
  int n = 1;
  for (int side = std::min(width, height) / 2; n < levels && side >= min_side; side /= 2) ++n;
  return n;
}

std::string SelectionOptions::check() const { return check_by_reader(*this, "selection", read_selection); }

std::string PhotometricOptions::check() const { return check_by_reader(*this, "photometric", read_photometric); }

std::string TrackerOptions::check() const {
  if (auto e = check_by_reader(*this, "tracker", read_tracker); !e.empty()) return e;
  for (double it : iterations)  // a list of numbers in the file; counts must be whole
    if (std::floor(it) != it) return bound("tracker.iterations", it, "whole numbers of iterations");
  return "";
}

std::string KeyframeOptions::check() const { return check_by_reader(*this, "keyframes", read_keyframes); }

std::string DepthOptions::check() const {
  if (auto e = check_by_reader(*this, "depth", read_depth); !e.empty()) return e;
  if (!(rho_max > rho_min)) return bound("depth.rho_max", rho_max, "> depth.rho_min");
  return "";
}

std::string MapperOptions::check() const { return check_by_reader(*this, "mapper", read_mapper); }

std::string VoOptions::check() const {
  for (const std::string& s : {pyramid.check(), selection.check(), photometric.check(), tracker.check(),
                               keyframes.check(), depth.check(), mapper.check()})
    if (!s.empty()) return s;
  if (static_cast<int>(tracker.iterations.size()) < pyramid.levels)
    return bound("tracker.iterations", tracker.iterations.size(), "one entry per pyramid level (pyramid.levels)");
  return "";
}

namespace {

void read_pyramid(ConfigReader& c, PyramidOptions& p) {
  c.read("levels", p.levels, "most pyramid levels (each halves the image)", 1, 8);
  c.read("min_coarsest_side", p.min_coarsest_side,
         "fewer levels while the coarsest level's smaller side would be below this (pixels)", 1, 4096);
  c.read("min_coarsest_side_lit", p.min_coarsest_side_lit,
         "the same with photometric.active_illumination (the rig's light pool dominates coarse levels)", 1, 4096);
}

void read_selection(ConfigReader& c, SelectionOptions& s) {
  c.read("points_per_camera", s.points_per_camera, "target candidate count per camera at 640x480", 10, 100000);
  c.read("scale_with_area", s.scale_with_area, "scale the target count with image area");
  c.read("block_size", s.block_size, "block of the adaptive gradient threshold (px)", 4, 512);
  c.read("gradient_margin", s.gradient_margin, "threshold = smoothed block median |grad| + this margin", 0, 255);
  c.read("coarse_factor", s.coarse_factor, "threshold factor per coarser selection level", 1e-6, 1);
  c.read("selection_levels", s.selection_levels, "selection levels (weaker gradients in larger cells)", 1, 4);
  c.read("border", s.border, "free image border (px)", 2, 64);
  c.read("max_intensity", s.max_intensity,
         "no candidates whose 5x5 support has a value above this (clipped by the sensor)", 1, 1e9);
}

void read_photometric(ConfigReader& c, PhotometricOptions& p) {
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
}

void read_tracker(ConfigReader& c, TrackerOptions& t) {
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
  c.read("restart_prediction_max_s", t.restart_prediction_max_s,
         "after a loss, a gap up to this long starts the new segment at the constant-velocity prediction and keeps "
         "the velocity (longer: at the last pose, no velocity)",
         0, 10);
  c.read("coarse_screen_iterations", t.coarse_screen_iterations, "LM iterations per hypothesis on the coarsest level", 0, 50);
  c.read("max_step_m", t.max_step_m, "translation away from the initial guess (prediction) beyond which tracking diverged", 1e-9);
  c.read("converged_px", t.converged_px, "a level stops when its step moves the points by less (level pixels)", 1e-6, 10);
  c.read("num_threads", t.num_threads,
         "threads of each energy evaluation (fixed chunks added in a fixed order: the same result for any count)", 1,
         64);
}

void read_keyframes(ConfigReader& c, KeyframeOptions& k) {
  c.read("flow", k.flow, "mean flow / image diagonal", 1e-9);
  c.read("rotation_free_flow", k.rotation_free_flow, "rotation-free flow / image diagonal", 1e-9);
  c.read("brightness", k.brightness, "|log-gain change|", 1e-9);
  c.read("max_interval_s", k.max_interval_s, "longest time between keyframes (s)", 1e-9);
  c.read("min_inlier_ratio", k.min_inlier_ratio, "inlier share below which a keyframe is made", 0, 1);
}

void read_depth(ConfigReader& c, DepthOptions& d) {
  c.read("source", d.source, "where depths come from", {"mapper", "groundtruth"});
  c.read("rho_min", d.rho_min, "smallest inverse distance searched (1/m)", 1e-9);
  c.read("rho_max", d.rho_max, "largest inverse distance searched (1/m)", 1e-9);
  c.read("min_zncc", d.min_zncc, "best stereo match score", -1, 1);
  c.read("uniqueness_ratio", d.uniqueness_ratio,
         "accept a match if (1 - best ZNCC) <= ratio * (1 - best ZNCC outside the best peak)", 0, 1);
  c.read("min_points", d.min_points, "initialised points needed to (re)initialise", 1);
  c.read("num_threads", d.num_threads, "plane-sweep threads (the depths are the same for any count)", 1, 64);
  c.read("pair_min_overlap", d.pair_min_overlap,
         "a camera without a declared stereo partner sweeps against every camera whose view overlaps at least "
         "this share of its samples, best first (core/rig_overlap.hpp); 1: declared partners only",
         0, 1);
  c.read("temporal", d.temporal,
         "temporal stereo: points static stereo left without depth are swept against the previous keyframe's "
         "image of the same camera, with the tracked motion as the baseline");
  c.read("temporal_min_parallax_px", d.temporal_min_parallax_px,
         "temporal stereo keeps a point only if rho |du/drho| in the older image is at least this (a pixel of error "
         "is then at most 1/this of rho; near the epipole it is not)",
         0.1, 1000);
}

void read_mapper(ConfigReader& c, MapperOptions& m) {
  c.read("enabled", m.enabled, "run the sliding-window optimizer");
  c.read("threaded", m.threaded, "run the mapper in its own thread");
  c.read("window", m.window, "keyframes in the window", 2, 20);
  c.read("iterations", m.iterations, "optimizer iterations per keyframe", 0, 100);
  c.read("max_points_per_camera", m.max_points_per_camera,
         "active-point budget per camera in the optimizer (each host keyframe's points taken in golden-ratio "
         "order, so any prefix is spread over the image)",
         10);
  c.read("solver", m.solver, "window solver: native (vo/mapping/native_solver.cpp) or ceres (the reference)",
         {"native", "ceres"});
  c.read("num_threads", m.num_threads,
         "threads of the native window solver (the result is the same for any count; ceres uses one)", 1, 64);
}

}  // namespace

void read_vo_options(ConfigReader& r, VoOptions* o) {
  {
    ConfigReader c = r.child("pyramid", "image pyramid");
    read_pyramid(c, o->pyramid);
    c.finish();
  }
  {
    ConfigReader c = r.child("selection", "point candidates per camera");
    read_selection(c, o->selection);
    c.finish();
  }
  {
    ConfigReader c = r.child("photometric", "photometric residual");
    read_photometric(c, o->photometric);
    c.finish();
  }
  {
    ConfigReader c = r.child("tracker", "frame-to-keyframe direct alignment");
    read_tracker(c, o->tracker);
    c.finish();
  }
  {
    ConfigReader c = r.child("keyframes", "keyframe decision");
    read_keyframes(c, o->keyframes);
    c.finish();
  }
  {
    ConfigReader c = r.child("depth", "depth of new keyframe points");
    read_depth(c, o->depth);
    c.finish();
  }
  {
    ConfigReader c = r.child("mapper", "local mapper");
    read_mapper(c, o->mapper);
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

std::vector<KeyDoc> vo_key_docs() {
  std::vector<KeyDoc> docs;
  load_vo_options("", {}, &docs);
  return docs;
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
