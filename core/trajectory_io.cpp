// Trajectory readers and writers (TUM, KITTI, EuRoC ground-truth CSV).
#include "core/trajectory_io.hpp"

#include <Eigen/SVD>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "core/error.hpp"
#include "core/fs.hpp"

namespace mcvo {
namespace {

struct Line {
  int number = 0;  // 1-based
  std::vector<std::string> tokens;
};

// Splits on whitespace and commas; a line that starts with '#' (after blanks) is a comment.
std::vector<std::string> split_tokens(const std::string& s) {
  std::vector<std::string> out;
  std::string cur;
  for (char c : s) {
    if (c == ',' || c == ' ' || c == '\t' || c == '\r' || c == '\n') {
      if (!cur.empty()) out.push_back(std::move(cur));
      cur.clear();
    } else {
      cur.push_back(c);
    }
  }
  if (!cur.empty()) out.push_back(std::move(cur));
  return out;
}

bool is_comment_or_blank(const std::string& s) {
  for (char c : s) {
    if (c == ' ' || c == '\t' || c == '\r') continue;
    return c == '#';
  }
  return true;
}

// An ifstream opens a directory without complaint and then reads nothing ("file is empty").
std::ifstream open_text_file(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) throw InputError(path, 0, "", "a trajectory file (not found)");
  if (std::filesystem::is_directory(path, ec))
    throw InputError(path, 0, "", "a trajectory file (this is a directory)");
  std::ifstream f(path);
  if (!f) throw InputError(path, 0, "", "a readable trajectory file (cannot open it)");
  return f;
}

std::vector<Line> read_lines(const std::string& path) {
  std::ifstream f = open_text_file(path);
  std::vector<Line> lines;
  std::string s;
  int n = 0;
  while (std::getline(f, s)) {
    ++n;
    if (is_comment_or_blank(s)) continue;
    lines.push_back(Line{n, split_tokens(s)});
  }
  return lines;
}

double parse_double(const std::string& tok, const std::string& path, int line, const char* what) {
  double v = 0.0;
  const char* b = tok.data();
  const char* e = tok.data() + tok.size();
  if (!tok.empty() && *b == '+') ++b;
  auto [p, ec] = std::from_chars(b, e, v);
  if (ec != std::errc() || p != e) {
    throw InputError(path, line, what, "a number, got '" + tok + "'");
  }
  if (!std::isfinite(v)) throw InputError(path, line, what, "a finite number, got '" + tok + "'");
  return v;
}

int64_t parse_int64(const std::string& tok, const std::string& path, int line, const char* what) {
  int64_t v = 0;
  auto [p, ec] = std::from_chars(tok.data(), tok.data() + tok.size(), v);
  if (ec != std::errc() || p != tok.data() + tok.size()) {
    throw InputError(path, line, what, "an integer (nanoseconds), got '" + tok + "'");
  }
  return v;
}

// Seconds as text -> ns without going through a double when the text is plain decimal
// (a double has only ~0.1 us resolution at Unix-epoch magnitudes).
int64_t parse_seconds_ns(const std::string& tok, const std::string& path, int line) {
  const size_t dot = tok.find('.');
  bool plain = !tok.empty();
  for (size_t i = 0; i < tok.size() && plain; ++i) {
    const char c = tok[i];
    if (!((c >= '0' && c <= '9') || (i == dot) || (i == 0 && c == '-'))) plain = false;
  }
  if (plain) {
    const bool neg = tok[0] == '-';
    const std::string ip = tok.substr(neg ? 1 : 0, (dot == std::string::npos ? tok.size() : dot) - (neg ? 1 : 0));
    std::string fp = dot == std::string::npos ? "" : tok.substr(dot + 1);
    if (ip.size() <= 10 && !(ip.empty() && fp.empty())) {
      int64_t sec = 0;
      if (!ip.empty()) sec = parse_int64(ip, path, line, "timestamp");
      // The bound of the double path below; 10 digits of seconds could overflow int64 ns.
      if (sec > 9'000'000'000) throw InputError(path, line, "timestamp", "seconds below 9e9, got " + tok);
      if (fp.size() > 9) fp.resize(9);  // sub-ns digits are dropped
      while (fp.size() < 9) fp.push_back('0');
      const int64_t frac = parse_int64(fp, path, line, "timestamp");
      const int64_t ns = sec * kNsPerSecond + frac;
      return neg ? -ns : ns;
    }
  }
  const double s = parse_double(tok, path, line, "timestamp");
  if (std::abs(s) > 9.0e9) throw InputError(path, line, "timestamp", "seconds below 9e9, got " + tok);
  return s_to_ns(s);
}

SE3 pose_from_quat(double tx, double ty, double tz, double qw, double qx, double qy, double qz,
                   const std::string& path, int line) {
  const double n = std::sqrt(qw * qw + qx * qx + qy * qy + qz * qz);
  // Files store unit quaternions rounded to a few digits; anything far from unit is not a rotation.
  if (!(n > 0.9 && n < 1.1)) {
    throw InputError(path, line, "quaternion", "a unit quaternion, norm is " + std::to_string(n));
  }
  return SE3(Quat(qw, qx, qy, qz), Vec3(tx, ty, tz));
}

void check_count(const Line& l, size_t expected_min, size_t expected_max, const std::string& path,
                 const char* what) {
  if (l.tokens.size() < expected_min || l.tokens.size() > expected_max) {
    std::string exp = expected_min == expected_max
                          ? std::to_string(expected_min)
                          : std::to_string(expected_min) + ".." + std::to_string(expected_max);
    throw InputError(path, l.number, "columns",
                     std::string(what) + " line with " + exp + " columns, got " +
                         std::to_string(l.tokens.size()));
  }
}

// Throws on unsorted stamps; on duplicates too unless keep_first (then drops the later rows) or
// keep_all (then keeps them); *repeated counts the rows with a repeated stamp.
int check_sorted(Trajectory& tr, const std::vector<int>& line_numbers, const std::string& path,
                 bool keep_first = false, bool keep_all = false, int* repeated = nullptr) {
  int dropped = 0, rep = 0;
  Trajectory out;
  out.reserve(tr.size());
  for (size_t i = 0; i < tr.size(); ++i) {
    if (i > 0 && tr[i].t_ns == tr[i - 1].t_ns) {
      ++rep;
      if (repeated) *repeated = rep;
      if (keep_all) {
        out.push_back(tr[i]);
        continue;
      }
      if (keep_first) {
        ++dropped;
        continue;
      }
      throw InputError(path, line_numbers[i], "timestamp",
                       "strictly increasing timestamps (duplicate of line " +
                           std::to_string(line_numbers[i - 1]) + ")");
    }
    if (i > 0 && tr[i].t_ns < tr[i - 1].t_ns) {
      throw InputError(path, line_numbers[i], "timestamp",
                       "strictly increasing timestamps (earlier than line " +
                           std::to_string(line_numbers[i - 1]) + ")");
    }
    out.push_back(tr[i]);
  }
  tr.swap(out);
  return dropped;
}

struct Parsed {
  Trajectory tr;
  std::vector<int> lines;
  std::string stamp_file;  // the file whose lines hold the stamps
};

Parsed read_tum(const std::string& path) {
  const auto lines = read_lines(path);
  if (lines.empty()) throw InputError(path, 0, "", "a TUM trajectory with at least one pose (file is empty)");
  Trajectory tr;
  std::vector<int> nums;
  for (const auto& l : lines) {
    check_count(l, 8, 8, path, "a TUM 't tx ty tz qx qy qz qw'");
    double v[7];
    static const char* names[7] = {"tx", "ty", "tz", "qx", "qy", "qz", "qw"};
    for (int i = 0; i < 7; ++i) v[i] = parse_double(l.tokens[i + 1], path, l.number, names[i]);
    StampedPose sp;
    sp.t_ns = parse_seconds_ns(l.tokens[0], path, l.number);
    sp.T_world_body = pose_from_quat(v[0], v[1], v[2], v[6], v[3], v[4], v[5], path, l.number);
    tr.push_back(sp);
    nums.push_back(l.number);
  }
  return Parsed{std::move(tr), std::move(nums), path};
}

Parsed read_euroc(const std::string& path) {
  std::ifstream f = open_text_file(path);
  Trajectory tr;
  std::vector<int> nums;
  std::string s;
  int n = 0;
  size_t columns = 0;
  while (std::getline(f, s)) {
    ++n;
    if (is_comment_or_blank(s)) continue;
    Line l{n, split_tokens(s)};
    // A header without '#' (e.g. "timestamp,p_x,...") is allowed on the first content line.
    if (tr.empty() && columns == 0 && !l.tokens.empty() && !l.tokens[0].empty() &&
        !(l.tokens[0][0] >= '0' && l.tokens[0][0] <= '9')) {
      columns = 1;  // marks header seen
      continue;
    }
    if (tr.empty()) {
      check_count(l, 8, 64, path, "an EuRoC 'timestamp,p_x,p_y,p_z,q_w,q_x,q_y,q_z,...'");
      columns = l.tokens.size();
    } else {
      check_count(l, columns, columns, path, "an EuRoC (same column count as the first row)");
    }
    double v[7];
    static const char* names[7] = {"p_x", "p_y", "p_z", "q_w", "q_x", "q_y", "q_z"};
    for (int i = 0; i < 7; ++i) v[i] = parse_double(l.tokens[i + 1], path, l.number, names[i]);
    for (size_t i = 8; i < l.tokens.size(); ++i) parse_double(l.tokens[i], path, l.number, "column");
    StampedPose sp;
    sp.t_ns = parse_int64(l.tokens[0], path, l.number, "timestamp");
    sp.T_world_body = pose_from_quat(v[0], v[1], v[2], v[3], v[4], v[5], v[6], path, l.number);
    tr.push_back(sp);
    nums.push_back(l.number);
  }
  if (tr.empty()) throw InputError(path, 0, "", "an EuRoC ground-truth CSV with at least one row (file is empty)");
  return Parsed{std::move(tr), std::move(nums), path};
}

Parsed read_kitti(const std::string& path, const std::string& times_path, double rate_hz) {
  const auto lines = read_lines(path);
  if (lines.empty()) throw InputError(path, 0, "", "a KITTI pose file with at least one pose (file is empty)");
  std::vector<int64_t> times;
  std::vector<int> time_lines;
  if (!times_path.empty()) {
    for (const auto& l : read_lines(times_path)) {
      check_count(l, 1, 1, times_path, "a KITTI times (one time in seconds)");
      times.push_back(parse_seconds_ns(l.tokens[0], times_path, l.number));
      time_lines.push_back(l.number);
    }
    if (times.size() != lines.size()) {
      throw InputError(times_path, 0, "", "one time per pose of " + path + ": " +
                                              std::to_string(lines.size()) + " poses, " +
                                              std::to_string(times.size()) + " times");
    }
  } else if (!(rate_hz > 0.0 && std::isfinite(rate_hz))) {
    throw InputError(path, 0, "kitti_rate_hz", "a positive rate");
  }
  Trajectory tr;
  std::vector<int> nums;
  for (size_t k = 0; k < lines.size(); ++k) {
    const auto& l = lines[k];
    check_count(l, 12, 12, path, "a KITTI (12 numbers of a 3x4 pose matrix)");
    Mat3 R;
    Vec3 t;
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < 4; ++c) {
        const double v = parse_double(l.tokens[r * 4 + c], path, l.number, "pose");
        if (c < 3) R(r, c) = v; else t(r) = v;
      }
    }
    // Files round rotations to ~7 digits; project to the nearest rotation, reject non-rotations.
    const std::string why = check_rotation(R, 1e-3);
    if (!why.empty()) throw InputError(path, l.number, "rotation", "a rotation matrix: " + why);
    Eigen::JacobiSVD<Mat3> svd(R, Eigen::ComputeFullU | Eigen::ComputeFullV);
    Mat3 Rn = svd.matrixU() * svd.matrixV().transpose();
    StampedPose sp;
    sp.t_ns = times.empty() ? s_to_ns(static_cast<double>(k) / rate_hz) : times[k];
    sp.T_world_body = SE3(Rn, t);
    tr.push_back(sp);
    nums.push_back(times.empty() ? l.number : time_lines[k]);
  }
  return Parsed{std::move(tr), std::move(nums), times.empty() ? path : times_path};
}

