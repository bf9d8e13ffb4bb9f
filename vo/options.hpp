#pragma once
// All options of the visual odometry in one struct tree. Defaults are the tested
// configuration; vo.yaml only overrides (read_vo_options), --set overrides the file.
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

namespace mcvo {
class ConfigReader;
struct KeyDoc;
}  // namespace mcvo

namespace mcvo::vo {

struct PyramidOptions {
  int levels = 5;               // at most this many levels: 640x480 -> 40x30
  int min_coarsest_side = 30;   // fewer levels while the coarsest level's smaller side would be below
  int min_coarsest_side_lit = 60;  // the same under active illumination (the rig's light pool
                                   // moves with the rig and dominates coarse images)
  // Levels used for images of this size: at most `levels`, and the coarsest level keeps its
  // smaller side >= min_coarsest_side (measured: 20x15 at 320x240 let the coarse solution drift
  // by tens of centimetres along the forward axis), or >= min_coarsest_side_lit with active
  // illumination (measured: 40x30 under the NIR lamps pulled one-frame steps short by 0.3 m
  // from the true pose; 80x60 kept them within 1 cm).
  int levels_for(int width, int height, bool active_illumination = false) const;
  std::string check() const;
};

struct SelectionOptions {
  int points_per_camera = 1500;   // target count at level 0 resolution 640x480 (scaled by area)
  bool scale_with_area = true;    // target * (w*h)/(640*480)
  int block_size = 32;            // region of the adaptive threshold (pixels)
  double gradient_margin = 7.0;   // threshold = block median |grad| + margin (intensity units)
  double coarse_factor = 0.75;    // threshold factor per coarser selection level
  int selection_levels = 3;       // cells at levels 0..n-1 take points from weaker gradients
  int border = 4;                 // pixels kept free at the image border
  double max_intensity = 254.0;   // no candidates whose pattern support (5x5) has a value above this:
                                  // the sensor clipped there, so the value says nothing of the scene
  std::string check() const;
};

struct PhotometricOptions {
  double huber = 9.0;                 // Huber threshold (intensity units)
  double gradient_c = 50.0;           // w = c^2 / (c^2 + |grad|^2)
  double outlier_threshold = 20.0;    // a point whose pattern RMS exceeds this is an outlier
  bool use_exposure = true;           // exposure-time ratio when both exposures are known
  double white_level = 255.0;         // predicted intensities are clipped here, as the sensor clips
  bool calibration = true;            // use each camera's photometric calibration (response, vignetting)
  bool active_illumination = false;   // the rig's own light is in the images (also on when
                                      // rig_lamps and the rig lists lamps)
  bool rig_lamps = true;               // the rig lists its lamps (Rig::illuminators): model them
  std::string check() const;
};

struct TrackerOptions {
  std::vector<double> iterations = {8, 10, 12, 15, 15};  // LM iterations per level, fine->coarse
  double lambda_init = 0.01;           // initial LM damping (relative to the diagonal)
  double affine_prior_a = 1e4;         // weak prior weight on log-gain a (energy per unit^2)
  double affine_prior_b = 1.0;         // weak prior weight on offset b
  double max_affine_a = 1.2;           // |a| beyond this (gain x3.3) is divergence
  double outlier_repeat_ratio = 0.6;   // more outliers than this at a level: double the cut, redo
  double min_inlier_ratio = 0.5;       // below: the frame is lost
  int min_inliers = 60;                // fewer inlier points: lost
  double max_translation_std_m = 0.3;  // pose uncertainty beyond this: lost (no constraint)
  double max_rotation_std_deg = 1.0;
  double rmse_factor = 1.5;            // a hypothesis is good if RMSE < factor * last good RMSE
  double min_good_rmse = 3.0;          // floor of the last good RMSE used above
  double rotation_hypothesis_deg = 1.0;
  int max_hypotheses = 30;             // constant/double/half/zero + small rotations
  // Forward speeds (body x, m/s) tried as motion hypotheses when no velocity is known yet (the
  // first frame after a (re)initialisation): the rig may start at speed, and zero motion can be
  // a deep local minimum (measured under NIR: the light pool that moves with the rig).
  std::vector<double> start_speeds_mps = {-5, 2.5, 5, 10, 15, 20, 30};
  // After a loss the new segment starts at the constant-velocity prediction from the last two
  // tracked frames and keeps that velocity, if the gap is at most this long (else at the last
  // pose, with no velocity): a vehicle does not stop because its VO lost a frame.
  double restart_prediction_max_s = 0.5;
  int coarse_screen_iterations = 3;    // LM iterations per hypothesis on the coarsest level
  double max_step_m = 3.0;             // moving this far from the prediction is divergence
  double converged_px = 0.05;          // a level stops when its step moves the points by less (level px)
  int num_threads = 2;                 // threads of each energy evaluation (same result for any count)
  std::string check() const;
};

struct KeyframeOptions {
  double flow = 0.08;           // mean flow / image diagonal that alone triggers a keyframe
  double rotation_free_flow = 0.04;  // mean flow without rotation / diagonal
  double brightness = 0.7;         // |log-gain change| that alone triggers a keyframe
  double max_interval_s = 0.5;     // a keyframe at least this often
  double min_inlier_ratio = 0.55;  // inlier ratio below this triggers a keyframe
  std::string check() const;
};

struct DepthOptions {
  std::string source = "mapper";  // mapper | groundtruth (CameraImage::depth_m; tests only)
  double rho_min = 0.005;         // inverse distance range of the stereo search (1/m)
  double rho_max = 2.0;
  double min_zncc = 0.85;         // best match score
  double uniqueness_ratio = 0.5;  // plane sweep: accept if (1 - best) <= ratio * (1 - second best)
  int min_points = 100;           // fewer initialised points: cannot initialise
  int num_threads = 2;            // plane-sweep threads (the depths are the same for any count)
  double pair_min_overlap = 0.1;  // a camera without a declared partner sweeps against every camera
                                  // whose view overlaps at least this share (core/rig_overlap.hpp)
  // Temporal stereo: a new keyframe's points that static stereo left without depth are swept
  // against the previous keyframe's image of the same camera, the tracked motion as baseline.
  bool temporal = false;
  double temporal_min_parallax_px = 8.0;  // keep a point only if rho |du/drho| >= this (px)
  std::string check() const;
};

struct MapperOptions {
  bool enabled = true;             // window optimisation (needs vo/mapping)
  bool threaded = false;           // own thread; inline is bit-identical across runs
  int window = 7;                  // keyframes in the sliding window
  int iterations = 6;              // optimizer iterations per keyframe
  int max_points_per_camera = 800; // active-point budget per camera in the window optimizer
  std::string solver = "native";   // window solver: native | ceres (the reference)
  int num_threads = 2;             // native solver threads (same result for any count); ceres uses one
  std::string check() const;
};

struct VoOptions {
  PyramidOptions pyramid;
  SelectionOptions selection;
  PhotometricOptions photometric;
  TrackerOptions tracker;
  KeyframeOptions keyframes;
  DepthOptions depth;
  MapperOptions mapper;
  // Empty if usable, else the first offending field and bound.
  std::string check() const;
};

// Reads overrides from a config map (e.g. the root of vo.yaml); unknown keys throw InputError.
void read_vo_options(ConfigReader& reader, VoOptions* options);
// vo.yaml (may be empty: defaults) plus --set assignments; checks the result.
VoOptions load_vo_options(const std::string& path, const std::vector<std::string>& overrides,
                          std::vector<KeyDoc>* docs = nullptr);
// Every key of vo.yaml with its type, default, range and meaning (docs/vo.md, `mcvo run --print-keys`).
std::vector<KeyDoc> vo_key_docs();
// The options as a YAML map (for run.json).
YAML::Node vo_options_to_yaml(const VoOptions& options);

}  // namespace mcvo::vo
