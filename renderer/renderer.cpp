#include "renderer/renderer.hpp"

#include <embree3/rtcore.h>
#include <pmmintrin.h>
#include <xmmintrin.h>

#include <OpenImageIO/imageio.h>
#include <OpenImageIO/texture.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <limits>
#include <numeric>
#include <stdexcept>

#include "core/error.hpp"
#include "scenes/texture.hpp"

namespace mcvo::renderer {
namespace {

using scenes::Vec3f;
constexpr int kTile = 16;  // tile edge (pixels)
constexpr int kPacket = 4; // packet edge: 4x4 = 16 rays
constexpr float kInf = std::numeric_limits<float>::infinity();

float smoothstep01(float x) {
  x = std::clamp(x, 0.0f, 1.0f);
  return x * x * (3.0f - 2.0f * x);
}

struct LampF {
  float px, py, pz, dx, dy, dz;
  float intensity, cos_in, cos_out, reach, reach2;
};

// Spot factor: 1 inside cos_in, smooth to 0 at cos_out; point lamps (cos_out <= -1) give 1.
float cone_factor(float cos_a, float cos_in, float cos_out) { return spot_cone_factor(cos_a, cos_in, cos_out); }
// Exact inverse square inside 80 % of the reach, smooth window to zero at the reach.
float reach_window(float d, float reach) {
  if (d < 0.8f * reach) return 1.0f;
  return smoothstep01((reach - d) / (0.2f * reach));
}

// The pixel-centre bearings of one 4x4 packet, lanes as in the packet (x = px0 + (l & 3),
// y = py0 + (l >> 2)); valid -1 where the pixel is in the image and has a bearing.
struct alignas(64) PacketBearings {
  float bx[16], by[16], bz[16];
  int32_t valid[16];
};

struct CamData {
  Camera camera;
  SE3 T_body_cam;
  std::vector<Vec3f> bearings;   // pixel-centre unit bearings (camera frame)
  // The same bearings packet by packet, tiles in order, the 16 packets of a tile in order: the
  // ray generator streams through memory.
  std::vector<PacketBearings> packets;
  int ntx = 0;                   // tiles per image row
  std::vector<uint8_t> valid;    // bearing exists (fisheye field of view)
  std::vector<float> vignette;   // relative illumination
  float pixel_angle = 0.0f;      // radians per pixel near the centre
};

struct Pose {
  Eigen::Matrix3f R;  // world <- camera
  Vec3f o;            // camera centre in world
  std::vector<Vec3f> illum_pos, illum_dir;  // NIR illuminators in world
};

// Pixel-centre rays of the 4x4 packet at (px0, py0) (lane l: x = px0 + (l & 3), y = py0 + (l >> 2)):
// valid[l] = -1 where the pixel lies in the image and has a bearing; direction = R * bearing with
// the sums in Eigen's order, R(i,0) b0 + (R(i,1) b1 + R(i,2) b2); bearing z. From the packet-
// ordered bearings, branch-free. The full pipeline at 1 spp without blur and the bare traversal
// benchmark both generate their rays here. Returns the number of valid lanes.
inline int centre_rays(const CamData& C, const Pose& P, int px0, int py0, int* valid, float* dx, float* dy, float* dz,
                       float* bz) {
  const int tile = (py0 / kTile) * C.ntx + px0 / kTile;
  const PacketBearings& B = C.packets[static_cast<size_t>(tile) * 16 + ((py0 % kTile) / kPacket) * 4 +
                                      (px0 % kTile) / kPacket];
  const float r00 = P.R(0, 0), r01 = P.R(0, 1), r02 = P.R(0, 2);
  const float r10 = P.R(1, 0), r11 = P.R(1, 1), r12 = P.R(1, 2);
  const float r20 = P.R(2, 0), r21 = P.R(2, 1), r22 = P.R(2, 2);
  int n = 0;
  for (int l = 0; l < 16; ++l) {
    const float bx = B.bx[l], by = B.by[l], bzz = B.bz[l];
    valid[l] = B.valid[l];
    n -= B.valid[l];
    dx[l] = r00 * bx + (r01 * by + r02 * bzz);
    dy[l] = r10 * bx + (r11 * by + r12 * bzz);
    dz[l] = r20 * bx + (r21 * by + r22 * bzz);
    bz[l] = bzz;
  }
  return n;
}

// One packet's per-lane state.
struct Lanes {
  alignas(64) int valid[16];
  float ox[16], oy[16], oz[16], dx[16], dy[16], dz[16];
  float bz[16];   // bearing z in the camera frame (depth = t * bz)
  int slot[16];   // pose slot (motion blur)
};

// Lane l of a 16-ray packet as a primary ray from o along d (the full pipeline and the bare
// traversal benchmark fill packets through this one function, so they trace the same rays).
inline void set_primary_ray(RTCRayHit16& rh, int l, float ox, float oy, float oz, float dx, float dy, float dz) {
  rh.ray.org_x[l] = ox;
  rh.ray.org_y[l] = oy;
  rh.ray.org_z[l] = oz;
  rh.ray.dir_x[l] = dx;
  rh.ray.dir_y[l] = dy;
  rh.ray.dir_z[l] = dz;
  rh.ray.tnear[l] = 0.0f;
  rh.ray.tfar[l] = kInf;
  rh.ray.time[l] = 0.0f;
  rh.ray.mask[l] = 0xFFFFFFFFu;
  rh.ray.id[l] = l;
  rh.ray.flags[l] = 0;
}

// Flush-to-zero and denormals-are-zero for one task body (Embree's advice for render threads),
// restoring the thread's previous modes after it: the calling thread joins the arena's work, and
// the caller's own arithmetic (the VO in the same process) must not inherit the modes.
class FlushDenormalsScope {
 public:
  FlushDenormalsScope() : saved_(_mm_getcsr()) {
    _MM_SET_FLUSH_ZERO_MODE(_MM_FLUSH_ZERO_ON);
    _MM_SET_DENORMALS_ZERO_MODE(_MM_DENORMALS_ZERO_ON);
  }
  ~FlushDenormalsScope() { _mm_setcsr(saved_); }
  FlushDenormalsScope(const FlushDenormalsScope&) = delete;
  FlushDenormalsScope& operator=(const FlushDenormalsScope&) = delete;

