#pragma once
// Embree ray tracer for a scene and a rig: shoots exactly the rays core's camera models
// unproject (coherent 16-wide packets over 16x16 tiles, TBB over tiles), shades with the
// procedural materials of scenes/, and lights by the scenario's lighting:
//   day   sun (directional, shadow rays) + sky hemisphere term with a street-canyon occlusion
//         approximation; sky a smooth gradient.
//   nir   illuminators on the rig (spot cones with smooth edges, inverse square, cosine law,
//         shadows) on NIR albedo; black sky.
//   unlit street lamps (spots, inverse square, shadows, culled per packet by reach) + faint
//         moonlight on visible albedo; bright lamp heads.
// Output is scene radiance (W m^-2 sr^-1) per pixel; the sensor model turns it into images.
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "core/image.hpp"
#include "core/rig.hpp"
#include "renderer/isa.hpp"
#include "renderer/sensor.hpp"
#include "renderer/settings.hpp"
#include "scenes/scene.hpp"

namespace mcvo::renderer {

enum class Lighting { kDay, kNir, kUnlit };
// "day" | "nir" | "unlit"; throws InputError(file, 0, "lighting", ...) otherwise.
Lighting parse_lighting(const std::string& name, const std::string& file = "lighting");
const char* lighting_name(Lighting l);

struct RayStats {
  uint64_t primary = 0, shadow = 0;
  uint64_t total() const { return primary + shadow; }
};

class Renderer {
 public:
  // Builds the Embree scene once. Throws InputError for unreadable image textures, negative
  // lamp intensities or an inconsistent scene.
  Renderer(scenes::SceneDesc scene, const Rig& rig, Lighting lighting, const RenderSettings& settings);
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  // Radiance image of rig camera `cam`. T_world_body: body poses evenly spread over the
  // exposure interval (one pose = no motion blur); T_world_body_mid: the pose at the frame
  // time, for depth (z along the camera axis at pixel centres, 0 where no surface). depth may
  // be null. stats, if given, receives the rays traced.
  void render(int cam, const std::vector<SE3>& T_world_body, const SE3& T_world_body_mid, ImageF* radiance,
              ImageF* depth = nullptr, RayStats* stats = nullptr) const;
  // The same primary rays (and for day the sun shadow rays from their hits) without any
  // shading: the bare traversal cost. Returns the rays traced.
  uint64_t trace_only(int cam, const SE3& T_world_body) const;
  // True if the point lies inside closed geometry (rays leave through back faces).
  bool inside_geometry(const Vec3& p_world) const;

  // Runs fn inside the renderer's thread arena (render.threads).
  void execute(const std::function<void()>& fn) const;

  const Rig& rig() const;
  Lighting lighting() const;
  Band band() const;
  const std::vector<float>& vignette(int cam) const;  // relative illumination per pixel
  double build_seconds() const;
  size_t num_triangles() const;
  size_t num_lamps() const;
  // The rig's own lamps (nir: the illuminators; otherwise none), body frame, as calibration.
  std::vector<Illuminator> illuminators() const;
  const RenderSettings& settings() const;
  // The SIMD paths this renderer runs (settings and environment resolved; see renderer/isa.hpp).
  const IsaChoice& isa() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace mcvo::renderer
