#include "renderer/stream.hpp"

#include <algorithm>
#include <filesystem>

#include "core/error.hpp"
#include "sim/ground_truth.hpp"

namespace mcvo::renderer {

RenderSettings read_render_settings(const Scenario& scenario, std::vector<KeyDoc>* docs) {
  std::string base;
  if (!scenario.file.empty() && scenario.file != "<defaults>")
    base = std::filesystem::path(scenario.file).parent_path().string();
  return read_render_settings(scenario.renderer_sections, scenario.file, base, docs);
}

struct RenderedStream::Impl {
  Scenario scenario;
  RenderSettings settings;
  std::unique_ptr<ScriptedTrajectory> trajectory;
  std::unique_ptr<Renderer> renderer;
  std::unique_ptr<Sensor> sensor;
  std::vector<AutoExposure> ae;
  std::vector<int64_t> times;
  Trajectory gt;
  std::vector<Vec3> velocities;
  bool depth = false;
  int next_frame = 0;
  RayStats stats;
};

RenderedStream::RenderedStream(const Scenario& scenario, const StreamOptions& options)
    : impl_(std::make_unique<Impl>()) {
  Impl& I = *impl_;
  I.scenario = scenario;
  I.settings = read_render_settings(scenario);
  // The cameras' photometric calibration is the sensor's response and vignetting: the rig the
  // stream hands out (and a dataset writes) carries it, so the VO can undo both.
  for (RigCamera& c : I.scenario.rig.cameras) c.photometric = {I.settings.sensor.vignetting, I.settings.sensor.gamma};
  if (options.threads >= 0) I.settings.render.threads = options.threads;
  I.depth = options.depth.value_or(scenario.write_depth);
  const Lighting lighting = parse_lighting(scenario.lighting, scenario.file);
  I.trajectory = std::make_unique<ScriptedTrajectory>(scenario.trajectory);
  // The city covers the whole preset path (plus the generator's margin of blocks).
  scenes::Bounds region;
  for (const Vec3& p : I.trajectory->centreline(5.0)) region.extend(p);
  I.renderer = std::make_unique<Renderer>(scenes::build_scene(I.settings.scene, region), scenario.rig, lighting,
                                          I.settings);
  // Every camera centre outside solids along the whole drive, not only at t = 0: at every frame
  // and at least every 20 ms between frames, so a path through a thin wall is caught too.
  const std::vector<int64_t> frames = scenario.frame_times_ns();
  const int64_t step = std::min<int64_t>(20'000'000, frames.size() > 1 ? frames[1] - frames[0] : 20'000'000);
  const int64_t end = frames.empty() ? 0 : frames.back();
  for (int64_t t = 0; t <= end; t = (t == end ? end + 1 : std::min(end, t + step))) {
    const SE3 T = I.trajectory->T_world_body(t);
    for (const RigCamera& c : scenario.rig.cameras) {
      const Vec3 centre = (T * c.T_body_cam).translation();
      if (I.renderer->inside_geometry(centre))
        throw InputError(scenario.file, 0, t == 0 ? "rig" : "trajectory",
                         "every camera outside scene geometry, but at t = " + format_number(ns_to_s(t)) +
                             " s camera " + c.name + " has its centre (" + std::to_string(centre.x()) + ", " +
                             std::to_string(centre.y()) + ", " + std::to_string(centre.z()) +
                             ") inside a solid");
    }
  }
  I.scenario.rig.illuminators = I.renderer->illuminators();
  I.sensor = std::make_unique<Sensor>(I.settings.sensor, I.renderer->band());
  I.ae.assign(scenario.rig.size(), AutoExposure(I.settings.sensor));
  I.times = scenario.frame_times_ns();
  I.gt = sample_ground_truth(*I.trajectory, I.times);
  I.velocities = sample_velocities(*I.trajectory, I.times);
}

RenderedStream::~RenderedStream() = default;

const Rig& RenderedStream::rig() const { return impl_->scenario.rig; }
int RenderedStream::num_frames() const { return static_cast<int>(impl_->times.size()); }
const Trajectory& RenderedStream::ground_truth() const { return impl_->gt; }
const std::vector<Vec3>& RenderedStream::velocities_world() const { return impl_->velocities; }
const std::vector<int64_t>& RenderedStream::frame_times_ns() const { return impl_->times; }
const ScriptedTrajectory& RenderedStream::trajectory() const { return *impl_->trajectory; }
const Renderer& RenderedStream::renderer() const { return *impl_->renderer; }
const Scenario& RenderedStream::scenario() const { return impl_->scenario; }
int RenderedStream::frames_done() const { return impl_->next_frame; }
RayStats RenderedStream::ray_stats() const { return impl_->stats; }

bool RenderedStream::next(MultiFrame* out) {
  Impl& I = *impl_;
  if (I.next_frame >= num_frames()) return false;
  const int f = I.next_frame++;
  const int64_t t = I.times[f];
  const SE3 T_mid = I.trajectory->T_world_body(t);
  const RenderOptions& ro = I.settings.render;
  const SensorOptions& so = I.settings.sensor;
  out->t_ns = t;
  out->cameras.assign(I.scenario.rig.size(), CameraImage{});
  for (int c = 0; c < I.scenario.rig.size(); ++c) {
    AutoExposure& ae = I.ae[c];
    ImageF radiance, depth;
    ImageF* dptr = I.depth ? &depth : nullptr;
    auto render_with = [&](const Exposure& e) {
      std::vector<SE3> poses;
      if (ro.motion_blur) {
        // The frame time is the middle of the exposure interval.
        for (int k = 0; k < ro.motion_steps; ++k) {
          const double dt = e.time_s * ((k + 0.5) / ro.motion_steps - 0.5);
          poses.push_back(I.trajectory->T_world_body(t + s_to_ns(dt)));
        }
      } else {
        poses.push_back(T_mid);
      }
      I.renderer->render(c, poses, T_mid, &radiance, dptr, &I.stats);
    };
    if (so.exposure == "fixed") {
      ae.set(Exposure{so.exposure_s, std::pow(10.0, so.gain_db / 20.0)});
      render_with(ae.current());
    } else if (f == 0 && so.ae_meter_first_frame) {
      render_with(ae.current());
      ae.meter(*I.sensor, radiance, I.renderer->vignette(c));
      if (ro.motion_blur) render_with(ae.current());
    } else {
      render_with(ae.current());
    }
    const Exposure e = ae.current();
    CameraImage& ci = out->cameras[c];
    const uint64_t key = mix64(I.scenario.seed ^ mix64((static_cast<uint64_t>(f) << 8) ^ static_cast<uint64_t>(c)));
    I.renderer->execute([&] { I.sensor->expose(radiance, I.renderer->vignette(c), e, key, &ci.image); });
    ci.exposure_s = e.time_s;
    if (I.depth) ci.depth_m = std::move(depth);
    if (so.exposure == "auto") ae.update(mean_fraction(ci.image));
  }
  return true;
}

}  // namespace mcvo::renderer
