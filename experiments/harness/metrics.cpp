#include "experiments/harness/metrics.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "core/error.hpp"
#include "core/tracking_contract.hpp"

namespace mcvo::harness {
namespace {
constexpr double kRadToDeg = 180.0 / M_PI;

// KITTI devkit rotationError: acos of the clamped (trace - 1) / 2.
double kitti_rotation_error(const SE3& E) {
  const Mat3 R = E.rotation();
  const double d = 0.5 * (R(0, 0) + R(1, 1) + R(2, 2) - 1.0);
  return std::acos(std::max(std::min(d, 1.0), -1.0));
}
}  // namespace

Stats compute_stats(const std::vector<double>& v) {
  Stats s;
  s.n = v.size();
  if (v.empty()) return s;
  std::vector<double> sorted = v;
  std::sort(sorted.begin(), sorted.end());
  const size_t n = v.size();
  s.min = sorted.front();
  s.max = sorted.back();
  s.median = n % 2 ? sorted[n / 2] : 0.5 * (sorted[n / 2 - 1] + sorted[n / 2]);
  double sum = 0, sq = 0;
  for (double x : v) {
    sum += x;
    sq += x * x;
  }
  s.mean = sum / double(n);
  s.rmse = std::sqrt(sq / double(n));
  double var = 0;
  for (double x : v) var += (x - s.mean) * (x - s.mean);
  s.std = std::sqrt(var / double(n));
  return s;
}

std::vector<double> cumulative_distance(const std::vector<SE3>& poses) {
  std::vector<double> d(poses.size(), 0.0);
  for (size_t i = 1; i < poses.size(); ++i) {
    d[i] = d[i - 1] + (poses[i].translation() - poses[i - 1].translation()).norm();
  }
  return d;
}

AteResult compute_ate(const std::vector<SE3>& gt, const std::vector<SE3>& est) {
  AteResult r;
  const size_t n = std::min(gt.size(), est.size());
  r.trans_err_m.resize(n);
  r.rot_err_deg.resize(n);
  for (size_t i = 0; i < n; ++i) {
    r.trans_err_m[i] = (est[i].translation() - gt[i].translation()).norm();
    r.rot_err_deg[i] = (gt[i].inverse() * est[i]).rotation_angle() * kRadToDeg;
  }
  r.trans_m = compute_stats(r.trans_err_m);
  r.rot_deg = compute_stats(r.rot_err_deg);
  return r;
}

std::string RpeOptions::check() const {
  if (!(delta > 0) || !std::isfinite(delta)) return "delta must be > 0";
  if (unit == DeltaUnit::kFrames && delta != std::floor(delta)) return "delta in frames must be an integer";
  if (!(rel_tol >= 0)) return "rel_tol must be >= 0";
  return "";
}

std::vector<std::pair<size_t, size_t>> rpe_pairs(const std::vector<SE3>& gt, const RpeOptions& o) {
  std::vector<std::pair<size_t, size_t>> pairs;
  const size_t n = gt.size();
  if (n < 2) return pairs;
  if (o.unit == DeltaUnit::kFrames) {
    const size_t d = static_cast<size_t>(o.delta);
    if (o.all_pairs) {
      for (size_t i = 0; i + d < n; ++i) pairs.emplace_back(i, i + d);
    } else {
      for (size_t i = 0; i + d < n; i += d) pairs.emplace_back(i, i + d);
    }
    return pairs;
  }
  const std::vector<double> dist = cumulative_distance(gt);
  if (o.all_pairs) {
    const double tol = o.rel_tol * o.delta;
    for (size_t i = 0; i + 1 < n; ++i) {
      // First index at or beyond the target distance; the nearest is it or its predecessor.
      const double target = dist[i] + o.delta;
      auto it = std::lower_bound(dist.begin() + static_cast<long>(i) + 1, dist.end(), target);
      size_t best = n;
      double best_err = 1e300;
      for (int k = -1; k <= 0; ++k) {
        const long j = static_cast<long>(it - dist.begin()) + k;
        if (j <= static_cast<long>(i) || j >= static_cast<long>(n)) continue;
        const double err = std::abs(dist[j] - target);
        if (err < best_err) {
          best_err = err;
          best = static_cast<size_t>(j);
        }
      }
      if (best < n && best_err <= tol) pairs.emplace_back(i, best);
    }
  } else {
    // evo: walk the path, mark a frame each time the distance since the last mark reaches delta.
    std::vector<size_t> ids;
    double run = 0.0;
    for (size_t i = 0; i < n; ++i) {
      if (i > 0) run += (gt[i].translation() - gt[i - 1].translation()).norm();
      if (run >= o.delta) {
        ids.push_back(i);
        run = 0.0;
      }
    }
    for (size_t k = 0; k + 1 < ids.size(); ++k) pairs.emplace_back(ids[k], ids[k + 1]);
  }
  return pairs;
}

RpeResult compute_rpe(const std::vector<SE3>& gt, const std::vector<SE3>& est, const RpeOptions& o) {
  if (const std::string why = o.check(); !why.empty()) throw InputError("", 0, "rpe", why);
  RpeResult r;
  r.pairs = rpe_pairs(gt, o);
  std::vector<double> te, re;
  for (const auto& [i, j] : r.pairs) {
    const SE3 E = (gt[i].inverse() * gt[j]).inverse() * (est[i].inverse() * est[j]);
    te.push_back(E.translation().norm());
    re.push_back(E.rotation_angle() * kRadToDeg);
  }
  r.trans_m = compute_stats(te);
  r.rot_deg = compute_stats(re);
  return r;
}

std::string KittiOptions::check() const {
  if (step_frames < 1) return "step_frames must be >= 1";
  for (double l : lengths_m) if (!(l > 0)) return "segment lengths must be > 0";
  for (double p : percents) if (!(p > 0 && p <= 100)) return "segment percentages must be in (0, 100]";
  return "";
}

KittiOptions parse_kitti_segments(const std::string& s, const std::string& what) {
  KittiOptions o;
  o.lengths_m.clear();
  size_t pos = 0;
  int n_pct = 0, n_len = 0;
  while (pos <= s.size()) {
    size_t e = s.find(',', pos);
    if (e == std::string::npos) e = s.size();
    std::string tok = s.substr(pos, e - pos);
    pos = e + 1;
    if (tok.empty()) throw InputError("", 0, what, "a comma-separated list like 100,200 or 10%,20%");
    const bool pct = tok.back() == '%';
    if (pct) tok.pop_back();
    double v = 0;
    try {
      size_t used = 0;
      v = std::stod(tok, &used);
      if (used != tok.size()) throw std::invalid_argument(tok);
    } catch (const std::exception&) {
      throw InputError("", 0, what, "numbers (meters) or percentages, got '" + tok + "'");
    }
    if (pct) {
      o.percents.push_back(v);
      ++n_pct;
    } else {
      o.lengths_m.push_back(v);
      ++n_len;
    }
  }
  if (n_pct > 0 && n_len > 0) throw InputError("", 0, what, "either all lengths or all percentages");
  o.fallback_to_percents = false;  // the user chose
  if (const std::string why = o.check(); !why.empty()) throw InputError("", 0, what, why);
  return o;
}

namespace {
std::vector<KittiSegment> kitti_segments(const std::vector<SE3>& gt, const std::vector<SE3>& est,
                                         const std::vector<double>& dist,
                                         const std::vector<double>& lengths, int step) {
  std::vector<KittiSegment> out;
  const size_t n = std::min(gt.size(), est.size());
  for (size_t first = 0; first < n; first += static_cast<size_t>(step)) {
    for (double len : lengths) {
      // devkit lastFrameFromSegmentLength: first frame with dist > dist[first] + len.
      auto it = std::upper_bound(dist.begin() + static_cast<long>(first), dist.begin() + static_cast<long>(n),
                                 dist[first] + len);
      if (it == dist.begin() + static_cast<long>(n)) continue;
      const size_t last = static_cast<size_t>(it - dist.begin());
      const SE3 d_gt = gt[first].inverse() * gt[last];
      const SE3 d_est = est[first].inverse() * est[last];
      const SE3 E = d_est.inverse() * d_gt;
      KittiSegment s;
      s.first = first;
      s.last = last;
      s.length_m = len;
      s.t_err = E.translation().norm() / len;
      s.r_err = kitti_rotation_error(E) / len;
      out.push_back(s);
    }
  }
  return out;
}
}  // namespace

KittiResult compute_kitti_drift(const std::vector<SE3>& gt, const std::vector<SE3>& est, const KittiOptions& o) {
  if (const std::string why = o.check(); !why.empty()) throw InputError("", 0, "segments", why);
  KittiResult r;
  const std::vector<double> dist = cumulative_distance(gt);
  const double path = dist.empty() ? 0.0 : dist.back();
  if (!o.percents.empty()) {
    for (double p : o.percents) r.lengths_m.push_back(p / 100.0 * path);
  } else {
    r.lengths_m = o.lengths_m;
  }
  r.segments = kitti_segments(gt, est, dist, r.lengths_m, o.step_frames);
  if (r.segments.empty() && o.percents.empty() && o.fallback_to_percents && path > 0) {
    r.used_percent_fallback = true;
    r.lengths_m.clear();
    for (int p = 10; p <= 80; p += 10) r.lengths_m.push_back(p / 100.0 * path);
    r.segments = kitti_segments(gt, est, dist, r.lengths_m, o.step_frames);
  }
  if (r.segments.empty()) return r;
  r.valid = true;
  double t = 0, rr = 0;
  for (const auto& s : r.segments) {
    t += s.t_err;
    rr += s.r_err;
  }
  r.t_err_pct = 100.0 * t / double(r.segments.size());
  r.r_err_deg_per_m = kRadToDeg * rr / double(r.segments.size());
  return r;
}

EndpointDrift compute_endpoint_drift(const std::vector<SE3>& gt, const std::vector<SE3>& est) {
  EndpointDrift d;
  const size_t n = std::min(gt.size(), est.size());
  if (n == 0) return d;
  const auto dist = cumulative_distance(gt);
  d.path_m = dist[n - 1];
  d.error_m = (est[n - 1].translation() - gt[n - 1].translation()).norm();
  d.pct = d.path_m > 0 ? 100.0 * d.error_m / d.path_m : 0.0;
  return d;
}

size_t frames_time_column(const Table& frames) {
  if (frames.has("timestamp_ns")) return frames.col("timestamp_ns");
  if (frames.has("t_ns")) return frames.col("t_ns");
  throw InputError(frames.file(), 1, "timestamp_ns", "a column timestamp_ns (or t_ns)");
}

TrackingStats tracking_from_frames(const Table& frames) {
  using namespace mcvo::tracking;
  TrackingStats s;
  s.source = "frames.csv";
  const size_t tc = frames_time_column(frames);
  const bool has_q = frames.has("quality"), has_stage = frames.has("stage"), has_seg = frames.has("segment");
  const size_t qc = has_q ? frames.col("quality") : 0, sc = has_stage ? frames.col("stage") : 0;
  const size_t gc = has_seg ? frames.col("segment") : 0;
  s.frames = frames.rows();
  bool prev_pose = false;
  int64_t lost_start = 0, lost_last = 0;
  size_t bad_starts = 0, bad_continuations = 0, bad_segment_ids = 0;
  long last_segment_id = -1;
  for (size_t r = 0; r < frames.rows(); ++r) {
    const auto tv = frames.number(r, tc);
    if (!tv) throw InputError(frames.file(), frames.line(r), frames.columns()[tc], "a timestamp");
    const int64_t t = static_cast<int64_t>(std::llround(*tv));
    const std::string q = has_q ? frames.cell(r, qc) : std::string(kQualityGood);
    const std::string st = has_stage ? frames.cell(r, sc) : "";
    if (has_q && !is_quality(q)) {
      throw InputError(frames.file(), frames.line(r), "quality", "good|bad|lost, got '" + q + "'");
    }
    if (has_stage && !is_stage(st)) {
      throw InputError(frames.file(), frames.line(r), "stage",
                       "initialising|tracking|relocalising, got '" + st + "'");
    }
    const bool pose = q != kQualityLost;
    if (pose) {
      ++s.valid;
      if (!prev_pose) {
        ++s.segments;
        if (st == kStageRelocalising) ++s.relocalisations;
        if (has_stage && !starts_segment(st)) ++bad_starts;
        if (has_seg) {
          // The VO numbers its segments 0, 1, 2, ...: a new run of poses must carry a new number.
          const auto id = frames.number(r, gc);
          if (!id || static_cast<long>(*id) <= last_segment_id) ++bad_segment_ids;
          if (id) last_segment_id = static_cast<long>(*id);
        }
      } else if (has_stage && st != kStageTracking) {
        ++bad_continuations;
      }
    } else {
      ++s.lost;
      if (prev_pose) ++s.resets;
      if (prev_pose || r == 0) lost_start = t;  // a run of lost frames begins
      lost_last = t;
    }
    if (pose && r > 0 && !prev_pose) s.lost_intervals_ns.emplace_back(lost_start, lost_last);
    prev_pose = pose;
  }
  if (!prev_pose && s.frames > 0) s.lost_intervals_ns.emplace_back(lost_start, lost_last);
  if (bad_starts > 0)
    s.warnings.push_back(std::to_string(bad_starts) + " segment(s) start in a stage other than initialising or "
                         "relocalising (frames.csv breaks the stage contract)");
  if (bad_continuations > 0)
    s.warnings.push_back(std::to_string(bad_continuations) + " frame(s) continue a segment in a stage other than "
                         "tracking (frames.csv breaks the stage contract)");
  if (bad_segment_ids > 0)
    s.warnings.push_back(std::to_string(bad_segment_ids) + " run(s) of posed frames do not start a new `segment` "
                         "number (frames.csv breaks the segment contract)");
  s.success_rate = s.frames ? double(s.valid) / double(s.frames) : 0.0;
  return s;
}

TrackingStats tracking_from_counts(const std::vector<int64_t>& gt_t, const std::vector<int64_t>& est_t,
                                   size_t matched) {
  TrackingStats s;
  s.source = "counts";
  s.valid = matched;
  if (est_t.size() >= 2 && gt_t.size() >= 2) {
    std::vector<int64_t> dt(est_t.size() - 1);
    for (size_t i = 1; i < est_t.size(); ++i) dt[i - 1] = est_t[i] - est_t[i - 1];
    std::nth_element(dt.begin(), dt.begin() + static_cast<long>(dt.size() / 2), dt.end());
    const double period = static_cast<double>(dt[dt.size() / 2]);
    s.frames = static_cast<size_t>(std::llround(static_cast<double>(gt_t.back() - gt_t.front()) / period)) + 1;
  } else {
    s.frames = gt_t.size();
  }
  s.frames = std::max(s.frames, matched);
  s.success_rate = s.frames ? double(matched) / double(s.frames) : 0.0;
  return s;
}

}  // namespace mcvo::harness