std::string format_seconds(int64_t t_ns) {
  const bool neg = t_ns < 0;
  const uint64_t a = neg ? static_cast<uint64_t>(-(t_ns + 1)) + 1 : static_cast<uint64_t>(t_ns);
  char buf[64];
  std::snprintf(buf, sizeof buf, "%s%llu.%09llu", neg ? "-" : "",
                static_cast<unsigned long long>(a / 1000000000ULL),
                static_cast<unsigned long long>(a % 1000000000ULL));
  return buf;
}

// Canonical sign (w >= 0) so files diff cleanly.
Quat canonical(const Quat& q) {
  return q.w() < 0 ? Quat(-q.w(), -q.x(), -q.y(), -q.z()) : q;
}

}  // namespace

TrajectoryFormat parse_trajectory_format(const std::string& name, const std::string& what) {
  if (name == "tum") return TrajectoryFormat::kTum;
  if (name == "kitti") return TrajectoryFormat::kKitti;
  if (name == "euroc") return TrajectoryFormat::kEuroc;
  throw InputError("", 0, what, "one of tum|kitti|euroc, got '" + name + "'");
}

TrajectoryFormat detect_trajectory_format(const std::string& path) {
  std::ifstream f = open_text_file(path);
  std::string s;
  int n = 0;
  while (std::getline(f, s)) {
    ++n;
    if (is_comment_or_blank(s)) {
      // EuRoC headers start with "#timestamp".
      if (s.find("#timestamp") != std::string::npos && s.find(',') != std::string::npos) {
        return TrajectoryFormat::kEuroc;
      }
      continue;
    }
    const auto toks = split_tokens(s);
    const bool commas = s.find(',') != std::string::npos;
    if (commas && toks.size() >= 8) return TrajectoryFormat::kEuroc;
    if (toks.size() == 8) return TrajectoryFormat::kTum;
    if (toks.size() == 12) return TrajectoryFormat::kKitti;
    throw InputError(path, n, "format",
                     "8 columns (TUM), 12 (KITTI) or >= 8 comma-separated (EuRoC); got " +
                         std::to_string(toks.size()) + " columns");
  }
  throw InputError(path, 0, "", "a trajectory with at least one pose (file is empty)");
}

