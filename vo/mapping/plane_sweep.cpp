#include "vo/mapping/plane_sweep.hpp"

#include <oneapi/tbb/blocked_range.h>
#include <oneapi/tbb/parallel_for.h>
#include <oneapi/tbb/task_arena.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>
#include <variant>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

#include "vo/photometric.hpp"

namespace mcvo::vo {

std::string PlaneSweepOptions::check() const {
  if (!(rho_min > 0)) return "plane_sweep.rho_min must be > 0";
  if (!(rho_max > rho_min)) return "plane_sweep.rho_max must be > rho_min";
  if (num_planes < 8 || num_planes > 1024) return "plane_sweep.num_planes must be in [8, 1024]";
  if (!(max_step_px >= 0)) return "plane_sweep.max_step_px must be >= 0";
  if (max_planes < num_planes || max_planes > 4096)
    return "plane_sweep.max_planes must be in [num_planes, 4096]";
  if (coarse_stride < 1 || coarse_stride > patch_radius) return "plane_sweep.coarse_stride must be in [1, patch_radius]";
  if (spacing != "uniform" && spacing != "geometric")
    return "plane_sweep.spacing must be uniform or geometric";
  if (refine_steps < 1 || refine_steps > 64) return "plane_sweep.refine_steps must be in [1, 64]";
  if (patch_radius < 1 || patch_radius > 8) return "plane_sweep.patch_radius must be in [1, 8]";
  if (!(min_zncc > -1 && min_zncc < 1)) return "plane_sweep.min_zncc must be in (-1, 1)";
  if (!(uniqueness_ratio > 0 && uniqueness_ratio <= 1))
    return "plane_sweep.uniqueness_ratio must be in (0, 1]";
  if (!(min_patch_std >= 0)) return "plane_sweep.min_patch_std must be >= 0";
  if (!(left_right_px > 0)) return "plane_sweep.left_right_px must be > 0";
  if (coarse_level < 0 || coarse_level > 3) return "plane_sweep.coarse_level must be in [0, 3]";
  if (coarse_peaks < 1 || coarse_peaks > 8) return "plane_sweep.coarse_peaks must be in [1, 8]";
  if (num_threads < 1 || num_threads > 64) return "plane_sweep.num_threads must be in [1, 64]";
  return {};
}

const char* to_string(SweepStatus status) {
  switch (status) {
    case SweepStatus::kAccepted: return "accepted";
    case SweepStatus::kOutsideImage: return "outside-image";
    case SweepStatus::kTextureless: return "textureless";
    case SweepStatus::kNoValidPlane: return "no-valid-plane";
    case SweepStatus::kLowScore: return "low-score";
    case SweepStatus::kNotUnique: return "not-unique";
    case SweepStatus::kAtRangeBoundary: return "at-range-boundary";
    case SweepStatus::kLeftRightMismatch: return "left-right-mismatch";
  }
  return "unknown";
}

namespace {

constexpr float kInvalid = -2.0f;   // score of a hypothesis whose patch leaves the partner image
constexpr float kUnscored = -3.0f;  // a full-resolution plane not scored (yet)
constexpr int kMaxSide = 17;        // patch_radius <= 8
constexpr int kMaxPeaks = 8;        // coarse_peaks <= 8
constexpr int kCandidatesPerTask = 16;
// Samples stay this far inside the last pixel centre, so that a bilinear read never passes the
// image's end even after float rounding of the sample position.
constexpr float kEdge = 1e-3f;

struct Vec2f {
  float x = 0, y = 0;
};
Vec2f to_float(const Vec2& v) { return {static_cast<float>(v.x()), static_cast<float>(v.y())}; }

// One pyramid level of an image and the map from full-resolution pixels into it:
// u_l = (u + 0.5) / 2^l - 0.5 (vo/pyramid's convention).
struct Level {
  const float* data = nullptr;
  size_t stride = 0;  // floats per row
  int cols = 0, rows = 0;
  double scale = 1.0, offset = 0.0;

