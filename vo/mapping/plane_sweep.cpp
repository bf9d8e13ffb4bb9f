#include "vo/mapping/plane_sweep.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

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

constexpr double kInvalid = -2.0;  // score of a hypothesis that leaves the partner image

struct View {
  const cv::Mat* image;
  const Camera* camera;
};

// Host patch, zero mean and unit norm, sampled on the square grid around uv.
struct HostPatch {
  std::vector<double> normalized;  // full patch, zero mean, unit norm
  std::vector<double> coarse;      // every stride-th pixel, zero mean, unit norm
  double std = 0;
};

void normalize(std::vector<double>* v) {
  double mean = 0;
  for (double x : *v) mean += x;
  mean /= v->size();
  double n2 = 0;
  for (double& x : *v) {
    x -= mean;
    n2 += x * x;
  }
  const double inv = n2 > 0 ? 1.0 / std::sqrt(n2) : 0.0;
  for (double& x : *v) x *= inv;
}

bool host_patch(const View& host, const Vec2& uv, int r, int stride, HostPatch* patch) {
  const int n = (2 * r + 1) * (2 * r + 1);
  patch->normalized.resize(n);
  double sum = 0, sum2 = 0;
  int i = 0;
  for (int dy = -r; dy <= r; ++dy)
    for (int dx = -r; dx <= r; ++dx) {
      float v;
      if (!sample_bilinear(*host.image, uv.x() + dx, uv.y() + dy, &v)) return false;
      patch->normalized[i++] = v;
      sum += v;
      sum2 += double(v) * v;
    }
  const double mean = sum / n;
  const double var = std::max(0.0, sum2 / n - mean * mean);
  patch->std = std::sqrt(var);
  const double norm = std::sqrt(var * n);
  for (double& v : patch->normalized) v = norm > 0 ? (v - mean) / norm : 0.0;
  patch->coarse.clear();
  for (int dy = -r; dy <= r; dy += stride)
    for (int dx = -r; dx <= r; dx += stride)
      patch->coarse.push_back(patch->normalized[(dy + r) * (2 * r + 1) + (dx + r)]);
  normalize(&patch->coarse);
  return true;
}

class Sweeper {
 public:
  Sweeper(View host, View partner, const SE3& T_partner_host, const PlaneSweepOptions& o)
      : host_(host), partner_(partner), R_(T_partner_host.rotation()),
        t_(T_partner_host.translation()), o_(o) {
  }

  // Hypotheses for one pixel: num_planes, or (uniform spacing, max_step_px > 0) enough planes
  // that consecutive hypotheses move the partner pixel by at most max_step_px along the epipolar
  // curve, capped at max_planes.
  std::vector<double> planes(const Vec3& bearing) const {
    int n = o_.num_planes;
    if (o_.spacing == "uniform" && o_.max_step_px > 0) {
      constexpr int kSamples = 9;  // the curve is bent for fisheye: measure it piecewise
      double length = 0;
      Vec2 prev;
      bool have_prev = false;
      for (int i = 0; i < kSamples; ++i) {
        const double rho = o_.rho_min + (o_.rho_max - o_.rho_min) * i / (kSamples - 1);
        Vec2 q = Vec2::Zero();  // project may leave it unset when it fails
        const bool ok = partner_.camera->project(R_ * bearing + t_ * rho, &q);
        if (ok && have_prev) length += (q - prev).norm();
        prev = q;
        have_prev = ok;
      }
      n = std::clamp(static_cast<int>(std::ceil(length / o_.max_step_px)) + 1, o_.num_planes,
                     std::max(o_.num_planes, o_.max_planes));
    }
    std::vector<double> out(n);
    for (int k = 0; k < n; ++k) {
      const double s = double(k) / (n - 1);
      out[k] = o_.spacing == "geometric" ? o_.rho_min * std::pow(o_.rho_max / o_.rho_min, s)
                                         : o_.rho_min + s * (o_.rho_max - o_.rho_min);
    }
    return out;
  }

  // ZNCC of the host patch against the partner at inverse distance rho; kInvalid if it leaves
  // the partner image. uv_partner receives the projection of the patch centre.
  // stride > 1 scores a subsampled patch (the coarse sweep); the host patch is normalised for it.
  double score(const Vec3 bearings[3], const HostPatch& patch, double rho, Vec2* uv_partner,
               int stride = 1) const {
    Vec2 p[3];
    for (int i = 0; i < 3; ++i)
      if (!partner_.camera->project(R_ * bearings[i] + t_ * rho, &p[i])) return kInvalid;
    const Vec2 ax = p[1] - p[0], ay = p[2] - p[0];
    const int r = o_.patch_radius;
    // The warped patch must stay inside: check its corners (the warp is affine).
    for (int cy = -1; cy <= 1; cy += 2)
      for (int cx = -1; cx <= 1; cx += 2) {
        const Vec2 c = p[0] + ax * (cx * r) + ay * (cy * r);
        if (!(c.x() >= 0 && c.y() >= 0 && c.x() < partner_.image->cols - 1 &&
              c.y() < partner_.image->rows - 1))
          return kInvalid;
      }
    double dot = 0, sum = 0, sum2 = 0;
    int n = 0;
    const std::vector<double>& h = stride == 1 ? patch.normalized : patch.coarse;
    for (int dy = -r; dy <= r; dy += stride)
      for (int dx = -r; dx <= r; dx += stride) {
        const Vec2 q = p[0] + ax * dx + ay * dy;
        float v;
        if (!sample_bilinear(*partner_.image, q.x(), q.y(), &v)) return kInvalid;
        dot += h[n++] * v;
        sum += v;
        sum2 += double(v) * v;
      }
    const double var_n = sum2 - sum * sum / n;
    if (uv_partner) *uv_partner = p[0];
    if (!(var_n > 1e-9)) return -1.0;
    return dot / std::sqrt(var_n);
  }