Trajectory read_trajectory(const std::string& path, TrajectoryFormat format,
                           const TrajectoryReadOptions& options, int* dropped, int* repeated) {
  Parsed p;
  switch (format) {
    case TrajectoryFormat::kTum: p = read_tum(path); break;
    case TrajectoryFormat::kEuroc: p = read_euroc(path); break;
    case TrajectoryFormat::kKitti:
      p = read_kitti(path, options.kitti_times_path, options.kitti_rate_hz);
      break;
  }
  if (repeated) *repeated = 0;
  const int n = check_sorted(p.tr, p.lines, p.stamp_file, options.keep_first_of_duplicate_stamps,
                             options.keep_duplicate_stamps, repeated);
  if (dropped) *dropped = n;
  return std::move(p.tr);
}

Trajectory read_trajectory(const std::string& path, TrajectoryFormat format,
                           const std::string& kitti_times_path, double kitti_rate_hz) {
  TrajectoryReadOptions o;
  o.kitti_times_path = kitti_times_path;
  o.kitti_rate_hz = kitti_rate_hz;
  return read_trajectory(path, format, o);
}

void write_tum(const std::string& path, const Trajectory& trajectory) {
  std::string out = "# timestamp tx ty tz qx qy qz qw\n";
  char buf[256];
  for (const auto& sp : trajectory) {
    const Vec3& t = sp.T_world_body.translation();
    const Quat q = canonical(sp.T_world_body.quat());
    std::snprintf(buf, sizeof buf, " %.9f %.9f %.9f %.9f %.9f %.9f %.9f\n", t.x(), t.y(), t.z(),
                  q.x(), q.y(), q.z(), q.w());
    out += format_seconds(sp.t_ns);
    out += buf;
  }
  write_file_atomic(path, out);
}