  Level(const cv::Mat& image, int level)
      : data(image.ptr<float>(0)), stride(image.step1()), cols(image.cols), rows(image.rows),
        scale(std::ldexp(1.0, -level)), offset(0.5 * std::ldexp(1.0, -level) - 0.5) {}
  Vec2f at(const Vec2& uv) const {
    return {static_cast<float>(uv.x() * scale + offset), static_cast<float>(uv.y() * scale + offset)};
  }
  // Whether the box c +- (ex, ey) lies where bilinear() may read.
  bool holds(Vec2f c, float ex, float ey) const {
    return c.x - ex >= 0 && c.y - ey >= 0 && c.x + ex < cols - 1 - kEdge && c.y + ey < rows - 1 - kEdge;
  }
  // Bilinear sample at a position holds() accepted (no bounds check here: the hot loop).
  float bilinear(float u, float v) const {
    const int x0 = static_cast<int>(u), y0 = static_cast<int>(v);
    const float fx = u - x0, fy = v - y0;
    const float* r0 = data + y0 * stride + x0;
    const float* r1 = r0 + stride;
    const float top = r0[0] + fx * (r0[1] - r0[0]);
    const float bottom = r1[0] + fx * (r1[1] - r1[0]);
    return top + fy * (bottom - top);
  }
};

// A host patch on a square grid (radius and stride in pixels of its level), zero mean and unit
// norm, as flat arrays of grid offsets and values padded to whole packets of kLanes samples
// (padding: offset 0, value 0, mask 0).
constexpr int kLanes = 4;
constexpr int kMaxSamples = (kMaxSide * kMaxSide + kLanes - 1) / kLanes * kLanes;
struct Patch {
  int radius = 0, stride = 1, n = 0, padded = 0;
  alignas(16) std::array<float, kMaxSamples> ox, oy, h, mask;
};

void set_grid(int radius, int stride, Patch* p) {
  p->radius = radius;
  p->stride = stride;
  p->n = 0;
  for (int dy = -radius; dy <= radius; dy += stride)
    for (int dx = -radius; dx <= radius; dx += stride) {
      p->ox[p->n] = static_cast<float>(dx);
      p->oy[p->n] = static_cast<float>(dy);
      p->mask[p->n] = 1.f;
      ++p->n;
    }
  p->padded = (p->n + kLanes - 1) / kLanes * kLanes;
  for (int i = p->n; i < p->padded; ++i) p->ox[i] = p->oy[i] = p->h[i] = p->mask[i] = 0.f;
}

// Zero mean and unit norm in place (all zero if the values are all equal).
void normalise(float* v, int n) {
  double mean = 0;
  for (int i = 0; i < n; ++i) mean += v[i];
  mean /= n;
  double n2 = 0;
  for (int i = 0; i < n; ++i) n2 += (v[i] - mean) * (v[i] - mean);
  const double inv = n2 > 0 ? 1.0 / std::sqrt(n2) : 0.0;
  for (int i = 0; i < n; ++i) v[i] = static_cast<float>((v[i] - mean) * inv);
}

// Samples `level` on the axis-aligned grid around full-resolution pixel uv; false if it leaves
// the image. Optional: the raw samples, and their standard deviation.
bool sample_patch(const Level& level, const Vec2& uv, int radius, int stride, Patch* p, float* raw = nullptr,
                  double* raw_std = nullptr) {
  const Vec2f c = level.at(uv);
  if (!level.holds(c, radius, radius)) return false;
  set_grid(radius, stride, p);
  double sum = 0, sum2 = 0;
  for (int i = 0; i < p->n; ++i) {
    const float v = level.bilinear(c.x + p->ox[i], c.y + p->oy[i]);
    if (raw) raw[i] = v;
    p->h[i] = v;
    sum += v;
    sum2 += double(v) * v;
  }
  if (raw_std) {
    const double mean = sum / p->n;
    *raw_std = std::sqrt(std::max(0.0, sum2 / p->n - mean * mean));
  }
  normalise(p->h.data(), p->n);
  return true;
}

// Every stride-th sample of a stride-1 patch (the same grid the coarse sweep used at full size).
Patch subsample(const Patch& full, const float* raw, int stride) {
  Patch p;
  set_grid(full.radius, stride, &p);
  const int side = 2 * full.radius + 1;
  int i = 0;
  for (int y = 0; y < side; y += stride)
    for (int x = 0; x < side; x += stride) p.h[i++] = raw[y * side + x];
  normalise(p.h.data(), p.n);
  return p;
}

// ZNCC of the host patch against the partner level sampled on the warped grid c + ax dx + ay dy;
// kInvalid if the grid leaves the image, -1 if the partner samples are all equal. Samples are
// taken relative to the value under the centre, so that float sums keep their precision.
// kLanes samples at a time with one accumulator per lane (SSE2 on x86-64, the same sums in plain
// C++ elsewhere), then the lanes summed in a fixed order.
float zncc(const Level& level, Vec2f c, Vec2f ax, Vec2f ay, const Patch& p) {
  const float r = static_cast<float>(p.radius);
  const float ex = (std::abs(ax.x) + std::abs(ay.x)) * r, ey = (std::abs(ax.y) + std::abs(ay.y)) * r;
  if (!level.holds(c, ex, ey)) return kInvalid;
  const float ref = level.data[static_cast<int>(c.y) * level.stride + static_cast<int>(c.x)];
  alignas(16) float dot[kLanes], sum[kLanes], sum2[kLanes];
#if defined(__SSE2__)
  const __m128 cx = _mm_set1_ps(c.x), cy = _mm_set1_ps(c.y), axx = _mm_set1_ps(ax.x), axy = _mm_set1_ps(ax.y),
               ayx = _mm_set1_ps(ay.x), ayy = _mm_set1_ps(ay.y), vref = _mm_set1_ps(ref);
  __m128 vdot = _mm_setzero_ps(), vsum = _mm_setzero_ps(), vsum2 = _mm_setzero_ps();
  alignas(16) int xs[kLanes], ys[kLanes];
  const __m128 zero = _mm_setzero_ps();
  // The pixel pair (I(x), I(x + 1)) at row offset `row` of lanes k and k + 1, in one register.
  auto pairs = [&](int k, size_t row) {
    const float* p = level.data + ys[k] * level.stride + xs[k] + row;
    const float* q = level.data + ys[k + 1] * level.stride + xs[k + 1] + row;
    return _mm_loadh_pi(_mm_loadl_pi(zero, reinterpret_cast<const __m64*>(p)), reinterpret_cast<const __m64*>(q));
  };
  for (int i = 0; i < p.padded; i += kLanes) {
    const __m128 ox = _mm_load_ps(&p.ox[i]), oy = _mm_load_ps(&p.oy[i]);
    const __m128 u = _mm_add_ps(_mm_add_ps(cx, _mm_mul_ps(axx, ox)), _mm_mul_ps(ayx, oy));
    const __m128 v = _mm_add_ps(_mm_add_ps(cy, _mm_mul_ps(axy, ox)), _mm_mul_ps(ayy, oy));
    const __m128i xi = _mm_cvttps_epi32(u), yi = _mm_cvttps_epi32(v);
    const __m128 fx = _mm_sub_ps(u, _mm_cvtepi32_ps(xi)), fy = _mm_sub_ps(v, _mm_cvtepi32_ps(yi));
    _mm_store_si128(reinterpret_cast<__m128i*>(xs), xi);
    _mm_store_si128(reinterpret_cast<__m128i*>(ys), yi);
    const __m128 t01 = pairs(0, 0), t23 = pairs(2, 0);
    const __m128 b01 = pairs(0, level.stride), b23 = pairs(2, level.stride);
    const __m128 a = _mm_shuffle_ps(t01, t23, _MM_SHUFFLE(2, 0, 2, 0));  // I(x, y) of the four lanes
    const __m128 b = _mm_shuffle_ps(t01, t23, _MM_SHUFFLE(3, 1, 3, 1));  // I(x + 1, y)
    const __m128 cc = _mm_shuffle_ps(b01, b23, _MM_SHUFFLE(2, 0, 2, 0));  // I(x, y + 1)
    const __m128 d = _mm_shuffle_ps(b01, b23, _MM_SHUFFLE(3, 1, 3, 1));  // I(x + 1, y + 1)
    const __m128 top = _mm_add_ps(a, _mm_mul_ps(fx, _mm_sub_ps(b, a)));
    const __m128 bottom = _mm_add_ps(cc, _mm_mul_ps(fx, _mm_sub_ps(d, cc)));
    const __m128 x = _mm_mul_ps(_mm_sub_ps(_mm_add_ps(top, _mm_mul_ps(fy, _mm_sub_ps(bottom, top))), vref),
                                _mm_load_ps(&p.mask[i]));
    vdot = _mm_add_ps(vdot, _mm_mul_ps(_mm_load_ps(&p.h[i]), x));
    vsum = _mm_add_ps(vsum, x);
    vsum2 = _mm_add_ps(vsum2, _mm_mul_ps(x, x));
  }
  _mm_store_ps(dot, vdot);
  _mm_store_ps(sum, vsum);
  _mm_store_ps(sum2, vsum2);
#else
  for (int k = 0; k < kLanes; ++k) dot[k] = sum[k] = sum2[k] = 0.f;
  for (int i = 0; i < p.padded; i += kLanes)
    for (int k = 0; k < kLanes; ++k) {
      const float u = c.x + ax.x * p.ox[i + k] + ay.x * p.oy[i + k];
      const float v = c.y + ax.y * p.ox[i + k] + ay.y * p.oy[i + k];
      const float x = (level.bilinear(u, v) - ref) * p.mask[i + k];
      dot[k] += p.h[i + k] * x;
      sum[k] += x;
      sum2[k] += x * x;
    }
#endif
  const float d = (dot[0] + dot[1]) + (dot[2] + dot[3]);
  const float s = (sum[0] + sum[1]) + (sum[2] + sum[3]);
  const float s2 = (sum2[0] + sum2[1]) + (sum2[2] + sum2[3]);
  const float var_n = s2 - s * s / static_cast<float>(p.n);
  if (!(var_n > 1e-6f)) return -1.0f;
  return d / std::sqrt(var_n);
}

// A host pixel's unit bearing and its derivatives per host pixel (central differences), rotated
// into the partner frame: plane rho maps the host pixel to project(f + t rho), and the patch
// around it, to first order, along J (dfx, dfy) with J the projection's Jacobian there.
struct Ray {
  Vec3 f, dfx, dfy;
};

// Scores per plane of one candidate, reused from candidate to candidate.
struct Scratch {
  std::vector<float> coarse, full;
};

// The sweep from a host view into a partner whose camera model (the inner loop's projection) is
// PartnerModel.
template <class PartnerModel>
class Sweeper {
 public:
  Sweeper(const std::vector<cv::Mat>& host_levels, const Camera& host_camera,
          const std::vector<cv::Mat>& partner_levels, const PartnerModel& partner_model, const SE3& T_partner_host,
          const PlaneSweepOptions& o)
      : host_camera_(host_camera), partner_model_(partner_model), R_(T_partner_host.rotation()),
        t_(T_partner_host.translation()), o_(o), log_ratio_(std::log(o.rho_max / o.rho_min)) {
    for (size_t l = 0; l < host_levels.size(); ++l) host_.emplace_back(host_levels[l], static_cast<int>(l));
    for (size_t l = 0; l < partner_levels.size(); ++l) partner_.emplace_back(partner_levels[l], static_cast<int>(l));
  }

