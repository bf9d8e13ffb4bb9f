#include "experiments/harness/evaluation.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <sstream>

#include "core/error.hpp"

namespace mcvo::harness {
namespace fs = std::filesystem;

std::string EvalOptions::check() const {
  for (const std::string& w : {assoc.check(), align.check(), rpe.check(), kitti.check()}) {
    if (!w.empty()) return w;
  }
  return "";
}

namespace {
std::string fmt(double v, int prec = 6) {
  char b[64];
  std::snprintf(b, sizeof b, "%.*g", prec, v);
  return b;
}
// Exact decimal seconds of a ns stamp (a double would round at Unix-epoch magnitudes).
std::string seconds_text(int64_t t_ns) {
  const bool neg = t_ns < 0;
  const uint64_t a = neg ? static_cast<uint64_t>(-(t_ns + 1)) + 1 : static_cast<uint64_t>(t_ns);
  char b[64];
  std::snprintf(b, sizeof b, "%s%llu.%09llu", neg ? "-" : "", static_cast<unsigned long long>(a / 1000000000ULL),
                static_cast<unsigned long long>(a % 1000000000ULL));
  return b;
}
std::string fixed(double v, int prec) {
  char b[64];
  std::snprintf(b, sizeof b, "%.*f", prec, v);
  return b;
}
}  // namespace

EvalResult evaluate(const Trajectory& gt, const Trajectory& est, const EvalOptions& o, const Table* frames) {
  if (const std::string why = o.check(); !why.empty()) throw InputError("", 0, "eval options", why);
  EvalResult r;
  r.options = o;
  r.gt_poses = gt.size();
  r.est_poses = est.size();
  r.assoc = associate(gt, est, o.assoc, r.gt_name, r.est_name);
  r.alignment = align(r.assoc.T_world_gt, r.assoc.T_world_est, o.align);
  if (r.alignment.near_rank_one) {
    const std::string what = "positions nearly collinear (singular value ratio " + fmt(r.alignment.sv_ratio, 3) +
                             " < " + fmt(o.align.rank_one_sv_ratio, 3) + "): ";
    if (r.alignment.rotation_determined()) {
      r.warnings.push_back(what + "the rotation about the travel axis was taken from the " +
                           (r.alignment.roll_source == "first-pose" ? "first pose's orientation"
                                                                    : "orientations (least squares)"));
    } else {
      r.warnings.push_back(what + "the rotation about the travel axis is undetermined; no rotation error is "
                                  "reported");
    }
  }
  if (r.alignment.reflection_corrected) {
    r.warnings.push_back("Umeyama SVD gave a reflection; corrected to the nearest rotation");
  }
  r.T_world_est_aligned.reserve(r.assoc.size());
  for (const auto& T : r.assoc.T_world_est) r.T_world_est_aligned.push_back(r.alignment.apply(T));
  const auto& G = r.assoc.T_world_gt;
  const auto& P = r.T_world_est_aligned;
  r.dist_m = cumulative_distance(G);
  r.ate = compute_ate(G, P);
  r.rpe = compute_rpe(G, P, o.rpe);
  if (r.rpe.pairs.empty())
    r.warnings.push_back("no RPE pair at the requested delta: RPE is reported as null, not as an error of 0");
  r.kitti = compute_kitti_drift(G, P, o.kitti);
  if (!r.kitti.valid) r.warnings.push_back("KITTI drift: no segment fits in the path; reported as null");
  if (r.kitti.used_percent_fallback) {
    r.warnings.push_back("KITTI drift: path shorter than the segment lengths; used 10%..80% of the path");
  }
  r.endpoint = compute_endpoint_drift(G, P);
  std::vector<int64_t> gt_t, est_t;
  for (const auto& s : gt) gt_t.push_back(s.t_ns);
  for (const auto& s : est) est_t.push_back(s.t_ns);
  r.tracking = frames ? tracking_from_frames(*frames) : tracking_from_counts(gt_t, est_t, r.assoc.size());
  for (const auto& w : r.tracking.warnings) r.warnings.push_back(w);

  // Per-frame table, joined with frames.csv by nearest stamp within max_diff.
  std::vector<std::string> cols = {"t_ns", "t_s", "dist_m", "pos_err_m", "rot_err_deg",
                                   "gt_x", "gt_y", "gt_z", "est_x", "est_y", "est_z"};
  std::vector<size_t> frame_cols;
  std::vector<int64_t> frame_t;
  if (frames) {
    const size_t tc = frames_time_column(*frames);
    for (size_t c = 0; c < frames->columns().size(); ++c) {
      if (c == tc) continue;
      const std::string& name = frames->columns()[c];
      if (std::find(cols.begin(), cols.end(), name) != cols.end()) continue;
      cols.push_back(name);
      frame_cols.push_back(c);
    }
    for (size_t i = 0; i < frames->rows(); ++i) {
      const auto v = frames->number(i, tc);
      if (!v) throw InputError(frames->file(), frames->line(i), frames->columns()[tc], "a timestamp");
      frame_t.push_back(static_cast<int64_t>(std::llround(*v)));
      if (i > 0 && frame_t[i] <= frame_t[i - 1]) {
        throw InputError(frames->file(), frames->line(i), frames->columns()[tc], "strictly increasing timestamps");
      }
    }
  }
  r.per_frame = Table(cols);
  const int64_t max_diff_ns = s_to_ns(o.assoc.max_diff_s);
  size_t joined = 0;
  for (size_t i = 0; i < r.assoc.size(); ++i) {
    const Vec3 g = G[i].translation(), e = P[i].translation();
    std::vector<std::string> row = {std::to_string(r.assoc.t_ns[i]), seconds_text(r.assoc.t_ns[i]),
                                    fmt(r.dist_m[i], 9), fmt(r.ate.trans_err_m[i], 9),
                                    r.alignment.rotation_determined() ? fmt(r.ate.rot_err_deg[i], 9) : "",
                                    fmt(g.x(), 9), fmt(g.y(), 9), fmt(g.z(), 9),
                                    fmt(e.x(), 9), fmt(e.y(), 9), fmt(e.z(), 9)};
    if (frames) {
      const int64_t t = r.assoc.t_ns[i];
      auto it = std::lower_bound(frame_t.begin(), frame_t.end(), t);
      long best = -1;
      int64_t bd = max_diff_ns + 1;
      for (auto c : {it, it == frame_t.begin() ? it : it - 1}) {
        if (c == frame_t.end()) continue;
        if (std::llabs(*c - t) < bd) { bd = std::llabs(*c - t); best = c - frame_t.begin(); }
      }
      for (size_t c : frame_cols) row.push_back(best >= 0 ? frames->cell(static_cast<size_t>(best), c) : "");
      if (best >= 0) ++joined;
    }
    r.per_frame.add_row(std::move(row));
  }
  if (frames) {
    // frames.csv and the estimate come from one run: every pose has a row at its very stamp
    // (1 us of slack: the table's stamps pass through a double).
    size_t unmatched = 0;
    int64_t first = 0;
    for (const auto& s : est) {
      const auto it = std::lower_bound(frame_t.begin(), frame_t.end(), s.t_ns - 1000);
      if (it != frame_t.end() && std::llabs(*it - s.t_ns) <= 1000) continue;
      if (unmatched++ == 0) first = s.t_ns;
    }
    if (unmatched > 0) {
      r.warnings.push_back(std::to_string(unmatched) + " of " + std::to_string(est.size()) +
                           " estimate poses have no frames.csv row at their timestamp (the first at t = " +
                           seconds_text(first) + " s): the frames table may come from another run");
    }
  }
  if (frames && joined < r.assoc.size()) {
    r.warnings.push_back(std::to_string(r.assoc.size() - joined) + " of " + std::to_string(r.assoc.size()) +
                         " matched poses have no frames.csv row within max_diff");
  }
  return r;
}

std::string resolve_ground_truth_path(const std::string& path) {
  if (fs::is_directory(path)) {
    for (const char* rel : {"mav0/state_groundtruth_estimate0/data.csv", "state_groundtruth_estimate0/data.csv"}) {
      if (fs::exists(fs::path(path) / rel)) return (fs::path(path) / rel).string();
    }
    throw InputError(path, 0, "--gt", "a trajectory file or a dataset directory with mav0/state_groundtruth_estimate0/data.csv");
  }
  return path;
}

EvalResult evaluate_files(const EvalFiles& f, const EvalOptions& o) {
  const std::string gt_path = resolve_ground_truth_path(f.gt);
  auto fmt_of = [](const std::string& name, const std::string& path, const char* key) {
    return name.empty() ? detect_trajectory_format(path) : parse_trajectory_format(name, key);
  };
  auto fmt_name = [](TrajectoryFormat t) {
    return t == TrajectoryFormat::kTum ? "tum" : t == TrajectoryFormat::kKitti ? "kitti" : "euroc";
  };
  const TrajectoryFormat gf = fmt_of(f.gt_format, gt_path, "--gt-format");
  const TrajectoryFormat ef = fmt_of(f.est_format, f.est, "--est-format");
  TrajectoryReadOptions go, eo;
  go.kitti_times_path = f.gt_times;
  eo.kitti_times_path = f.est_times;
  go.keep_first_of_duplicate_stamps = eo.keep_first_of_duplicate_stamps = f.keep_first_of_duplicate_stamps;
  go.keep_duplicate_stamps = eo.keep_duplicate_stamps = !f.strict_stamps && !f.keep_first_of_duplicate_stamps;
  int dg = 0, de = 0, rg = 0, re = 0;
  const Trajectory gt = read_trajectory(gt_path, gf, go, &dg, &rg);
  const Trajectory est = read_trajectory(f.est, ef, eo, &de, &re);
  std::optional<Table> frames;
  if (!f.frames.empty()) frames = Table::read_csv(f.frames);
  EvalResult r;
  // Association errors name the files.
  try {
    EvalOptions oo = o;
    r = evaluate(gt, est, oo, frames ? &*frames : nullptr);
  } catch (const InputError& e) {
    if (e.file().empty() || e.file() == "estimate" || e.file() == "ground truth") {
      throw InputError(f.est + " vs " + gt_path, e.line(), e.key(), e.expected());
    }
    throw;
  }
  r.gt_name = gt_path;
  r.est_name = f.est;
  r.gt_format = fmt_name(gf);
  r.est_format = fmt_name(ef);
  r.duplicates_dropped = dg + de;
  r.duplicate_stamps_gt = rg;
  r.duplicate_stamps_est = re;
  if (dg + de > 0) {
    r.warnings.push_back("dropped " + std::to_string(dg) + " ground-truth and " + std::to_string(de) +
                         " estimate rows with a repeated timestamp (kept the first)");
  } else if (rg + re > 0) {
    // One warning for all of them; --strict-stamps refuses such files.
    r.warnings.push_back(std::to_string(rg) + " ground-truth and " + std::to_string(re) +
                         " estimate rows repeat the previous row's timestamp: kept and associated each on "
                         "its own, as evo does");
  }
  return r;
}

nlohmann::json to_json(const EvalResult& r) {
  using nlohmann::json;
  json j;
  auto put_stats = [&](const std::string& prefix, const std::string& unit, const Stats& s) {
    j[prefix + "_rmse_" + unit] = s.rmse;
    j[prefix + "_mean_" + unit] = s.mean;
    j[prefix + "_median_" + unit] = s.median;
    j[prefix + "_std_" + unit] = s.std;
    j[prefix + "_min_" + unit] = s.min;
    j[prefix + "_max_" + unit] = s.max;
  };
  j["gt_file"] = r.gt_name;
  j["est_file"] = r.est_name;
  j["gt_format"] = r.gt_format;
  j["est_format"] = r.est_format;
  j["gt_poses"] = r.gt_poses;
  j["est_poses"] = r.est_poses;
  j["duplicates_dropped"] = r.duplicates_dropped;
  j["duplicate_stamps_gt"] = r.duplicate_stamps_gt;
  j["duplicate_stamps_est"] = r.duplicate_stamps_est;
  j["matched"] = r.assoc.size();
  j["assoc"] = r.assoc.method;
  j["assoc_max_diff_s"] = r.options.assoc.max_diff_s;
  j["assoc_max_gap_s"] = r.options.assoc.max_gap_s;
  j["offset_s"] = r.options.assoc.offset_s;
  j["align"] = to_string(r.alignment.method);
  j["align_first_n"] = r.options.align.first_n;
  j["align_pairs_used"] = r.alignment.pairs_used;
  j["align_scale"] = r.alignment.scale;
  j["align_rotation"] = {{r.alignment.R(0, 0), r.alignment.R(0, 1), r.alignment.R(0, 2)},
                         {r.alignment.R(1, 0), r.alignment.R(1, 1), r.alignment.R(1, 2)},
                         {r.alignment.R(2, 0), r.alignment.R(2, 1), r.alignment.R(2, 2)}};
  j["align_translation"] = {r.alignment.t.x(), r.alignment.t.y(), r.alignment.t.z()};
  j["align_near_rank_one"] = r.alignment.near_rank_one;
  j["align_eigen_ratio"] = r.alignment.eigen_ratio;
  j["align_sv_ratio"] = r.alignment.sv_ratio;
  j["align_reflection_corrected"] = r.alignment.reflection_corrected;
  // Flat copies for tables (experiments/runner/summary.cpp reads align_degenerate).
  j["align_degenerate"] = r.alignment.near_rank_one;
  j["align_roll_source"] = r.alignment.roll_source;
  j["alignment"] = {{"method", to_string(r.alignment.method)},
                    {"degenerate", r.alignment.near_rank_one},
                    {"roll_source", r.alignment.roll_source},
                    {"rotation_determined", r.alignment.rotation_determined()},
                    {"sv_ratio", r.alignment.sv_ratio},
                    {"sv_ratio_threshold", r.options.align.rank_one_sv_ratio}};
  put_stats("ate_trans", "m", r.ate.trans_m);
  put_stats("ate_rot", "deg", r.ate.rot_deg);
  if (!r.alignment.rotation_determined()) {
    // A rotation error from an undetermined alignment is no measurement (it can read 180 deg).
    for (const char* k : {"ate_rot_rmse_deg", "ate_rot_mean_deg", "ate_rot_median_deg", "ate_rot_std_deg",
                          "ate_rot_min_deg", "ate_rot_max_deg"})
      j[k] = nullptr;
  }
  put_stats("rpe_trans", "m", r.rpe.trans_m);
  put_stats("rpe_rot", "deg", r.rpe.rot_deg);
  if (r.rpe.pairs.empty()) {
    // No pair is no measurement: 0 would read as a perfect score.
    for (const char* k : {"rpe_trans_rmse_m", "rpe_trans_mean_m", "rpe_trans_median_m", "rpe_trans_std_m",
                          "rpe_trans_min_m", "rpe_trans_max_m", "rpe_rot_rmse_deg", "rpe_rot_mean_deg",
                          "rpe_rot_median_deg", "rpe_rot_std_deg", "rpe_rot_min_deg", "rpe_rot_max_deg"})
      j[k] = nullptr;
  }
  j["rpe_delta"] = r.options.rpe.delta;
  j["rpe_delta_unit"] = r.options.rpe.unit == DeltaUnit::kFrames ? "frames" : "m";
  j["rpe_all_pairs"] = r.options.rpe.all_pairs;
  j["rpe_pairs"] = r.rpe.pairs.size();
  if (r.kitti.valid) {
    j["kitti_t_err_pct"] = r.kitti.t_err_pct;
    j["kitti_r_err_deg_per_m"] = r.kitti.r_err_deg_per_m;
  } else {
    j["kitti_t_err_pct"] = nullptr;
    j["kitti_r_err_deg_per_m"] = nullptr;
  }
  j["kitti_lengths_m"] = r.kitti.lengths_m;
  j["kitti_step_frames"] = r.options.kitti.step_frames;
  j["kitti_percent_fallback"] = r.kitti.used_percent_fallback;
  j["kitti_num_segments"] = r.kitti.segments.size();
  std::vector<double> seg_len, seg_t, seg_r;
  for (const auto& s : r.kitti.segments) {
    seg_len.push_back(s.length_m);
    seg_t.push_back(100.0 * s.t_err);
    seg_r.push_back(s.r_err * 180.0 / M_PI);
  }
  j["kitti_segment_length_m"] = seg_len;
  j["kitti_segment_t_err_pct"] = seg_t;
  j["kitti_segment_r_err_deg_per_m"] = seg_r;
  j["path_length_m"] = r.endpoint.path_m;
  j["endpoint_error_m"] = r.endpoint.error_m;
  j["endpoint_drift_pct"] = r.endpoint.pct;
  j["tracking_source"] = r.tracking.source;
  j["frames"] = r.tracking.frames;
  j["valid_frames"] = r.tracking.valid;
  j["success_rate"] = r.tracking.success_rate;
  if (r.tracking.source == "frames.csv") {
    j["lost_frames"] = r.tracking.lost;
    j["segments"] = r.tracking.segments;
    j["resets"] = r.tracking.resets;
    j["relocalisations"] = r.tracking.relocalisations;
  } else {
    // Without the VO's frames table neither losses nor segments are seen: unknown, not 0.
    j["lost_frames"] = r.tracking.frames - r.tracking.valid;
    j["segments"] = nullptr;
    j["resets"] = nullptr;
    j["relocalisations"] = nullptr;
  }
  j["lost_intervals"] = r.tracking.lost_intervals_ns.size();
  json lost = json::array();
  for (const auto& [a, b] : r.tracking.lost_intervals_ns) lost.push_back({ns_to_s(a), ns_to_s(b)});
  j["lost_intervals_s"] = lost;
  j["warnings"] = r.warnings;
  return j;
}

std::string summary_text(const EvalResult& r, bool with_warnings) {
  std::ostringstream s;
  s << "ground truth: " << r.gt_name << " (" << r.gt_format << ", " << r.gt_poses << " poses)\n";
  s << "estimate:     " << r.est_name << " (" << r.est_format << ", " << r.est_poses << " poses)\n";
  s << "association:  " << r.assoc.method << ", " << r.assoc.size() << " pairs";
  if (r.options.assoc.offset_s != 0) s << ", offset " << r.options.assoc.offset_s << " s";
  s << "\nalignment:    " << to_string(r.alignment.method);
  if (r.alignment.method == AlignMethod::kSim3) s << " (scale " << fmt(r.alignment.scale) << ")";
  if (r.options.align.first_n > 0) s << " on the first " << r.alignment.pairs_used << " pairs";
  s << "\n";
  s << "ATE trans [m]:   rmse " << fmt(r.ate.trans_m.rmse) << "  mean " << fmt(r.ate.trans_m.mean) << "  median "
    << fmt(r.ate.trans_m.median) << "  std " << fmt(r.ate.trans_m.std) << "  min " << fmt(r.ate.trans_m.min)
    << "  max " << fmt(r.ate.trans_m.max) << "\n";
  if (r.alignment.rotation_determined()) {
    s << "ATE rot [deg]:   rmse " << fmt(r.ate.rot_deg.rmse) << "  mean " << fmt(r.ate.rot_deg.mean) << "  max "
      << fmt(r.ate.rot_deg.max);
    if (r.alignment.near_rank_one) s << "  (degenerate alignment: roll from " << r.alignment.roll_source << ")";
    s << "\n";
  } else {
    s << "ATE rot [deg]:   n/a (degenerate alignment: the rotation about the travel axis is undetermined)\n";
  }
  s << "RPE (delta " << r.options.rpe.delta << (r.options.rpe.unit == DeltaUnit::kFrames ? " frames" : " m")
    << (r.options.rpe.all_pairs ? ", all pairs" : "") << ", " << r.rpe.pairs.size() << " pairs): ";
  if (r.rpe.pairs.empty()) s << "n/a (no pair)\n";
  else s << "trans rmse " << fmt(r.rpe.trans_m.rmse) << " m, rot rmse " << fmt(r.rpe.rot_deg.rmse) << " deg\n";
  if (r.kitti.valid) {
    s << "KITTI drift:     t_err " << fixed(r.kitti.t_err_pct, 3) << " %  r_err " << fmt(r.kitti.r_err_deg_per_m, 4)
      << " deg/m  (" << r.kitti.segments.size() << " segments)\n";
  } else {
    s << "KITTI drift:     n/a (no segment fits)\n";
  }
  s << "end-point drift: " << fixed(r.endpoint.pct, 3) << " % of " << fixed(r.endpoint.path_m, 1) << " m\n";
  s << "tracking:        success " << fixed(100.0 * r.tracking.success_rate, 1) << " % (" << r.tracking.source
    << ")";
  if (r.tracking.source == "frames.csv") {
    s << ", " << r.tracking.lost << " lost frames, segments " << r.tracking.segments << ", resets "
      << r.tracking.resets << ", lost intervals " << r.tracking.lost_intervals_ns.size();
  } else {
    s << ", resets unknown (no frames.csv)";
  }
  s << "\n";
  if (with_warnings)
    for (const auto& w : r.warnings) s << "warning: " << w << "\n";
  return s.str();
}

namespace {
std::string cell(const nlohmann::json& j, const char* key, int prec) {
  if (!j.contains(key) || j[key].is_null()) return "n/a";
  if (j[key].is_number()) return fixed(j[key].get<double>(), prec);
  return j[key].dump();
}
}  // namespace

std::string markdown_table(const std::vector<std::pair<std::string, nlohmann::json>>& rows) {
  std::ostringstream s;
  s << "| run | matched | align | ATE rmse [m] | ATE rot rmse [deg] | RPE trans rmse [m] | RPE rot rmse [deg] "
       "| KITTI t_err [%] | KITTI r_err [deg/m] | end-point drift [%] | success [%] | resets |\n";
  s << "|---|---:|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n";
  for (const auto& [label, j] : rows) {
    const double succ = j.value("success_rate", 0.0) * 100.0;
    s << "| " << label << " | " << j.value("matched", 0) << " | " << j.value("align", std::string("?"))
      << (j.value("align_degenerate", false) ? " (degenerate)" : "") << " | "
      << cell(j, "ate_trans_rmse_m", 4) << " | " << cell(j, "ate_rot_rmse_deg", 3) << " | "
      << cell(j, "rpe_trans_rmse_m", 4) << " | " << cell(j, "rpe_rot_rmse_deg", 3) << " | "
      << cell(j, "kitti_t_err_pct", 3) << " | " << cell(j, "kitti_r_err_deg_per_m", 5) << " | "
      << cell(j, "endpoint_drift_pct", 3) << " | " << fixed(succ, 1) << " | " << cell(j, "resets", 0) << " |\n";
  }
  return s.str();
}

std::string metrics_csv(const nlohmann::json& j) {
  std::string head, row;
  bool first = true;
  for (auto it = j.begin(); it != j.end(); ++it) {
    if (it->is_array() || it->is_object()) continue;
    std::string v = it->is_string() ? it->get<std::string>() : it->is_null() ? "" : it->dump();
    for (char& c : v) if (c == ',') c = ';';
    head += (first ? "" : ",") + it.key();
    row += (first ? "" : ",") + v;
    first = false;
  }
  return head + "\n" + row + "\n";
}

}  // namespace mcvo::harness