 private:
  unsigned saved_;
};

// Embree, without AVX-512, runs a 16-wide call as two 8-wide halves and checks every ray of a
// half that holds any active lane, masked or not (bvh_intersector_hybrid's valid-ray assertion).
// So a lane whose valid flag is 0 must still hold a valid ray: a finite origin, a unit direction
// and an empty interval (tfar < tnear), which traversal skips. Every packet call goes through
// these two functions, which park the inactive lanes first.
inline void park_inactive_lanes(const int* valid, RTCRay16& ray) {
  for (int l = 0; l < 16; ++l) {
    if (valid[l]) continue;
    ray.org_x[l] = ray.org_y[l] = ray.org_z[l] = 0.0f;
    ray.dir_x[l] = 1.0f;
    ray.dir_y[l] = ray.dir_z[l] = 0.0f;
    ray.tnear[l] = 0.0f;
    ray.tfar[l] = -1.0f;
    ray.time[l] = 0.0f;
    ray.mask[l] = 0xFFFFFFFFu;
    ray.id[l] = l;
    ray.flags[l] = 0;
  }
}

inline void intersect16(const int* valid, RTCScene scene, RTCIntersectContext* ctx, RTCRayHit16* rh) {
  park_inactive_lanes(valid, rh->ray);
  for (int l = 0; l < 16; ++l)
    if (!valid[l]) rh->hit.geomID[l] = RTC_INVALID_GEOMETRY_ID;
  rtcIntersect16(valid, scene, ctx, rh);
}

inline void occluded16(const int* valid, RTCScene scene, RTCIntersectContext* ctx, RTCRay16* ray) {
  park_inactive_lanes(valid, *ray);
  rtcOccluded16(valid, scene, ctx, ray);
}

}  // namespace

Lighting parse_lighting(const std::string& name, const std::string& file) {
  if (name == "day") return Lighting::kDay;
  if (name == "nir") return Lighting::kNir;
  if (name == "unlit") return Lighting::kUnlit;
  throw InputError(file, 0, "lighting", "one of day|nir|unlit, got '" + name + "'");
}

const char* lighting_name(Lighting l) {
  switch (l) {
    case Lighting::kDay: return "day";
    case Lighting::kNir: return "nir";
    case Lighting::kUnlit: return "unlit";
  }
  return "?";
}

struct Renderer::Impl {
  Rig rig;
  Lighting lighting;
  RenderSettings settings;
  scenes::SceneDesc desc;
  scenes::ShadingScene shading;
  std::vector<CamData> cams;
  RTCDevice device = nullptr;
  RTCScene scene = nullptr;
  double build_s = 0;
  IsaChoice isa;
  mutable tbb::task_arena arena;
  bool nir = false;
  // Day.
  Vec3f sun_dir = Vec3f::UnitZ();
  float e_sun = 0, e_up = 0, e_ground = 0, sky_z = 0, sky_h = 0, ao_min = 1, inv_ao_h = 0;
  // NIR illuminators (body frame).
  std::vector<Vec3> illum_pos_body, illum_dir_body;
  float illum_i = 0, illum_cos_in = 1, illum_cos_out = 0;
  // Lamps and their 2D culling grid.
  std::vector<LampF> lamps;
  float grid_x0 = 0, grid_y0 = 0, grid_cell = 16.0f;
  int grid_nx = 0, grid_ny = 0;
  std::vector<std::vector<uint32_t>> grid;
  float moon = 0, night_sky = 0;
  // Image textures.
  OIIO::TextureSystem* texsys = nullptr;
  std::vector<OIIO::TextureSystem::TextureHandle*> tex_handles;

  ~Impl() {
    if (scene) rtcReleaseScene(scene);
    if (device) rtcReleaseDevice(device);
    if (texsys) OIIO::TextureSystem::destroy(texsys);
  }

  float sky_radiance(float dz) const {
    switch (lighting) {
      case Lighting::kDay: {
        const float a = 1.0f - std::max(dz, 0.0f);
        return sky_z + (sky_h - sky_z) * a * a * a;
      }
      case Lighting::kNir: return 0.0f;
      case Lighting::kUnlit: return night_sky;
    }
    return 0.0f;
  }

  void build_lamps() {
    const StreetLightOptions& st = settings.lights.street;
    const float cos_in_st = static_cast<float>(std::cos(st.cone_deg * M_PI / 180));
    const float cos_out_st = static_cast<float>(std::cos(std::min(180.0, st.cone_deg + st.edge_deg) * M_PI / 180));
    for (const scenes::Lamp& l : desc.lamps) {
      LampF f{};
      f.px = static_cast<float>(l.position.x());
      f.py = static_cast<float>(l.position.y());
      f.pz = static_cast<float>(l.position.z());
      f.dx = static_cast<float>(l.direction.x());
      f.dy = static_cast<float>(l.direction.y());
      f.dz = static_cast<float>(l.direction.z());
      if (l.street) {
        if (lighting != Lighting::kUnlit) continue;  // street lamps are off by day and in nir
        f.intensity = static_cast<float>(st.intensity_w_sr);
        f.cos_in = st.cone_deg >= 180 ? -1.0f : cos_in_st;
        f.cos_out = st.cone_deg >= 180 ? -1.0f : cos_out_st;
      } else {
        if (lighting == Lighting::kDay) continue;
        f.intensity = static_cast<float>(nir ? l.intensity_nir_w_sr : l.intensity_vis_w_sr);
        f.cos_in = static_cast<float>(l.cos_inner);
        f.cos_out = static_cast<float>(l.cos_outer);
      }
      if (!(f.intensity > 0)) continue;
      f.reach = static_cast<float>(l.reach_m > 0 ? l.reach_m : std::sqrt(f.intensity / st.cutoff_w_m2));
      f.reach2 = f.reach * f.reach;
      lamps.push_back(f);
    }
    if (lamps.empty()) return;
    float x0 = kInf, y0 = kInf, x1 = -kInf, y1 = -kInf;
    for (const LampF& l : lamps) {
      x0 = std::min(x0, l.px - l.reach);
      y0 = std::min(y0, l.py - l.reach);
      x1 = std::max(x1, l.px + l.reach);
      y1 = std::max(y1, l.py + l.reach);
    }
    grid_cell = 16.0f;
    while ((x1 - x0) / grid_cell * (y1 - y0) / grid_cell > 4e6f) grid_cell *= 2;
    grid_x0 = x0;
    grid_y0 = y0;
    grid_nx = std::max(1, static_cast<int>(std::ceil((x1 - x0) / grid_cell)));
    grid_ny = std::max(1, static_cast<int>(std::ceil((y1 - y0) / grid_cell)));
    grid.assign(static_cast<size_t>(grid_nx) * grid_ny, {});
    for (uint32_t i = 0; i < lamps.size(); ++i) {
      const LampF& l = lamps[i];
      const int cx0 = std::clamp(static_cast<int>((l.px - l.reach - x0) / grid_cell), 0, grid_nx - 1);
      const int cx1 = std::clamp(static_cast<int>((l.px + l.reach - x0) / grid_cell), 0, grid_nx - 1);
      const int cy0 = std::clamp(static_cast<int>((l.py - l.reach - y0) / grid_cell), 0, grid_ny - 1);
      const int cy1 = std::clamp(static_cast<int>((l.py + l.reach - y0) / grid_cell), 0, grid_ny - 1);
      for (int cy = cy0; cy <= cy1; ++cy)
        for (int cx = cx0; cx <= cx1; ++cx) {
          // Keep the lamp only in cells its reach circle touches.
          const float qx = std::clamp(l.px, x0 + cx * grid_cell, x0 + (cx + 1) * grid_cell);
          const float qy = std::clamp(l.py, y0 + cy * grid_cell, y0 + (cy + 1) * grid_cell);
          if ((qx - l.px) * (qx - l.px) + (qy - l.py) * (qy - l.py) <= l.reach2)
            grid[static_cast<size_t>(cy) * grid_nx + cx].push_back(i);
        }
    }
  }

