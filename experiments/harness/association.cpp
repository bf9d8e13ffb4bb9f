#include "experiments/harness/association.hpp"

#include <algorithm>
#include <cmath>

#include "core/error.hpp"

namespace mcvo::harness {

std::string to_string(AssocMethod m) { return m == AssocMethod::kNearest ? "nearest" : "interp"; }

AssocMethod parse_assoc_method(const std::string& s, const std::string& what) {
  if (s == "nearest") return AssocMethod::kNearest;
  if (s == "interp") return AssocMethod::kInterp;
  throw InputError("", 0, what, "nearest|interp, got '" + s + "'");
}

std::string AssociationOptions::check() const {
  if (!(max_diff_s >= 0.0 && std::isfinite(max_diff_s))) return "max_diff_s must be >= 0";
  if (!(max_gap_s > 0.0 && std::isfinite(max_gap_s))) return "max_gap_s must be > 0";
  if (!std::isfinite(offset_s)) return "offset_s must be finite";
  return "";
}

namespace {

// Index of the stamp in sorted (non-decreasing) `ts` nearest to t; among equal distances the
// lowest index, as evo's np.argmin (so a repeated stamp pairs with its first row).
size_t nearest_index(const std::vector<int64_t>& ts, int64_t t) {
  auto it = std::lower_bound(ts.begin(), ts.end(), t);
  size_t j;
  if (it == ts.end()) {
    j = ts.size() - 1;
  } else if (it == ts.begin()) {
    return 0;
  } else {
    j = static_cast<size_t>(it - ts.begin());
    if (!((ts[j] - t) < (t - ts[j - 1]))) j = j - 1;
  }
  while (j > 0 && ts[j - 1] == ts[j]) --j;  // lower_bound already gives the first when ts[j] >= t
  return j;
}

std::vector<int64_t> stamps(const Trajectory& tr, int64_t offset_ns) {
  std::vector<int64_t> out(tr.size());
  for (size_t i = 0; i < tr.size(); ++i) out[i] = tr[i].t_ns + offset_ns;
  return out;
}

}  // namespace

Association associate(const Trajectory& gt, const Trajectory& est, const AssociationOptions& o,
                      const std::string& gt_name, const std::string& est_name) {
  if (const std::string why = o.check(); !why.empty()) throw InputError("", 0, "association", why);
  if (gt.empty()) throw InputError(gt_name, 0, "", "a non-empty ground truth");
  if (est.empty()) throw InputError(est_name, 0, "", "a non-empty estimate");
  const int64_t offset_ns = s_to_ns(o.offset_s);
  const std::vector<int64_t> tg = stamps(gt, 0);
  const std::vector<int64_t> te = stamps(est, offset_ns);
  const int64_t max_diff_ns = s_to_ns(o.max_diff_s);
  std::vector<std::pair<size_t, size_t>> pairs;  // (est, gt)
  Association a;
  if (o.method == AssocMethod::kNearest && !o.one_to_one) {
    a.method = "nearest";
    // evo iterates over the shorter trajectory and looks up the nearest stamp in the longer.
    if (te.size() <= tg.size()) {
      for (size_t i = 0; i < te.size(); ++i) {
        const size_t j = nearest_index(tg, te[i]);
        if (std::llabs(tg[j] - te[i]) <= max_diff_ns) pairs.emplace_back(i, j);
      }
    } else {
      for (size_t j = 0; j < tg.size(); ++j) {
        const size_t i = nearest_index(te, tg[j]);
        if (std::llabs(tg[j] - te[i]) <= max_diff_ns) pairs.emplace_back(i, j);
      }
    }
  } else if (o.method == AssocMethod::kNearest) {
    a.method = "nearest-one-to-one";
    struct Cand { int64_t d; size_t i, j; };
    std::vector<Cand> cands;
    for (size_t i = 0; i < te.size(); ++i) {
      auto lo = std::lower_bound(tg.begin(), tg.end(), te[i] - max_diff_ns);
      for (auto it = lo; it != tg.end() && *it <= te[i] + max_diff_ns; ++it) {
        cands.push_back({std::llabs(*it - te[i]), i, static_cast<size_t>(it - tg.begin())});
      }
    }
    std::stable_sort(cands.begin(), cands.end(), [](const Cand& x, const Cand& y) { return x.d < y.d; });
    std::vector<char> used_e(te.size(), 0), used_g(tg.size(), 0);
    for (const auto& c : cands) {
      if (used_e[c.i] || used_g[c.j]) continue;
      used_e[c.i] = used_g[c.j] = 1;
      pairs.emplace_back(c.i, c.j);
    }
  } else {
    a.method = "interp";
    const int64_t max_gap_ns = s_to_ns(o.max_gap_s);
    for (size_t i = 0; i < te.size(); ++i) {
      auto it = std::lower_bound(tg.begin(), tg.end(), te[i]);
      if (it == tg.end()) continue;
      const size_t j = static_cast<size_t>(it - tg.begin());
      if (tg[j] == te[i]) {
        a.t_ns.push_back(est[i].t_ns);
        a.T_world_gt.push_back(gt[j].T_world_body);
        a.T_world_est.push_back(est[i].T_world_body);
        a.est_index.push_back(i);
        continue;
      }
      if (j == 0) continue;
      const int64_t gap = tg[j] - tg[j - 1];
      if (gap > max_gap_ns) continue;
      const double s = static_cast<double>(te[i] - tg[j - 1]) / static_cast<double>(gap);
      a.t_ns.push_back(est[i].t_ns);
      a.T_world_gt.push_back(interpolate(gt[j - 1].T_world_body, gt[j].T_world_body, s));
      a.T_world_est.push_back(est[i].T_world_body);
      a.est_index.push_back(i);
    }
  }
  if (!pairs.empty()) {
    // As evo: every pair is kept, so when the estimate is the longer trajectory one estimate pose
    // may pair with two ground-truth stamps, and each row of a repeated stamp is paired on its own.
    std::sort(pairs.begin(), pairs.end());
    for (const auto& [i, j] : pairs) {
      a.t_ns.push_back(est[i].t_ns);
      a.T_world_gt.push_back(gt[j].T_world_body);
      a.T_world_est.push_back(est[i].T_world_body);
      a.est_index.push_back(i);
    }
  }
  if (a.size() == 0) {
    char buf[256];
    std::snprintf(buf, sizeof buf,
                  "time overlap with %s: estimate %.3f..%.3f s (offset %.3f s), ground truth "
                  "%.3f..%.3f s, no pair within the %s bound",
                  gt_name.c_str(), ns_to_s(te.front()), ns_to_s(te.back()), o.offset_s,
                  ns_to_s(tg.front()), ns_to_s(tg.back()),
                  o.method == AssocMethod::kInterp ? "max_gap" : "max_diff");
    throw InputError(est_name, 0, "timestamp", buf);
  }
  return a;
}

}  // namespace mcvo::harness