  // with_side_lobes = false leaves the side lobes out of second_score: for the left-right check,
  // which takes kNotUnique and kAccepted alike, they cannot change the outcome.
  PlaneSweepResult sweep(const Vec2& uv, Scratch* scratch, bool with_side_lobes = true) const {
    PlaneSweepResult res;
    Ray ray;
    Patch full;
    std::array<float, kMaxSide * kMaxSide> raw;
    double raw_std = 0;
    if (!ray_at(uv, &ray) || !sample_patch(host_[0], uv, o_.patch_radius, 1, &full, raw.data(), &raw_std)) {
      res.status = SweepStatus::kOutsideImage;
      return res;
    }
    if (raw_std < o_.min_patch_std) {
      res.status = SweepStatus::kTextureless;
      return res;
    }
    const Patch fine_coarse = subsample(full, raw.data(), o_.coarse_stride);
    Patch coarse;
    const int level = coarse_level_for(uv, &coarse);
    const Patch& coarse_patch = level > 0 ? coarse : fine_coarse;
    const int n = plane_count(ray.f, level);
    std::vector<float>& s = scratch->full;
    s.assign(n, kUnscored);
    if (!sweep_coarse(ray, coarse_patch, level, n, scratch)) {
      res.status = SweepStatus::kNoValidPlane;
      return res;
    }
    double second = -1.0;
    const int best = rescore_peaks(ray, fine_coarse, level, n, with_side_lobes, scratch, &second);
    if (best < 0) {
      res.status = SweepStatus::kNoValidPlane;
      return res;
    }
    res.second_score = second;
    res.score = s[best];
    if (best == 0 || best == n - 1 || s[best - 1] <= kInvalid || s[best + 1] <= kInvalid) {
      res.rho = plane_rho(best, n);
      res.status = SweepStatus::kAtRangeBoundary;
      return res;
    }
    double peak = 0;
    res.rho = refine(ray, full, plane_rho(best - 1, n), plane_rho(best + 1, n), &peak);
    res.score = std::min(1.0, peak);
    partner_model_.project(ray.f + t_ * res.rho, &res.partner_uv);
    if (res.score < o_.min_zncc) {
      res.status = SweepStatus::kLowScore;
      return res;
    }
    if ((1.0 - res.score) > o_.uniqueness_ratio * (1.0 - second)) {
      res.status = SweepStatus::kNotUnique;
      return res;
    }
    res.status = SweepStatus::kAccepted;
    return res;
  }