  // Lamps whose reach sphere touches the box [lo, hi].
  void lamps_near(const Vec3f& lo, const Vec3f& hi, std::vector<uint32_t>* out) const {
    out->clear();
    if (grid.empty()) return;
    const int cx0 = std::clamp(static_cast<int>(std::floor((lo.x() - grid_x0) / grid_cell)), 0, grid_nx - 1);
    const int cx1 = std::clamp(static_cast<int>(std::floor((hi.x() - grid_x0) / grid_cell)), 0, grid_nx - 1);
    const int cy0 = std::clamp(static_cast<int>(std::floor((lo.y() - grid_y0) / grid_cell)), 0, grid_ny - 1);
    const int cy1 = std::clamp(static_cast<int>(std::floor((hi.y() - grid_y0) / grid_cell)), 0, grid_ny - 1);
    for (int cy = cy0; cy <= cy1; ++cy)
      for (int cx = cx0; cx <= cx1; ++cx)
        for (uint32_t i : grid[static_cast<size_t>(cy) * grid_nx + cx]) {
          const LampF& l = lamps[i];
          const float qx = std::clamp(l.px, lo.x(), hi.x()) - l.px;
          const float qy = std::clamp(l.py, lo.y(), hi.y()) - l.py;
          const float qz = std::clamp(l.pz, lo.z(), hi.z()) - l.pz;
          if (qx * qx + qy * qy + qz * qz <= l.reach2) out->push_back(i);
        }
    if (cx1 > cx0 || cy1 > cy0) {
      std::sort(out->begin(), out->end());
      out->erase(std::unique(out->begin(), out->end()), out->end());
    }
  }

  Pose make_pose(int cam, const SE3& T_world_body) const {
    Pose p;
    const SE3 T_wc = T_world_body * cams[cam].T_body_cam;
    p.R = T_wc.rotation().cast<float>();
    p.o = T_wc.translation().cast<float>();
    if (nir) {
      const Mat3 R = T_world_body.rotation();
      for (size_t k = 0; k < illum_pos_body.size(); ++k) {
        p.illum_pos.push_back((T_world_body * illum_pos_body[k]).cast<float>());
        p.illum_dir.push_back((R * illum_dir_body[k]).cast<float>());
      }
    }
    return p;
  }