void write_kitti(const std::string& path, const Trajectory& trajectory) {
  std::string out;
  char buf[64];
  for (const auto& sp : trajectory) {
    const Mat3 R = sp.T_world_body.rotation();
    const Vec3& t = sp.T_world_body.translation();
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < 4; ++c) {
        std::snprintf(buf, sizeof buf, "%s%.9e", (r == 0 && c == 0) ? "" : " ", c < 3 ? R(r, c) : t(r));
        out += buf;
      }
    }
    out += '\n';
  }
  write_file_atomic(path, out);
}

void write_euroc_groundtruth(const std::string& path, const Trajectory& trajectory,
                             const std::vector<Vec3>& velocities_world) {
  if (!velocities_world.empty() && velocities_world.size() != trajectory.size()) {
    throw InputError(path, 0, "velocities_world", "one velocity per pose or none");
  }
  std::string out =
      "#timestamp, p_RS_R_x [m], p_RS_R_y [m], p_RS_R_z [m], q_RS_w [], q_RS_x [], q_RS_y [], "
      "q_RS_z [], v_RS_R_x [m s^-1], v_RS_R_y [m s^-1], v_RS_R_z [m s^-1], b_w_RS_S_x [rad s^-1], "
      "b_w_RS_S_y [rad s^-1], b_w_RS_S_z [rad s^-1], b_a_RS_S_x [m s^-2], b_a_RS_S_y [m s^-2], "
      "b_a_RS_S_z [m s^-2]\n";
  char buf[512];
  for (size_t i = 0; i < trajectory.size(); ++i) {
    const auto& sp = trajectory[i];
    const Vec3& t = sp.T_world_body.translation();
    const Quat q = canonical(sp.T_world_body.quat());
    const Vec3 v = velocities_world.empty() ? Vec3::Zero() : velocities_world[i];
    // Synthetic ground truth has no IMU: biases are written as zeros to keep the 17 columns.
    std::snprintf(buf, sizeof buf, "%lld,%.9f,%.9f,%.9f,%.9f,%.9f,%.9f,%.9f,%.9f,%.9f,%.9f,0,0,0,0,0,0\n",
                  static_cast<long long>(sp.t_ns), t.x(), t.y(), t.z(), q.w(), q.x(), q.y(), q.z(),
                  v.x(), v.y(), v.z());
    out += buf;
  }
  write_file_atomic(path, out);
}

}  // namespace mcvo