 private:
  bool ray_at(const Vec2& uv, Ray* ray) const {
    Vec3 f, l, r, u, d;
    if (!host_camera_.unproject(uv, &f) || !host_camera_.unproject(uv - Vec2(1, 0), &l) ||
        !host_camera_.unproject(uv + Vec2(1, 0), &r) || !host_camera_.unproject(uv - Vec2(0, 1), &u) ||
        !host_camera_.unproject(uv + Vec2(0, 1), &d))
      return false;
    ray->f = R_ * f;
    ray->dfx = R_ * (0.5 * (r - l));
    ray->dfy = R_ * (0.5 * (d - u));
    return true;
  }

  // The level of the coarse sweep for this pixel: coarse_level, or 0 where the host patch at that
  // level would leave the image (near the border) or the pyramids are shallower.
  int coarse_level_for(const Vec2& uv, Patch* coarse) const {
    const int level = std::min({o_.coarse_level, static_cast<int>(host_.size()) - 1,
                                static_cast<int>(partner_.size()) - 1});
    if (level <= 0) return 0;
    return sample_patch(host_[level], uv, o_.patch_radius, o_.coarse_stride, coarse) ? level : 0;
  }

  // Full-resolution hypotheses: num_planes, or (uniform spacing, max_step_px > 0) enough planes
  // that consecutive hypotheses move the partner pixel by at most max_step_px along the epipolar
  // curve, capped at max_planes; then rounded up so that every 2^level-th plane, both ends
  // included, forms the coarse sweep.
  int plane_count(const Vec3& f, int level) const {
    int n = o_.num_planes;
    if (o_.spacing == "uniform" && o_.max_step_px > 0) {
      constexpr int kSamples = 9;  // the curve is bent for fisheye: measure it piecewise
      double length = 0;
      Vec2 prev = Vec2::Zero();
      bool have_prev = false;
      for (int i = 0; i < kSamples; ++i) {
        const double rho = o_.rho_min + (o_.rho_max - o_.rho_min) * i / (kSamples - 1);
        Vec2 q = Vec2::Zero();
        const bool ok = partner_model_.project(f + t_ * rho, &q);
        if (ok && have_prev) length += (q - prev).norm();
        prev = q;
        have_prev = ok;
      }
      n = std::clamp(static_cast<int>(std::ceil(length / o_.max_step_px)) + 1, o_.num_planes,
                     std::max(o_.num_planes, o_.max_planes));
    }
    const int step = 1 << level;
    return (n - 1 + step - 1) / step * step + 1;
  }