  // Traces one packet of primary rays, shades the hits and lights them. radiance[l] receives
  // each lane's radiance, t_hit[l] the hit distance (inf on a miss).
  void shade_packet(Lanes& L, const std::vector<Pose>& poses, float footprint_scale, float* radiance, float* t_hit,
                    RayStats* stats, std::vector<uint32_t>* lamp_buf) const {
    RTCIntersectContext ctx;
    rtcInitIntersectContext(&ctx);
    ctx.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
    RTCRayHit16 rh;
    int nvalid = 0;
    for (int l = 0; l < 16; ++l) {
      set_primary_ray(rh, l, L.ox[l], L.oy[l], L.oz[l], L.dx[l], L.dy[l], L.dz[l]);
      rh.hit.geomID[l] = RTC_INVALID_GEOMETRY_ID;
      nvalid += L.valid[l] != 0;
    }
    if (nvalid == 0) {
      for (int l = 0; l < 16; ++l) radiance[l] = 0.0f, t_hit[l] = kInf;
      return;
    }
    intersect16(L.valid, scene, &ctx, &rh);
    if (stats) stats->primary += nvalid;

    // Hit geometry for all 16 lanes at once (branch-free, so the compiler vectorises it); lanes
    // without a hit compute garbage that no later step reads. Same operations as the per-lane
    // code it replaces: Eigen's norm() sums x^2 + (y^2 + z^2).
    alignas(64) float px[16], py[16], pz[16], nx[16], ny[16], nz[16], fp[16], albedo[16], emit[16], E[16];
    alignas(64) int hitm[16];
    for (int l = 0; l < 16; ++l) {
      hitm[l] = (L.valid[l] != 0) & (rh.hit.geomID[l] != RTC_INVALID_GEOMETRY_ID) ? -1 : 0;
      const float t = rh.ray.tfar[l];
      px[l] = L.ox[l] + t * L.dx[l];
      py[l] = L.oy[l] + t * L.dy[l];
      pz[l] = L.oz[l] + t * L.dz[l];
      // Embree's geometric normal (no vertex fetch), turned to face the viewer, so its winding
      // convention does not matter.
      float gx = rh.hit.Ng_x[l], gy = rh.hit.Ng_y[l], gz = rh.hit.Ng_z[l];
      const float inv = 1.0f / std::sqrt(gx * gx + (gy * gy + gz * gz));
      gx *= inv;
      gy *= inv;
      gz *= inv;
      const float c = -(gx * L.dx[l] + gy * L.dy[l] + gz * L.dz[l]);
      const bool flip = c < 0;
      nx[l] = flip ? -gx : gx;
      ny[l] = flip ? -gy : gy;
      nz[l] = flip ? -gz : gz;
      const float cos_i = flip ? -c : c;
      // Footprint: pixel width at distance t, stretched by obliquity (geometric mean of the
      // two axes of the footprint ellipse).
      fp[l] = t * footprint_scale / std::sqrt(cos_i < 0.05f ? 0.05f : cos_i);
      E[l] = 0.0f;
    }
    // Hits go into one SoA batch, shaded across lanes by scenes::shade_surfaces.
    bool hit[16];
    scenes::SurfaceBatch sb;
    int lane_of[16];
    int nb = 0;
    for (int l = 0; l < 16; ++l) {
      hit[l] = hitm[l] != 0;
      t_hit[l] = hit[l] ? rh.ray.tfar[l] : kInf;
      if (hit[l]) lane_of[nb++] = l;
      else radiance[l] = L.valid[l] ? sky_radiance(L.dz[l]) : 0.0f;
    }
    if (nb == 16) {
      // Every lane hit (the common case): plain copies.
      std::memcpy(sb.px, px, sizeof px);
      std::memcpy(sb.py, py, sizeof py);
      std::memcpy(sb.pz, pz, sizeof pz);
      std::memcpy(sb.nx, nx, sizeof nx);
      std::memcpy(sb.ny, ny, sizeof ny);
      std::memcpy(sb.nz, nz, sizeof nz);
      std::memcpy(sb.footprint, fp, sizeof fp);
    } else {
      for (int k = 0; k < nb; ++k) {
        const int l = lane_of[k];
        sb.px[k] = px[l];
        sb.py[k] = py[l];
        sb.pz[k] = pz[l];
        sb.nx[k] = nx[l];
        sb.ny[k] = ny[l];
        sb.nz[k] = nz[l];
        sb.footprint[k] = fp[l];
      }
    }
    const uint32_t* tri_object = desc.triangle_object.data();
    for (int k = 0; k < nb; ++k) sb.object[k] = tri_object[rh.hit.primID[lane_of[k]]];
    std::memset(sb.u, 0, nb * sizeof(float));
    std::memset(sb.v, 0, nb * sizeof(float));
    if (!desc.uvs.empty())  // only scenes with uv meshes
      for (int k = 0; k < nb; ++k) {
        if (!shading.objects[sb.object[k]].has_uv) continue;
        const int l = lane_of[k];
        const auto& tri = desc.triangles[rh.hit.primID[l]];
        const float bu = rh.hit.u[l], bv = rh.hit.v[l];
        const auto& a = desc.uvs[tri[0]];
        const auto& b = desc.uvs[tri[1]];
        const auto& c = desc.uvs[tri[2]];
        sb.u[k] = (1 - bu - bv) * a.x() + bu * b.x() + bv * c.x();
        sb.v[k] = (1 - bu - bv) * a.y() + bu * b.y() + bv * c.y();
      }
    Vec3f lo = Vec3f::Constant(kInf), hi = Vec3f::Constant(-kInf);
    if (!lamps.empty())
      for (int l = 0; l < 16; ++l)
        if (hit[l]) {
          lo = lo.cwiseMin(Vec3f(px[l], py[l], pz[l]));
          hi = hi.cwiseMax(Vec3f(px[l], py[l], pz[l]));
        }
    sb.n = nb;
    if (nb > 0) scenes::shade_surfaces_variant(shading, &sb, isa.shading_level);
    for (int k = 0; k < nb; ++k) {
      const int l = lane_of[k];
      albedo[l] = nir ? sb.nir[k] : sb.vis[k];
      emit[l] = nir ? sb.emit_nir[k] : sb.emit_vis[k];
      if (texsys && sb.image[k] >= 0) {  // image textures only when the scene has any
        const scenes::PackedObject& obj = shading.objects[sb.object[k]];
        const auto& tri = desc.triangles[rh.hit.primID[l]];
        OIIO::TextureOpt opt;
        // scale_m is one repeat: tile the image (OpenImageIO's default wrap is black outside [0, 1]).
        opt.swrap = opt.twrap = OIIO::TextureOpt::WrapPeriodic;
        float w = sb.img_w[k];
        if (obj.has_uv) {
          // Mesh uv: scale the footprint by the uv density of this triangle.
          const float len = (desc.vertices[tri[1]] - desc.vertices[tri[0]]).norm();
          const float duv = (desc.uvs[tri[1]] - desc.uvs[tri[0]]).norm();
          w = len > 0 ? sb.footprint[k] * duv / len : 0.0f;
        }
        float rgb[3] = {1, 1, 1};
        texsys->texture(tex_handles[sb.image[k]], texsys->get_perthread_info(), opt, sb.img_s[k],
                        1.0f - sb.img_t[k], w, 0, 0, w, 3, rgb);
        albedo[l] *= (rgb[0] + rgb[1] + rgb[2]) * (1.0f / 3.0f);
      }
    }

    const float bias = static_cast<float>(settings.render.shadow_bias_m);
    RTCRay16 sh;
    alignas(64) int svalid[16];
    alignas(64) float contrib[16];
    auto occlusion_pass = [&](bool shadows) {
      int n = 0;
      for (int l = 0; l < 16; ++l) n += svalid[l] != 0;
      if (n == 0) return;
      if (shadows) {
        for (int l = 0; l < 16; ++l) {
          sh.tnear[l] = 0.0f;
          sh.time[l] = 0.0f;
          sh.mask[l] = 0xFFFFFFFFu;
          sh.id[l] = l;
          sh.flags[l] = 0;
        }
        occluded16(svalid, scene, &ctx, &sh);
        if (stats) stats->shadow += n;
      }
      for (int l = 0; l < 16; ++l)
        if (svalid[l] && (!shadows || sh.tfar[l] >= 0.0f)) E[l] += contrib[l];
    };

    if (lighting == Lighting::kDay) {
      const bool shadows = settings.lights.sun.shadows;
      const float sx = sun_dir.x(), sy = sun_dir.y(), sz = sun_dir.z();
      const bool sun_on = e_sun > 0.0f;
      for (int l = 0; l < 16; ++l) {
        // Sky hemisphere term with the canyon occlusion approximation, plus ground bounce.
        const float zr = (pz[l] < 0.0f ? 0.0f : pz[l]) * inv_ao_h;
        const float ao = ao_min + (1.0f - ao_min) * zr / (1.0f + zr);
        const float e = ao * e_up * 0.5f * (1.0f + nz[l]) + e_ground * 0.5f * (1.0f - nz[l]);
        E[l] = hitm[l] ? e : 0.0f;
        const float c = nx[l] * sx + ny[l] * sy + nz[l] * sz;
        svalid[l] = hitm[l] & (c > 0.0f && sun_on ? -1 : 0);
        contrib[l] = e_sun * c;
        sh.org_x[l] = px[l] + bias * nx[l];
        sh.org_y[l] = py[l] + bias * ny[l];
        sh.org_z[l] = pz[l] + bias * nz[l];
        sh.dir_x[l] = sx;
        sh.dir_y[l] = sy;
        sh.dir_z[l] = sz;
        sh.tfar[l] = kInf;
      }
      occlusion_pass(shadows);
    } else {
      // Point-like lights: NIR illuminators on the rig (per pose slot) and lamps near the packet.
      auto light_pass = [&](auto&& light_of_lane, bool shadows) {
        bool any = false;
        for (int l = 0; l < 16; ++l) {
          svalid[l] = 0;
          if (!hit[l]) continue;
          float lx, ly, lz, ax, ay, az, I, cin, cout, reach;
          light_of_lane(l, lx, ly, lz, ax, ay, az, I, cin, cout, reach);
          const float vx = lx - px[l], vy = ly - py[l], vz = lz - pz[l];
          const float d2 = vx * vx + vy * vy + vz * vz;
          if (reach > 0 && d2 >= reach * reach) continue;
          const float d = std::sqrt(d2), inv_d = 1.0f / d;
          const float ux = vx * inv_d, uy = vy * inv_d, uz = vz * inv_d;
          const float cs = nx[l] * ux + ny[l] * uy + nz[l] * uz;
          if (cs <= 0.0f) continue;
          const float cone = cone_factor(-(ux * ax + uy * ay + uz * az), cin, cout);
          if (cone <= 0.0f) continue;
          const float win = reach > 0 ? reach_window(d, reach) : 1.0f;
          contrib[l] = I * cone * win * cs / d2;
          svalid[l] = -1;
          any = true;
          sh.org_x[l] = px[l] + bias * nx[l];
          sh.org_y[l] = py[l] + bias * ny[l];
          sh.org_z[l] = pz[l] + bias * nz[l];
          sh.dir_x[l] = ux;
          sh.dir_y[l] = uy;
          sh.dir_z[l] = uz;
          sh.tfar[l] = d - 2.0f * bias;
        }
        if (any) occlusion_pass(shadows);
      };
      if (nir) {
        for (size_t k = 0; k < illum_pos_body.size(); ++k) {
          light_pass(
              [&](int l, float& lx, float& ly, float& lz, float& ax, float& ay, float& az, float& I, float& cin,
                  float& cout, float& reach) {
                const Pose& P = poses[L.slot[l]];
                lx = P.illum_pos[k].x();
                ly = P.illum_pos[k].y();
                lz = P.illum_pos[k].z();
                ax = P.illum_dir[k].x();
                ay = P.illum_dir[k].y();
                az = P.illum_dir[k].z();
                I = illum_i;
                cin = illum_cos_in;
                cout = illum_cos_out;
                reach = 0.0f;
              },
              settings.lights.nir.shadows);
        }
      } else {
        for (int l = 0; l < 16; ++l)
          if (hit[l]) E[l] = moon * 0.5f * (1.0f + nz[l]);
      }
      if (!lamps.empty() && lo.x() <= hi.x()) {
        lamps_near(lo, hi, lamp_buf);
        for (uint32_t li : *lamp_buf) {
          const LampF& m = lamps[li];
          light_pass(
              [&](int, float& lx, float& ly, float& lz, float& ax, float& ay, float& az, float& I, float& cin,
                  float& cout, float& reach) {
                lx = m.px;
                ly = m.py;
                lz = m.pz;
                ax = m.dx;
                ay = m.dy;
                az = m.dz;
                I = m.intensity;
                cin = m.cos_in;
                cout = m.cos_out;
                reach = m.reach;
              },
              settings.lights.street.shadows);
        }
      }
    }
    constexpr float kInvPi = 0.318309886f;
    for (int k = 0; k < nb; ++k) {
      const int l = lane_of[k];
      radiance[l] = albedo[l] * kInvPi * E[l] + emit[l];
    }
  }
};

Renderer::Renderer(scenes::SceneDesc scene, const Rig& rig, Lighting lighting, const RenderSettings& settings)
    : impl_(std::make_unique<Impl>()) {
  Impl& I = *impl_;
  I.rig = rig;
  I.lighting = lighting;
  I.settings = settings;
  I.desc = std::move(scene);
  I.nir = lighting == Lighting::kNir;
  I.isa = resolve_isa(settings.render);
  const std::string why = I.desc.check();
  if (!why.empty()) throw InputError("scene", 0, "scene", "a consistent scene: " + why);
  if (I.desc.triangles.empty()) throw InputError("scene", 0, "scene", "a scene with at least one triangle");
  if (settings.render.threads > 0) I.arena.initialize(settings.render.threads);
  else I.arena.initialize();

  // Lamp heads glow only when the street lamps are on.
  if (lighting != Lighting::kUnlit) {
    const int lh = I.desc.find_material("lamp_head");
    if (lh >= 0) I.desc.materials[lh].emission_vis = I.desc.materials[lh].emission_nir = 0.0f;
  }
  I.shading = scenes::pack_scene(I.desc);
  // Image textures: open every file now, so a bad one fails before rendering.
  for (size_t m = 0; m < I.desc.materials.size(); ++m) {
    const scenes::Material& mat = I.desc.materials[m];
    if (mat.pattern != scenes::Pattern::kImage) continue;
    auto in = OIIO::ImageInput::open(mat.texture);
    if (!in) throw InputError(mat.texture, 0, "scene.materials." + mat.name + ".texture", "a readable image file");
    in->close();
    if (!I.texsys) {
      I.texsys = OIIO::TextureSystem::create(false);
      I.texsys->attribute("autotile", 64);
      I.texsys->attribute("automip", 1);
    }
    I.shading.materials[m].image = static_cast<int>(I.tex_handles.size());
    I.tex_handles.push_back(I.texsys->get_texture_handle(OIIO::ustring(mat.texture)));
  }

  // Cameras: the rays are exactly what the camera models unproject.
  for (const RigCamera& rc : rig.cameras) {
    CamData c;
    c.camera = rc.camera;
    c.T_body_cam = rc.T_body_cam;
    const int W = rc.camera.width(), H = rc.camera.height();
    c.bearings.resize(static_cast<size_t>(W) * H);
    c.valid.resize(c.bearings.size());
    c.vignette.resize(c.bearings.size());
    const double s = settings.sensor.vignetting;
    for (int y = 0; y < H; ++y)
      for (int x = 0; x < W; ++x) {
        const size_t i = static_cast<size_t>(y) * W + x;
        Vec3 b;
        const bool ok = rc.camera.unproject(Vec2(x, y), &b);
        c.valid[i] = ok;
        c.bearings[i] = ok ? Vec3f(b.cast<float>()) : Vec3f(Vec3f::UnitZ());
        c.vignette[i] = static_cast<float>(ok ? vignetting_factor(s, b) : 1.0);
      }
    c.pixel_angle = static_cast<float>(1.0 / rc.camera.intrinsics()[0]);
    c.ntx = (W + kTile - 1) / kTile;
    const int nty = (H + kTile - 1) / kTile;
    c.packets.resize(static_cast<size_t>(c.ntx) * nty * 16);
    for (int ty = 0; ty < nty; ++ty)
      for (int tx = 0; tx < c.ntx; ++tx)
        for (int k = 0; k < 16; ++k) {
          PacketBearings& B = c.packets[(static_cast<size_t>(ty) * c.ntx + tx) * 16 + k];
          const int px0 = tx * kTile + (k % 4) * kPacket, py0 = ty * kTile + (k / 4) * kPacket;
          for (int l = 0; l < 16; ++l) {
            const int x = px0 + (l & 3), y = py0 + (l >> 2);
            const bool in = x < W && y < H;
            const size_t i = in ? static_cast<size_t>(y) * W + x : 0;
            B.valid[l] = in && c.valid[i] ? -1 : 0;
            B.bx[l] = c.bearings[i].x();
            B.by[l] = c.bearings[i].y();
            B.bz[l] = c.bearings[i].z();
          }
        }
    I.cams.push_back(std::move(c));
  }

  // Lights.
  const SunOptions& sun = settings.lights.sun;
  const double el = sun.elevation_deg * M_PI / 180, az = sun.azimuth_deg * M_PI / 180;
  I.sun_dir = Vec3f(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), std::sin(el));
  I.e_sun = static_cast<float>(sun.irradiance_w_m2);
  I.sky_z = static_cast<float>(sun.sky_zenith_w_m2_sr);
  I.sky_h = static_cast<float>(sun.sky_horizon_w_m2_sr);
  {
    // Irradiance of the sky gradient on an upward face: 2 pi int L(el) sin(el) cos(el) d el.
    double e = 0;
    const int n = 512;
    for (int k = 0; k < n; ++k) {
      const double a = (k + 0.5) * (M_PI / 2) / n;
      e += I.sky_radiance(static_cast<float>(std::sin(a))) * std::sin(a) * std::cos(a) * (M_PI / 2) / n;
    }
    I.e_up = lighting == Lighting::kDay ? static_cast<float>(2 * M_PI * e) : 0.0f;
  }
  I.e_ground = static_cast<float>(sun.ground_albedo * (sun.irradiance_w_m2 * std::sin(el) + I.e_up * sun.ao_min));
  I.ao_min = static_cast<float>(sun.ao_min);
  I.inv_ao_h = static_cast<float>(1.0 / sun.ao_height_m);
  const NirOptions& nr = settings.lights.nir;
  for (int k = 0; k < nr.count; ++k) {
    const double yaw = (nr.yaw_offset_deg + 360.0 * k / nr.count) * M_PI / 180, pitch = nr.pitch_deg * M_PI / 180;
    I.illum_pos_body.push_back(Vec3(nr.radius_m * std::cos(yaw), nr.radius_m * std::sin(yaw), nr.height_m));
    I.illum_dir_body.push_back(Vec3(std::cos(pitch) * std::cos(yaw), std::cos(pitch) * std::sin(yaw), -std::sin(pitch)));
  }
  I.illum_i = static_cast<float>(nr.intensity_w_sr);
  I.illum_cos_in = static_cast<float>(std::cos(nr.cone_deg * M_PI / 180));
  I.illum_cos_out = static_cast<float>(std::cos(std::min(179.0, nr.cone_deg + nr.edge_deg) * M_PI / 180));
  if (!I.nir) I.illum_pos_body.clear(), I.illum_dir_body.clear();
  I.moon = static_cast<float>(settings.lights.street.moon_irradiance_w_m2);
  I.night_sky = static_cast<float>(settings.lights.street.night_sky_w_m2_sr);
  I.build_lamps();