  PlaneSweepResult sweep(const Vec2& uv, const HostPatch* given_patch = nullptr) const {
    PlaneSweepResult res;
    Vec3 bearings[3];
    if (!host_.camera->unproject(uv, &bearings[0]) ||
        !host_.camera->unproject(uv + Vec2(1, 0), &bearings[1]) ||
        !host_.camera->unproject(uv + Vec2(0, 1), &bearings[2])) {
      res.status = SweepStatus::kOutsideImage;
      return res;
    }
    HostPatch patch;
    if (given_patch) {
      patch = *given_patch;
    } else if (!host_patch(host_, uv, o_.patch_radius, o_.coarse_stride, &patch)) {
      res.status = SweepStatus::kOutsideImage;
      return res;
    }
    if (patch.std < o_.min_patch_std) {
      res.status = SweepStatus::kTextureless;
      return res;
    }
    const std::vector<double> planes_ = planes(bearings[0]);
    const int N = static_cast<int>(planes_.size());
    std::vector<double> s(N);
    int best = -1;
    for (int k = 0; k < N; ++k) {
      s[k] = score(bearings, patch, planes_[k], nullptr, o_.coarse_stride);
      if (s[k] > kInvalid && (best < 0 || s[k] > s[best])) best = k;
    }
    if (best < 0) {
      res.status = SweepStatus::kNoValidPlane;
      return res;
    }
    // Second-best: the highest score outside the best peak's basin (monotone descent from it).
    int lo = best, hi = best;
    while (lo > 0 && s[lo - 1] > kInvalid && s[lo - 1] <= s[lo]) --lo;
    while (hi < N - 1 && s[hi + 1] > kInvalid && s[hi + 1] <= s[hi]) ++hi;
    double second = -1.0;
    for (int k = 0; k < N; ++k)
      if ((k < lo || k > hi) && s[k] > second) second = s[k];
    res.second_score = second;
    res.score = s[best];
    if (best == 0 || best == N - 1 || s[best - 1] <= kInvalid || s[best + 1] <= kInvalid) {
      res.rho = planes_[best];
      res.status = SweepStatus::kAtRangeBoundary;
      return res;
    }
    // Sub-plane refinement: fine steps between the neighbours, then a parabola.
    const int M = o_.refine_steps;
    const double r0 = planes_[best - 1], r1 = planes_[best + 1];
    const int F = 2 * M + 1;
    std::vector<double> fs(F), fr(F);
    int fbest = M;
    for (int j = 0; j < F; ++j) {
      fr[j] = r0 + (r1 - r0) * j / (F - 1);
      fs[j] = o_.coarse_stride == 1 && (j == 0 || j == M || j == F - 1)
                  ? (j == 0 ? s[best - 1] : j == M ? s[best] : s[best + 1])
                  : score(bearings, patch, fr[j], nullptr);
      if (fs[j] > fs[fbest]) fbest = j;
    }
    double rho = fr[fbest];
    double peak = fs[fbest];
    if (fbest > 0 && fbest < F - 1 && fs[fbest - 1] > kInvalid && fs[fbest + 1] > kInvalid) {
      const double a = fs[fbest - 1], b = fs[fbest], c = fs[fbest + 1];
      const double denom = a - 2 * b + c;
      if (denom < 0) {
        const double off = std::clamp(0.5 * (a - c) / denom, -0.5, 0.5);
        rho += off * (fr[1] - fr[0]);
        peak = b - 0.25 * (a - c) * off;
      }
    }
    res.rho = rho;
    res.score = std::min(1.0, peak);
    score(bearings, patch, rho, &res.partner_uv);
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

  const View& host() const { return host_; }

 private:
  View host_, partner_;
  Mat3 R_;
  Vec3 t_;
  const PlaneSweepOptions& o_;
};

}  // namespace

std::vector<PlaneSweepResult> plane_sweep(const cv::Mat& host_image, const Camera& host_camera,
                                          const cv::Mat& partner_image,
                                          const Camera& partner_camera,
                                          const SE3& T_partner_host,
                                          const std::vector<Vec2>& host_pixels,
                                          const PlaneSweepOptions& options) {
  if (const std::string err = options.check(); !err.empty()) throw std::invalid_argument(err);
  if (host_image.type() != CV_32FC1 || partner_image.type() != CV_32FC1)
    throw std::invalid_argument("plane_sweep: images must be CV_32FC1");
  const View host{&host_image, &host_camera}, partner{&partner_image, &partner_camera};
  const Sweeper forward(host, partner, T_partner_host, options);
  const Sweeper reverse(partner, host, T_partner_host.inverse(), options);
  std::vector<PlaneSweepResult> out;
  out.reserve(host_pixels.size());
  for (const Vec2& uv : host_pixels) {
    PlaneSweepResult res = forward.sweep(uv);
    if (res.accepted() && options.left_right_check) {
      // Reverse match from the partner: its best hypothesis must project back onto uv.
      const PlaneSweepResult back = reverse.sweep(res.partner_uv);
      bool ok = back.accepted() || back.status == SweepStatus::kNotUnique ||
                back.status == SweepStatus::kLowScore;
      if (ok) {
        Vec3 f;
        Vec2 uv_back;
        ok = partner_camera.unproject(res.partner_uv, &f) &&
             host_camera.project(T_partner_host.inverse().rotation() * f +
                                     T_partner_host.inverse().translation() * back.rho,
                                 &uv_back) &&
             (uv_back - uv).norm() <= options.left_right_px;
      }
      if (!ok) res.status = SweepStatus::kLeftRightMismatch;
    }
    out.push_back(res);
  }
  return out;
}

}  // namespace mcvo::vo