  double plane_rho(int k, int n) const {
    const double s = double(k) / (n - 1);
    return o_.spacing == "geometric" ? o_.rho_min * std::exp(s * log_ratio_)
                                     : o_.rho_min + s * (o_.rho_max - o_.rho_min);
  }

  // ZNCC at inverse distance rho with the patch at `level`; kInvalid where it does not project.
  float score(const Ray& ray, double rho, const Patch& patch, int level) const {
    Vec2 c;
    Mat23 J;
    if (!partner_model_.project(ray.f + t_ * rho, &c, &J)) return kInvalid;
    // Partner pixels per host pixel are the same at every level (both sides are halved).
    const Level& L = partner_[level];
    return zncc(L, L.at(c), to_float(J * ray.dfx), to_float(J * ray.dfy), patch);
  }

  // Scores every 2^level-th plane at `level` into scratch->coarse (and, at level 0, into
  // scratch->full, which they are); false if none is valid.
  bool sweep_coarse(const Ray& ray, const Patch& patch, int level, int n, Scratch* scratch) const {
    const int step = 1 << level;
    const int m = (n - 1) / step + 1;
    std::vector<float>& c = scratch->coarse;
    c.resize(m);
    bool any = false;
    for (int k = 0; k < m; ++k) {
      c[k] = score(ray, plane_rho(k * step, n), patch, level);
      any |= c[k] > kInvalid;
      if (level == 0) scratch->full[k] = c[k];
    }
    return any;
  }