  // Embree scene, built once.
  const auto t0 = std::chrono::steady_clock::now();
  const std::string config = I.isa.embree_config();
  I.device = rtcNewDevice(config.empty() ? nullptr : config.c_str());
  if (!I.device)
    throw std::runtime_error("rtcNewDevice(\"" + config + "\") failed: Embree error " +
                             std::to_string(static_cast<int>(rtcGetDeviceError(nullptr))));
  I.scene = rtcNewScene(I.device);
  rtcSetSceneBuildQuality(I.scene, RTC_BUILD_QUALITY_HIGH);
  RTCGeometry geom = rtcNewGeometry(I.device, RTC_GEOMETRY_TYPE_TRIANGLE);
  float* vb = static_cast<float*>(rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3,
                                                          3 * sizeof(float), I.desc.vertices.size()));
  for (size_t i = 0; i < I.desc.vertices.size(); ++i)
    for (int k = 0; k < 3; ++k) vb[3 * i + k] = I.desc.vertices[i][k];
  unsigned* ib = static_cast<unsigned*>(rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                                                                3 * sizeof(unsigned), I.desc.triangles.size()));
  for (size_t i = 0; i < I.desc.triangles.size(); ++i)
    for (int k = 0; k < 3; ++k) ib[3 * i + k] = I.desc.triangles[i][k];
  rtcCommitGeometry(geom);
  rtcAttachGeometry(I.scene, geom);
  rtcReleaseGeometry(geom);
  I.arena.execute([&] { rtcCommitScene(I.scene); });
  I.build_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