  // The coarse curve's peaks, best first: the best score, then the best outside its basin
  // (monotone descent from it), and so on; at most `count`.
  int coarse_peaks(const std::vector<float>& c, int count, std::array<int, kMaxPeaks>* peaks) const {
    std::array<int, kMaxPeaks> lo{}, hi{};
    int found = 0;
    const int m = static_cast<int>(c.size());
    while (found < count) {
      int best = -1;
      for (int k = 0; k < m; ++k) {
        bool taken = false;
        for (int p = 0; p < found && !taken; ++p) taken = k >= lo[p] && k <= hi[p];
        if (!taken && c[k] > kInvalid && (best < 0 || c[k] > c[best])) best = k;
      }
      if (best < 0) break;
      int a = best, b = best;
      while (a > 0 && c[a - 1] > kInvalid && c[a - 1] <= c[a]) --a;
      while (b < m - 1 && c[b + 1] > kInvalid && c[b + 1] <= c[b]) ++b;
      (*peaks)[found] = best;
      lo[found] = a;
      hi[found] = b;
      ++found;
    }
    return found;
  }

  // Full-resolution score of plane k (stride-subsampled patch), scored on first use.
  float full_at(const Ray& ray, const Patch& patch, int k, int n, std::vector<float>* s) const {
    if ((*s)[k] == kUnscored) (*s)[k] = score(ray, plane_rho(k, n), patch, 0);
    return (*s)[k];
  }

  // Full-resolution local maximum near plane `start`: the planes within +-radius, then onwards
  // while the best sits at the window's edge and the next plane is higher. -1 if no plane there
  // is valid. Neighbours of the result are scored.
  int climb(const Ray& ray, const Patch& patch, int start, int radius, int n, std::vector<float>* s) const {
    auto at = [&](int k) { return full_at(ray, patch, k, n, s); };
    int lo = std::max(0, start - radius), hi = std::min(n - 1, start + radius);
    int best = -1;
    for (int k = lo; k <= hi; ++k)
      if (at(k) > kInvalid && (best < 0 || (*s)[k] > (*s)[best])) best = k;
    if (best < 0) return -1;
    while (best == lo && lo > 0 && at(lo - 1) > (*s)[best]) best = --lo;
    while (best == hi && hi < n - 1 && at(hi + 1) > (*s)[best]) best = ++hi;
    if (best > 0) at(best - 1);
    if (best < n - 1) at(best + 1);
    return best;
  }

  // The winner among the coarse peaks re-scored at full resolution (a plane index of the full
  // set), with the best score of the other peaks in *second (-1 if there is none).
  int rescore_peaks(const Ray& ray, const Patch& patch, int level, int n, bool with_side_lobes, Scratch* scratch,
                    double* second) const {
    std::array<int, kMaxPeaks> peaks{};
    const int count = coarse_peaks(scratch->coarse, level == 0 ? 2 : o_.coarse_peaks, &peaks);
    std::vector<float>& s = scratch->full;
    const int step = 1 << level;
    std::array<int, kMaxPeaks> at{};
    int winner = -1;
    for (int p = 0; p < count; ++p) {
      at[p] = level == 0 ? peaks[p] : climb(ray, patch, peaks[p] * step, step, n, &s);
      if (at[p] >= 0 && (winner < 0 || s[at[p]] > s[at[winner]])) winner = p;
    }
    if (winner < 0) return -1;
    *second = level > 0 && with_side_lobes ? side_lobes(ray, patch, at[winner], n, 4 * step, &s) : -1.0;
    for (int p = 0; p < count; ++p)
      if (p != winner && at[p] >= 0 && at[p] != at[winner]) *second = std::max<double>(*second, s[at[p]]);
    return at[winner];
  }