Renderer::~Renderer() = default;

void Renderer::execute(const std::function<void()>& fn) const { impl_->arena.execute(fn); }
const Rig& Renderer::rig() const { return impl_->rig; }
Lighting Renderer::lighting() const { return impl_->lighting; }
Band Renderer::band() const { return impl_->nir ? Band::kNir : Band::kVisible; }
std::vector<Illuminator> Renderer::illuminators() const {
  std::vector<Illuminator> out;
  for (size_t k = 0; k < impl_->illum_pos_body.size(); ++k) {
    Illuminator l;
    l.position_body = impl_->illum_pos_body[k];
    l.axis_body = impl_->illum_dir_body[k].normalized();
    l.intensity_w_sr = impl_->illum_i;
    l.cos_inner = impl_->illum_cos_in;
    l.cos_outer = impl_->illum_cos_out;
    out.push_back(l);
  }
  return out;
}

const std::vector<float>& Renderer::vignette(int cam) const { return impl_->cams.at(cam).vignette; }
double Renderer::build_seconds() const { return impl_->build_s; }
size_t Renderer::num_triangles() const { return impl_->desc.triangles.size(); }
size_t Renderer::num_lamps() const { return impl_->lamps.size(); }
const RenderSettings& Renderer::settings() const { return impl_->settings; }
const IsaChoice& Renderer::isa() const { return impl_->isa; }