  // The peaks right beside the best one's full-resolution basin (monotone descent from it): the
  // coarse curve smooths them into the best peak's basin, while the single-level sweep counted
  // them as other peaks, and uniqueness should still see them. From each edge of the basin, climb
  // the rise beyond it for at most `reach` planes. The higher lobe's score, -1 if there is none.
  float side_lobes(const Ray& ray, const Patch& patch, int best, int n, int reach, std::vector<float>* s) const {
    auto at = [&](int k) { return k >= 0 && k < n ? full_at(ray, patch, k, n, s) : kInvalid; };
    float lobe = -1.0f;
    for (int dir : {-1, 1}) {
      int edge = best;
      for (int i = 0; i < 2 * reach && at(edge + dir) > kInvalid && (*s)[edge + dir] <= (*s)[edge]; ++i) edge += dir;
      int top = edge + dir;
      if (at(top) <= kInvalid || (*s)[top] <= (*s)[edge]) continue;  // the range ends, or the basin is longer
      for (int i = 0; i < reach && at(top + dir) > (*s)[top]; ++i) top += dir;
      lobe = std::max(lobe, (*s)[top]);
    }
    return lobe;
  }

  // Sub-plane refinement with the full patch between the neighbours r0, r1 of the best plane:
  // the best of 2 refine_steps + 1 sub-steps by halving the interval around the best so far, then
  // a parabola through it and its neighbours. Returns rho, and the peak score in *peak.
  double refine(const Ray& ray, const Patch& full, double r0, double r1, double* peak) const {
    const int M = o_.refine_steps, F = 2 * M + 1;
    std::array<float, 129> fs;
    std::fill(fs.begin(), fs.begin() + F, kUnscored);
    auto rho_at = [&](int j) { return r0 + (r1 - r0) * j / (F - 1); };
    auto at = [&](int j) {
      if (fs[j] == kUnscored) fs[j] = score(ray, rho_at(j), full, 0);
      return fs[j];
    };
    int best = M;
    at(M);
    if (at(0) > fs[best]) best = 0;
    if (at(F - 1) > fs[best]) best = F - 1;
    for (int h = (M + 1) / 2;; h = (h + 1) / 2) {
      const int c = best;
      if (c - h >= 0 && at(c - h) > fs[best]) best = c - h;
      if (c + h < F && at(c + h) > fs[best]) best = c + h;
      if (h == 1) break;
    }
    double rho = rho_at(best);
    *peak = fs[best];
    if (best > 0 && best < F - 1 && at(best - 1) > kInvalid && at(best + 1) > kInvalid) {
      const double a = fs[best - 1], b = fs[best], c = fs[best + 1];
      const double denom = a - 2 * b + c;
      if (denom < 0) {
        const double off = std::clamp(0.5 * (a - c) / denom, -0.5, 0.5);
        rho += off * (r1 - r0) / (F - 1);
        *peak = b - 0.25 * (a - c) * off;
      }
    }
    return rho;
  }