void Renderer::render(int cam, const std::vector<SE3>& T_world_body, const SE3& T_world_body_mid, ImageF* radiance,
                      ImageF* depth, RayStats* stats) const {
  const Impl& I = *impl_;
  const CamData& C = I.cams.at(cam);
  const int W = C.camera.width(), H = C.camera.height();
  *radiance = ImageF(W, H);
  if (depth) *depth = ImageF(W, H);
  std::vector<Pose> poses;
  for (const SE3& T : T_world_body) poses.push_back(I.make_pose(cam, T));
  if (poses.empty()) poses.push_back(I.make_pose(cam, T_world_body_mid));
  const int steps = static_cast<int>(poses.size());
  const int spp = I.settings.render.spp;
  const bool centre_only = spp == 1 && steps == 1;
  std::vector<Pose> mid_pose{I.make_pose(cam, T_world_body_mid)};
  // Stratified sub-pixel positions: an n x n jittered grid when spp is a square, else a Latin
  // hypercube (a fixed stride permutation); jitter keyed by (pixel, sample).
  const int root = static_cast<int>(std::lround(std::sqrt(static_cast<double>(spp))));
  const bool square = root * root == spp;
  int stride = 1;
  for (int c : {7, 5, 3, 11, 13})
    if (std::gcd(c, spp) == 1) {
      stride = c;
      break;
    }
  const float footprint_scale = C.pixel_angle / std::sqrt(static_cast<float>(spp));
  const int ntx = (W + kTile - 1) / kTile, nty = (H + kTile - 1) / kTile;
  std::vector<RayStats> tile_stats(static_cast<size_t>(ntx) * nty);

  I.arena.execute([&] {
    tbb::parallel_for(tbb::blocked_range<int>(0, ntx * nty, 1), [&](const tbb::blocked_range<int>& r) {
      const FlushDenormalsScope ftz;
      std::vector<uint32_t> lamp_buf;
      Lanes L;
      float rad[16], th[16], acc[16];
      for (int tile = r.begin(); tile < r.end(); ++tile) {
        RayStats* st = stats ? &tile_stats[tile] : nullptr;
        const int tx0 = (tile % ntx) * kTile, ty0 = (tile / ntx) * kTile;
        for (int py0 = ty0; py0 < std::min(ty0 + kTile, H); py0 += kPacket)
          for (int px0 = tx0; px0 < std::min(tx0 + kTile, W); px0 += kPacket) {
            for (int l = 0; l < 16; ++l) acc[l] = 0.0f;
            for (int s = 0; s < spp; ++s) {
              if (centre_only) {
                const Pose& P = poses[0];
                centre_rays(C, P, px0, py0, L.valid, L.dx, L.dy, L.dz, L.bz);
                for (int l = 0; l < 16; ++l) {
                  L.slot[l] = 0;
                  L.ox[l] = P.o.x();
                  L.oy[l] = P.o.y();
                  L.oz[l] = P.o.z();
                }
              } else
              for (int l = 0; l < 16; ++l) {
                const int x = px0 + (l & 3), y = py0 + (l >> 2);
                L.valid[l] = 0;
                L.slot[l] = 0;
                if (x >= W || y >= H) continue;
                const size_t pi = static_cast<size_t>(y) * W + x;
                Vec3f b;
                // Sub-pixel jitter and blur time key (unused at 1 spp without blur).
                const uint64_t key =
                    centre_only ? 0 : mix64((static_cast<uint64_t>(cam) << 48) ^ (pi << 8) ^ static_cast<uint64_t>(s));
                if (spp == 1) {
                  if (!C.valid[pi]) continue;
                  b = C.bearings[pi];
                } else {
                  const double jx = key_uniform(key, 1), jy = key_uniform(key, 2);
                  double ox, oy;
                  if (square) {
                    ox = ((s % root) + jx) / root;
                    oy = ((s / root) + jy) / root;
                  } else {
                    ox = (s + jx) / spp;
                    oy = ((s * stride + 1) % spp + jy) / spp;
                  }
                  Vec3 bd;
                  if (!C.camera.unproject(Vec2(x + ox - 0.5, y + oy - 0.5), &bd)) continue;
                  b = bd.cast<float>();
                }
                if (steps > 1) {
                  const double u = (s + key_uniform(key, 3)) / spp;
                  L.slot[l] = std::min(steps - 1, static_cast<int>(u * steps));
                }
                const Pose& P = poses[L.slot[l]];
                const Vec3f d = P.R * b;
                L.valid[l] = -1;
                L.ox[l] = P.o.x();
                L.oy[l] = P.o.y();
                L.oz[l] = P.o.z();
                L.dx[l] = d.x();
                L.dy[l] = d.y();
                L.dz[l] = d.z();
                L.bz[l] = b.z();
              }
              I.shade_packet(L, poses, footprint_scale, rad, th, st, &lamp_buf);
              for (int l = 0; l < 16; ++l) acc[l] += rad[l];
              if (depth && centre_only) {
                for (int l = 0; l < 16; ++l) {
                  const int x = px0 + (l & 3), y = py0 + (l >> 2);
                  if (x < W && y < H) depth->at(x, y) = std::isfinite(th[l]) && L.valid[l] ? th[l] * L.bz[l] : 0.0f;
                }
              }
            }
            const float inv = 1.0f / spp;
            float* out = radiance->data.data();
            for (int r = 0; r < 4 && py0 + r < H; ++r) {
              float* row = out + static_cast<size_t>(py0 + r) * W + px0;
              const float v[4] = {acc[4 * r] * inv, acc[4 * r + 1] * inv, acc[4 * r + 2] * inv, acc[4 * r + 3] * inv};
              if (px0 + 4 <= W) std::memcpy(row, v, sizeof v);
              else
                for (int c = 0; px0 + c < W; ++c) row[c] = v[c];
            }
            if (depth && !centre_only) {
              // Depth from the pixel-centre rays at the frame time (no shading needed).
              RTCIntersectContext ctx;
              rtcInitIntersectContext(&ctx);
              ctx.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
              RTCRayHit16 rh;
              float bz[16];
              alignas(64) int valid[16];
              const Pose& P = mid_pose[0];
              for (int l = 0; l < 16; ++l) {
                const int x = px0 + (l & 3), y = py0 + (l >> 2);
                valid[l] = 0;
                bz[l] = 0;
                rh.hit.geomID[l] = RTC_INVALID_GEOMETRY_ID;
                if (x >= W || y >= H) continue;
                const size_t pi = static_cast<size_t>(y) * W + x;
                if (!C.valid[pi]) continue;
                const Vec3f d = P.R * C.bearings[pi];
                valid[l] = -1;
                bz[l] = C.bearings[pi].z();
                set_primary_ray(rh, l, P.o.x(), P.o.y(), P.o.z(), d.x(), d.y(), d.z());
              }
              intersect16(valid, I.scene, &ctx, &rh);
              for (int l = 0; l < 16; ++l) {
                const int x = px0 + (l & 3), y = py0 + (l >> 2);
                if (x >= W || y >= H) continue;
                depth->at(x, y) =
                    valid[l] && rh.hit.geomID[l] != RTC_INVALID_GEOMETRY_ID ? rh.ray.tfar[l] * bz[l] : 0.0f;
              }
              if (st) st->primary += 16;
            }
          }
      }
    });
  });
  if (stats)
    for (const RayStats& s : tile_stats) {
      stats->primary += s.primary;
      stats->shadow += s.shadow;
    }
}

uint64_t Renderer::trace_only(int cam, const SE3& T_world_body) const {
  const Impl& I = *impl_;
  const CamData& C = I.cams.at(cam);
  const int W = C.camera.width(), H = C.camera.height();
  const Pose P = I.make_pose(cam, T_world_body);
  const int ntx = (W + kTile - 1) / kTile, nty = (H + kTile - 1) / kTile;
  std::vector<uint64_t> counts(static_cast<size_t>(ntx) * nty, 0);
  const bool day = I.lighting == Lighting::kDay && I.settings.lights.sun.shadows;
  const float bias = static_cast<float>(I.settings.render.shadow_bias_m);
  I.arena.execute([&] {
    tbb::parallel_for(tbb::blocked_range<int>(0, ntx * nty, 1), [&](const tbb::blocked_range<int>& r) {
      const FlushDenormalsScope ftz;
      RTCIntersectContext ctx;
      rtcInitIntersectContext(&ctx);
      ctx.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
      for (int tile = r.begin(); tile < r.end(); ++tile) {
        const int tx0 = (tile % ntx) * kTile, ty0 = (tile / ntx) * kTile;
        uint64_t n = 0;
        for (int py0 = ty0; py0 < std::min(ty0 + kTile, H); py0 += kPacket)
          for (int px0 = tx0; px0 < std::min(tx0 + kTile, W); px0 += kPacket) {
            RTCRayHit16 rh;
            alignas(64) int valid[16];
            alignas(64) float dx[16], dy[16], dz[16], bz[16];
            n += centre_rays(C, P, px0, py0, valid, dx, dy, dz, bz);
            for (int l = 0; l < 16; ++l) {
              rh.hit.geomID[l] = RTC_INVALID_GEOMETRY_ID;
              set_primary_ray(rh, l, P.o.x(), P.o.y(), P.o.z(), dx[l], dy[l], dz[l]);
            }
            intersect16(valid, I.scene, &ctx, &rh);
            if (!day) continue;
            RTCRay16 sh;
            alignas(64) int sv[16];
            for (int l = 0; l < 16; ++l) {
              sv[l] = 0;
              if (!valid[l] || rh.hit.geomID[l] == RTC_INVALID_GEOMETRY_ID) continue;
              Vec3f ng(rh.hit.Ng_x[l], rh.hit.Ng_y[l], rh.hit.Ng_z[l]);
              ng.normalize();
              if (ng.x() * rh.ray.dir_x[l] + ng.y() * rh.ray.dir_y[l] + ng.z() * rh.ray.dir_z[l] > 0) ng = -ng;
              if (ng.dot(I.sun_dir) <= 0) continue;
              const float t = rh.ray.tfar[l];
              sv[l] = -1;
              sh.org_x[l] = rh.ray.org_x[l] + t * rh.ray.dir_x[l] + bias * ng.x();
              sh.org_y[l] = rh.ray.org_y[l] + t * rh.ray.dir_y[l] + bias * ng.y();
              sh.org_z[l] = rh.ray.org_z[l] + t * rh.ray.dir_z[l] + bias * ng.z();
              sh.dir_x[l] = I.sun_dir.x();
              sh.dir_y[l] = I.sun_dir.y();
              sh.dir_z[l] = I.sun_dir.z();
              sh.tnear[l] = 0.0f;
              sh.tfar[l] = kInf;
              sh.time[l] = 0.0f;
              sh.mask[l] = 0xFFFFFFFFu;
              sh.id[l] = l;
              sh.flags[l] = 0;
              ++n;
            }
            occluded16(sv, I.scene, &ctx, &sh);
          }
        counts[tile] = n;
      }
    });
  });
  uint64_t total = 0;
  for (uint64_t c : counts) total += c;
  return total;
}

bool Renderer::inside_geometry(const Vec3& p) const {
  const Impl& I = *impl_;
  const Vec3f dirs[6] = {Vec3f::UnitX(), -Vec3f::UnitX(), Vec3f::UnitY(), -Vec3f::UnitY(), Vec3f::UnitZ(), -Vec3f::UnitZ()};
  int back = 0, hits = 0;
  for (const Vec3f& d : dirs) {
    RTCIntersectContext ctx;
    rtcInitIntersectContext(&ctx);
    RTCRayHit rh;
    rh.ray.org_x = static_cast<float>(p.x());
    rh.ray.org_y = static_cast<float>(p.y());
    rh.ray.org_z = static_cast<float>(p.z());
    rh.ray.dir_x = d.x();
    rh.ray.dir_y = d.y();
    rh.ray.dir_z = d.z();
    rh.ray.tnear = 0.0f;
    rh.ray.tfar = kInf;
    rh.ray.time = 0.0f;
    rh.ray.mask = 0xFFFFFFFFu;
    rh.ray.id = 0;
    rh.ray.flags = 0;
    rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
    rtcIntersect1(I.scene, &ctx, &rh);
    if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) continue;
    ++hits;
    const auto& tri = I.desc.triangles[rh.hit.primID];
    const Vec3f& v0 = I.desc.vertices[tri[0]];
    const Vec3f n = (I.desc.vertices[tri[1]] - v0).cross(I.desc.vertices[tri[2]] - v0);
    if (n.dot(d) > 0) ++back;  // leaving through the surface: we were inside
  }
  return hits >= 4 && back * 2 > hits;
}

}  // namespace mcvo::renderer