  const Camera& host_camera_;
  const PartnerModel& partner_model_;
  std::vector<Level> host_, partner_;
  Mat3 R_;
  Vec3 t_;
  const PlaneSweepOptions& o_;
  double log_ratio_;
};

// Level 0 and the halvings up to `levels` - 1: the given pyramid's where it has them.
std::vector<cv::Mat> levels_of(const cv::Mat& image, const std::vector<cv::Mat>* given, int levels, int min_side) {
  std::vector<cv::Mat> out{image};
  for (int l = 1; l < levels; ++l) {
    if (given && l < static_cast<int>(given->size()) && (*given)[l].type() == CV_32FC1) {
      out.push_back((*given)[l]);
    } else {
      if (out.back().cols / 2 < min_side || out.back().rows / 2 < min_side) break;
      out.push_back(half_resolution(out.back()));
    }
  }
  return out;
}

// Runs fn(i) for i in [0, n) in fixed tasks of kCandidatesPerTask; every call writes only its
// own result, so the schedule cannot change the output.
template <typename F>
void for_candidates(int n, int threads, const F& fn) {
  const int tasks = (n + kCandidatesPerTask - 1) / kCandidatesPerTask;
  auto task = [&](int t, Scratch* scratch) {
    const int end = std::min(n, (t + 1) * kCandidatesPerTask);
    for (int i = t * kCandidatesPerTask; i < end; ++i) fn(i, scratch);
  };
  if (threads <= 1 || tasks <= 1) {
    Scratch scratch;
    for (int t = 0; t < tasks; ++t) task(t, &scratch);
    return;
  }
  tbb::task_arena arena(threads);
  arena.execute([&] {
    tbb::parallel_for(tbb::blocked_range<int>(0, tasks, 1),
                      [&](const tbb::blocked_range<int>& r) {
                        Scratch scratch;
                        for (int t = r.begin(); t < r.end(); ++t) task(t, &scratch);
                      },
                      tbb::simple_partitioner());
  });
}

template <class HostModel, class PartnerModel>
std::vector<PlaneSweepResult> sweep_all(const std::vector<cv::Mat>& host_levels, const Camera& host_camera,
                                        const HostModel& host_model, const std::vector<cv::Mat>& partner_levels,
                                        const Camera& partner_camera, const PartnerModel& partner_model,
                                        const SE3& T_partner_host, const std::vector<Vec2>& host_pixels,
                                        const PlaneSweepOptions& o) {
  const SE3 T_host_partner = T_partner_host.inverse();
  const Sweeper<PartnerModel> forward(host_levels, host_camera, partner_levels, partner_model, T_partner_host, o);
  const Sweeper<HostModel> reverse(partner_levels, partner_camera, host_levels, host_model, T_host_partner, o);
  std::vector<PlaneSweepResult> out(host_pixels.size());
  for_candidates(static_cast<int>(host_pixels.size()), o.num_threads, [&](int i, Scratch* scratch) {
    const Vec2& uv = host_pixels[i];
    PlaneSweepResult res = forward.sweep(uv, scratch);
    if (res.accepted() && o.left_right_check) {
      // Reverse match from the partner: its best hypothesis must project back onto uv.
      const PlaneSweepResult back = reverse.sweep(res.partner_uv, scratch, false);
      bool ok = back.accepted() || back.status == SweepStatus::kNotUnique || back.status == SweepStatus::kLowScore;
      if (ok) {
        Vec3 f;
        Vec2 uv_back;
        ok = partner_camera.unproject(res.partner_uv, &f) &&
             host_model.project(T_host_partner.rotation() * f + T_host_partner.translation() * back.rho, &uv_back) &&
             (uv_back - uv).norm() <= o.left_right_px;
      }
      if (!ok) res.status = SweepStatus::kLeftRightMismatch;
    }
    out[i] = res;
  });
  return out;
}

}  // namespace

std::vector<PlaneSweepResult> plane_sweep(const cv::Mat& host_image, const Camera& host_camera,
                                          const cv::Mat& partner_image, const Camera& partner_camera,
                                          const SE3& T_partner_host, const std::vector<Vec2>& host_pixels,
                                          const PlaneSweepOptions& options, const std::vector<cv::Mat>* host_levels,
                                          const std::vector<cv::Mat>* partner_levels) {
  if (const std::string err = options.check(); !err.empty()) throw std::invalid_argument(err);
  if (host_image.type() != CV_32FC1 || partner_image.type() != CV_32FC1)
    throw std::invalid_argument("plane_sweep: images must be CV_32FC1");
  // A coarse level only where the patch still has room in it.
  const int min_side = 4 * (2 * options.patch_radius + 1);
  const std::vector<cv::Mat> host = levels_of(host_image, host_levels, options.coarse_level + 1, min_side);
  const std::vector<cv::Mat> partner = levels_of(partner_image, partner_levels, options.coarse_level + 1, min_side);
  return std::visit(
      [&](const auto& host_model, const auto& partner_model) {
        return sweep_all(host, host_camera, host_model, partner, partner_camera, partner_model, T_partner_host,
                         host_pixels, options);
      },
      host_camera.model(), partner_camera.model());
}

}  // namespace mcvo::vo
