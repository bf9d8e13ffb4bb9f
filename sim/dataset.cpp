#include "sim/dataset.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>

#include <yaml-cpp/yaml.h>

#include "core/config.hpp"
#include "core/error.hpp"
#include "sim/image_io.hpp"
#include "sim/scenario.hpp"

namespace mcvo {
namespace fs = std::filesystem;

namespace {

std::string cam_dir(int i) { return "mav0/cam" + std::to_string(i); }

std::string matrix_rows(const Mat4& M, const std::string& indent) {
  std::ostringstream s;
  for (int r = 0; r < 4; ++r) {
    s << indent << "- [";
    for (int c = 0; c < 4; ++c) s << (c ? ", " : "") << exact_number(M(r, c));
    s << "]\n";
  }
  return s.str();
}

std::string list(const std::vector<double>& v) {
  std::string s = "[";
  for (size_t i = 0; i < v.size(); ++i) s += (i ? ", " : "") + exact_number(v[i]);
  return s + "]";
}

std::vector<double> intrinsics_of(const Camera& c) {
  const Vec4 k = c.intrinsics();
  return {k[0], k[1], k[2], k[3]};
}

// EuRoC's sensor.yaml for one camera, plus mcvo's extension keys (name, stereo_partner,
// max_theta_rad) that real EuRoC files lack and the reader treats as optional.
std::string sensor_yaml(const RigCamera& rc, int index, double rate_hz) {
  std::ostringstream s;
  const Mat4 T = rc.T_body_cam.matrix();
  s << "# General sensor definitions.\n"
    << "sensor_type: camera\n"
    << "comment: mcvo synthetic camera " << index << " (" << rc.name << ")\n\n"
    << "# Sensor extrinsics wrt. the body-frame.\n"
    << "T_BS:\n  cols: 4\n  rows: 4\n  data: [";
  for (int i = 0; i < 16; ++i) s << (i ? (i % 4 == 0 ? ",\n         " : ", ") : "") << exact_number(T(i / 4, i % 4));
  s << "]\n\n# Camera specific definitions.\n"
    << "rate_hz: " << exact_number(rate_hz) << "\n"
    << "resolution: [" << rc.camera.width() << ", " << rc.camera.height() << "]\n"
    << "camera_model: pinhole\n"
    << "intrinsics: " << list(intrinsics_of(rc.camera)) << " #fu, fv, cu, cv\n"
    << "distortion_model: " << (rc.camera.distortion_name() == "none" ? "none" : "equidistant") << "\n"
    << "distortion_coefficients: " << list(rc.camera.distortion()) << "\n\n"
    << "# mcvo extensions.\n"
    << "name: " << rc.name << "\n"
    << "stereo_partner: " << rc.stereo_partner << "\n"
    << "# Photometric calibration: I = 255 (g V L)^(1/gamma), V = (1 - s) + s cos^4(theta).\n"
    << "vignetting_cos4: " << exact_number(rc.photometric.vignetting) << "\n"
    << "response_gamma: " << exact_number(rc.photometric.gamma) << "\n";
  if (const auto* kb = std::get_if<KannalaBrandt>(&rc.camera.model()))
    s << "max_theta_rad: " << exact_number(kb->max_theta) << "\n";
  return s.str();
}

// mav0/body.yaml: a note on the body frame and the lamps on the body (mcvo's extension).
std::string body_yaml(const Rig& rig) {
  std::ostringstream s;
  s << "# Body frame: x forward, y left, z up; origin on the ground below the rig centre.\n"
    << "comment: mcvo vehicle body\n"
    << "# Lamps on the body (active illumination): position [m] and unit axis in the body frame,\n"
    << "# radiant intensity on the axis [W/sr], cosines of the full-intensity and zero-intensity\n"
    << "# half angles (both -1: a point lamp).\n"
    << "illuminators:" << (rig.illuminators.empty() ? " []" : "") << "\n";
  for (const Illuminator& l : rig.illuminators)
    s << "  - position: " << list({l.position_body.x(), l.position_body.y(), l.position_body.z()}) << "\n"
      << "    axis: " << list({l.axis_body.x(), l.axis_body.y(), l.axis_body.z()}) << "\n"
      << "    intensity_w_sr: " << exact_number(l.intensity_w_sr) << "\n"
      << "    cos_inner: " << exact_number(l.cos_inner) << "\n"
      << "    cos_outer: " << exact_number(l.cos_outer) << "\n";
  return s.str();
}

// Kalibr's camchain.yaml (camN: ..., T_cn_cnm1 for N > 0) plus T_body_cam.
std::string camchain_yaml(const Rig& rig) {
  std::ostringstream s;
  for (int i = 0; i < rig.size(); ++i) {
    const RigCamera& rc = rig.cameras[i];
    s << "cam" << i << ":\n";
    if (i > 0) {
      const SE3 T_cn_cnm1 = rc.T_body_cam.inverse() * rig.cameras[i - 1].T_body_cam;
      s << "  T_cn_cnm1:\n" << matrix_rows(T_cn_cnm1.matrix(), "  ");
    }
    s << "  T_body_cam:\n" << matrix_rows(rc.T_body_cam.matrix(), "  ");
    s << "  camera_model: pinhole\n"
      << "  intrinsics: " << list(intrinsics_of(rc.camera)) << "\n"
      << "  distortion_model: " << rc.camera.distortion_name() << "\n"
      << "  distortion_coeffs: " << list(rc.camera.distortion()) << "\n"
      << "  resolution: [" << rc.camera.width() << ", " << rc.camera.height() << "]\n"
      << "  rostopic: /cam" << i << "/image_raw\n";
  }
  return s.str();
}

// ------------------------------------------------------------------------------------------
// Reading helpers.

// The whole token as a finite number: text, trailing characters, inf, nan and overflow
// (1e999) are all false, where std::stod would accept some and throw std::out_of_range on others.
bool parse_finite(const std::string& token, double* v) {
  const char* b = token.data();
  const char* e = b + token.size();
  if (b != e && *b == '+') ++b;
  const auto [p, ec] = std::from_chars(b, e, *v);
  return ec == std::errc() && p == e && b != e && std::isfinite(*v);
}

YAML::Node load_sensor_yaml(const std::string& path) {
  if (!fs::exists(path)) throw InputError(path, 0, "", "file not found (each camera folder needs a sensor.yaml)");
  if (fs::is_directory(path)) throw InputError(path, 0, "", "is a directory; expected a YAML file");
  std::ifstream f(path);
  std::stringstream ss;
  ss << f.rdbuf();
  std::string text = ss.str();
  // OpenCV-style files start with "%YAML:1.0", which is not YAML: blank it (keep line numbers).
  if (text.rfind("%YAML:", 0) == 0) text = "#" + text.substr(1);
  return parse_yaml_string(text, path);
}

int key_line(const YAML::Node& map, const std::string& key) {
  for (auto it = map.begin(); it != map.end(); ++it)
    if (it->first.as<std::string>() == key) return it->first.Mark().line + 1;
  return 0;
}

std::vector<double> numbers(const YAML::Node& map, const std::string& key, const std::string& file, size_t n_min,
                            size_t n_max) {
  const YAML::Node n = map[key];
  const std::string want = n_min == n_max ? std::to_string(n_min) + " numbers" :
                                            std::to_string(n_min) + " to " + std::to_string(n_max) + " numbers";
  if (!n.IsDefined() || n.IsNull()) throw InputError(file, 0, key, "missing; expected a list of " + want);
  std::vector<double> out;
  if (!n.IsSequence()) throw InputError(file, key_line(map, key), key, "expected a list of " + want);
  for (const auto& e : n) {
    double v;
    if (!e.IsScalar() || !YAML::convert<double>::decode(e, v) || !std::isfinite(v))
      throw InputError(file, key_line(map, key), key, "expected a list of " + want);
    out.push_back(v);
  }
  if (out.size() < n_min || out.size() > n_max)
    throw InputError(file, key_line(map, key), key, "expected " + want + ", got " + std::to_string(out.size()));
  return out;
}

// A number in [lo, hi] at map[key] (present), else InputError naming file, line and key.
double scalar_number(const YAML::Node& map, const std::string& key, const std::string& file, double lo, double hi) {
  const YAML::Node n = map[key];
  double v = 0;
  if (!n.IsScalar() || !parse_finite(n.Scalar(), &v) || !(v >= lo && v <= hi))
    throw InputError(file, key_line(map, key), key,
                     "expected a number in [" + exact_number(lo) + ", " + exact_number(hi) + "]");
  return v;
}

// The text at map[key], def when absent; a list or map there is an error naming file, line, key.
std::string text_of(const YAML::Node& map, const std::string& key, const std::string& def, const std::string& file) {
  const YAML::Node n = map[key];
  if (!n.IsDefined() || n.IsNull()) return def;
  if (!n.IsScalar()) throw InputError(file, key_line(map, key), key, "expected a single value, not a list or map");
  return n.Scalar();
}

// The lamps of mav0/body.yaml (absent file or key: none).
std::vector<Illuminator> read_illuminators(const std::string& file) {
  if (!fs::exists(file)) return {};
  const YAML::Node y = load_sensor_yaml(file);
  const YAML::Node list_node = y["illuminators"];
  if (!list_node.IsDefined() || list_node.IsNull()) return {};
  if (!list_node.IsSequence())
    throw InputError(file, key_line(y, "illuminators"), "illuminators", "expected a list of lamps");
  std::vector<Illuminator> out;
  for (size_t k = 0; k < list_node.size(); ++k) {
    const YAML::Node l = list_node[k];
    const std::string key = "illuminators[" + std::to_string(k) + "]";
    if (!l.IsMap())
      throw InputError(file, l.Mark().line + 1, key, "expected a map with position, axis, intensity_w_sr, cos_inner, cos_outer");
    const auto scalar = [&](const std::string& name) {
      double v = 0;
      if (!l[name].IsDefined() || !l[name].IsScalar() || !YAML::convert<double>::decode(l[name], v) || !std::isfinite(v))
        throw InputError(file, l.Mark().line + 1, key + "." + name, "expected a number");
      return v;
    };
    Illuminator il;
    const std::vector<double> p = numbers(l, "position", file, 3, 3), a = numbers(l, "axis", file, 3, 3);
    il.position_body = Vec3(p[0], p[1], p[2]);
    il.axis_body = Vec3(a[0], a[1], a[2]);
    if (!(il.axis_body.norm() > 1e-9)) throw InputError(file, l.Mark().line + 1, key + ".axis", "expected a non-zero vector");
    il.axis_body.normalize();
    il.intensity_w_sr = scalar("intensity_w_sr");
    il.cos_inner = scalar("cos_inner");
    il.cos_outer = scalar("cos_outer");
    // The rig checks these too, but only this file can say where the lamp is written.
    if (!(il.intensity_w_sr >= 0))
      throw InputError(file, key_line(l, "intensity_w_sr"), key + ".intensity_w_sr", "expected a number >= 0");
    if (!(il.cos_outer >= -1 && il.cos_inner <= 1 && (il.cos_outer <= -1 || il.cos_outer < il.cos_inner)))
      throw InputError(file, key_line(l, "cos_outer"), key + ".cos_outer",
                       "expected -1 <= cos_outer < cos_inner <= 1 (or both -1 for a point lamp)");
    out.push_back(il);
  }
  return out;
}

RigCamera read_sensor(const std::string& file, int index, double* rate_hz, bool* has_partner) {
  const YAML::Node y = load_sensor_yaml(file);
  const std::string type = text_of(y, "sensor_type", "camera", file);
  if (type != "camera") throw InputError(file, key_line(y, "sensor_type"), "sensor_type", "expected camera");
  RigCamera rc;
  rc.name = text_of(y, "name", "cam" + std::to_string(index), file);
  const YAML::Node tbs = y["T_BS"];
  if (!tbs.IsDefined() || !tbs.IsMap())
    throw InputError(file, key_line(y, "T_BS"), "T_BS", "expected a map with cols: 4, rows: 4, data: [16 numbers]");
  const std::vector<double> d = numbers(tbs, "data", file, 16, 16);
  Mat4 M;
  for (int i = 0; i < 16; ++i) M(i / 4, i % 4) = d[i];
  const std::string why = check_rotation(M.topLeftCorner<3, 3>(), 1e-5);
  if (!why.empty()) throw InputError(file, key_line(y, "T_BS"), "T_BS", "rotation block is not a rotation: " + why);
  // Real calibrations are orthonormal to ~1e-6 only: re-orthonormalise through the quaternion.
  rc.T_body_cam = SE3::from_matrix(M);
  const std::vector<double> res = numbers(y, "resolution", file, 2, 2);
  for (const double v : res)
    if (!(v >= 8 && v <= 16384 && v == std::floor(v)))
      throw InputError(file, key_line(y, "resolution"), "resolution",
                       "expected [width, height] in whole pixels within [8, 16384], got " + exact_number(v));
  const std::vector<double> k = numbers(y, "intrinsics", file, 4, 4);
  const std::string model = text_of(y, "camera_model", "pinhole", file);
  if (model != "pinhole")
    throw InputError(file, key_line(y, "camera_model"), "camera_model", "pinhole (with distortion_model none, "
                     "equidistant or radial-tangential with zero coefficients); got '" + model + "'");
  const std::string dm = text_of(y, "distortion_model", "none", file);
  std::vector<double> dist;
  if (y["distortion_coefficients"].IsDefined()) dist = numbers(y, "distortion_coefficients", file, 0, 8);
  const bool all_zero = std::all_of(dist.begin(), dist.end(), [](double v) { return v == 0.0; });
  const int w = static_cast<int>(res[0]), h = static_cast<int>(res[1]);
  if (dm == "none" || ((dm == "radial-tangential" || dm == "radtan") && all_zero)) {
    rc.camera = Camera(Pinhole{k[0], k[1], k[2], k[3]}, w, h);
  } else if (dm == "equidistant" || dm == "kannala-brandt") {
    if (dist.size() != 4) throw InputError(file, key_line(y, "distortion_coefficients"), "distortion_coefficients",
                                           "4 coefficients k1..k4 for the equidistant model");
    KannalaBrandt kb;
    kb.fx = k[0], kb.fy = k[1], kb.cx = k[2], kb.cy = k[3];
    kb.k1 = dist[0], kb.k2 = dist[1], kb.k3 = dist[2], kb.k4 = dist[3];
    if (y["max_theta_rad"].IsDefined()) kb.max_theta = scalar_number(y, "max_theta_rad", file, 1e-6, M_PI);
    rc.camera = Camera(kb, w, h);
  } else if (dm == "radial-tangential" || dm == "radtan") {
    throw InputError(file, key_line(y, "distortion_model"), "distortion_model",
                     "mcvo has only pinhole and equidistant models: radial-tangential distortion with non-zero "
                     "coefficients is not supported; rectify the images first (zero coefficients are read as pinhole)");
  } else {
    throw InputError(file, key_line(y, "distortion_model"), "distortion_model",
                     "one of none, equidistant, radial-tangential; got '" + dm + "'");
  }
  const std::string cerr = rc.camera.check();
  if (!cerr.empty()) throw InputError(file, key_line(y, "intrinsics"), "intrinsics", cerr);
  if (y["rate_hz"].IsDefined()) *rate_hz = scalar_number(y, "rate_hz", file, 1e-3, 1000);
  // Optional photometric calibration (mcvo's keys; absent in real EuRoC: linear, no fall-off).
  const auto scalar_in = [&](const std::string& key, double lo, double hi, double def) {
    if (!y[key].IsDefined()) return def;
    double v = 0;
    if (!y[key].IsScalar() || !YAML::convert<double>::decode(y[key], v) || !(v >= lo && v <= hi))
      throw InputError(file, key_line(y, key), key,
                       "expected a number in [" + exact_number(lo) + ", " + exact_number(hi) + "]");
    return v;
  };
  rc.photometric.vignetting = scalar_in("vignetting_cos4", 0.0, 1.0, 0.0);
  rc.photometric.gamma = scalar_in("response_gamma", 0.2, 5.0, 1.0);
  *has_partner = y["stereo_partner"].IsDefined();
  if (*has_partner) {
    const double p = scalar_number(y, "stereo_partner", file, -1, 15);
    if (p != std::floor(p))
      throw InputError(file, key_line(y, "stereo_partner"), "stereo_partner", "expected a camera index or -1");
    rc.stereo_partner = static_cast<int>(p);
  }
  return rc;
}

struct CsvRow {
  int line;
  std::vector<std::string> cols;
};
std::vector<CsvRow> read_csv(const std::string& path) {
  if (fs::is_directory(path)) throw InputError(path, 0, "", "is a directory; expected a CSV file");
  std::ifstream f(path);
  if (!f) throw InputError(path, 0, "", "file not found");
  std::vector<CsvRow> rows;
  std::string line;
  for (int n = 1; std::getline(f, line); ++n) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    const size_t first = line.find_first_not_of(" \t");
    if (first == std::string::npos || line[first] == '#') continue;
    CsvRow r{n, {}};
    std::stringstream ss(line);
    for (std::string c; std::getline(ss, c, ',');) {
      const size_t a = c.find_first_not_of(" \t"), b = c.find_last_not_of(" \t");
      r.cols.push_back(a == std::string::npos ? "" : c.substr(a, b - a + 1));
    }
    rows.push_back(r);
  }
  return rows;
}

int64_t parse_ns(const std::string& s, const std::string& file, int line) {
  try {
    size_t used = 0;
    const long long v = std::stoll(s, &used);
    if (used == s.size()) return v;
  } catch (const std::exception&) {
  }
  throw InputError(file, line, "", "expected a timestamp in integer nanoseconds, got '" + s + "'");
}

// Exposure [s] of every frame (times from data.csv, whose rows are on data_lines) from
// exposures.csv: each frame exactly once, each value finite and >= 0 (0 = unknown, as in
// CameraImage), no row for other times.
std::vector<double> read_exposures(const std::string& file, const std::vector<int64_t>& times,
                                   const std::vector<int>& data_lines) {
  std::map<int64_t, size_t> frame_of;
  for (size_t k = 0; k < times.size(); ++k) frame_of[times[k]] = k;
  std::vector<double> out(times.size(), 0.0);
  std::vector<int> line_of(times.size(), 0);
  for (const CsvRow& row : read_csv(file)) {
    if (row.cols.size() < 2) throw InputError(file, row.line, "", "expected 'timestamp [ns],exposure [s]'");
    const int64_t t = parse_ns(row.cols[0], file, row.line);
    double v = 0;
    if (!parse_finite(row.cols[1], &v) || !(v >= 0))
      throw InputError(file, row.line, "exposure",
                       "a finite exposure time in seconds >= 0 (0 = unknown), got '" + row.cols[1] + "'");
    const auto it = frame_of.find(t);
    if (it == frame_of.end())
      throw InputError(file, row.line, "timestamp", "a timestamp of an image in data.csv; " + row.cols[0] + " is none");
    if (line_of[it->second] > 0)
      throw InputError(file, row.line, "timestamp",
                       "one exposure per image; " + row.cols[0] + " was given on line " +
                           std::to_string(line_of[it->second]) + " already");
    out[it->second] = v;
    line_of[it->second] = row.line;
  }
  for (size_t k = 0; k < times.size(); ++k)
    if (line_of[k] == 0)
      throw InputError(file, 0, "", "an exposure for every image; none for " + std::to_string(times[k]) +
                                        " (data.csv line " + std::to_string(data_lines[k]) + ")");
  return out;
}

std::vector<std::string> sorted_pngs(const fs::path& dir) {
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(dir)) {
    const std::string ext = e.path().extension().string();
    if (e.is_regular_file() && (ext == ".png" || ext == ".PNG")) names.push_back(e.path().filename().string());
  }
  std::sort(names.begin(), names.end());
  return names;
}

}  // namespace

// -------------------------------------------------------------------------------------------
// Writer

DatasetWriter::DatasetWriter(const std::string& out_dir, const Rig& rig, const std::string& scenario_yaml)
    : staged_(out_dir), rig_(rig), scenario_yaml_(scenario_yaml), exposures_(rig.size()) {
  const std::string err = rig.check();
  if (!err.empty()) throw std::invalid_argument("DatasetWriter: " + err);
  for (int i = 0; i < rig.size(); ++i) fs::create_directories(staged_.path() / cam_dir(i) / "data");
}

void DatasetWriter::write_frame(const MultiFrame& frame) {
  if (finished_) throw std::logic_error("DatasetWriter::write_frame after finish()");
  if (static_cast<int>(frame.cameras.size()) != rig_.size())
    throw std::invalid_argument("DatasetWriter: frame has " + std::to_string(frame.cameras.size()) +
                                " images for a rig of " + std::to_string(rig_.size()));
  if (!times_.empty() && frame.t_ns <= times_.back())
    throw std::invalid_argument("DatasetWriter: timestamps must increase (" + std::to_string(frame.t_ns) + ")");
  const std::string stamp = std::to_string(frame.t_ns);
  for (int i = 0; i < rig_.size(); ++i) {
    const CameraImage& ci = frame.cameras[i];
    const Camera& cam = rig_.cameras[i].camera;
    if (ci.image.width != cam.width() || ci.image.height != cam.height())
      throw std::invalid_argument("DatasetWriter: image of camera " + std::to_string(i) + " is " +
                                  std::to_string(ci.image.width) + "x" + std::to_string(ci.image.height) +
                                  ", the rig says " + std::to_string(cam.width()) + "x" + std::to_string(cam.height()));
    const fs::path dir = staged_.path() / cam_dir(i);
    write_png8((dir / "data" / (stamp + ".png")).string(), ci.image);
    if (ci.depth_m) {
      fs::create_directories(dir / "depth");
      write_exr_float((dir / "depth" / (stamp + ".exr")).string(), *ci.depth_m);
      depth_ = true;
    }
    exposures_[i].push_back(ci.exposure_s);
  }
  times_.push_back(frame.t_ns);
}

void DatasetWriter::finish(const Trajectory& ground_truth, const std::vector<Vec3>& velocities_world,
                           const Trajectory& mocap) {
  if (finished_) throw std::logic_error("DatasetWriter::finish called twice");
  const fs::path root = staged_.path();
  for (int i = 0; i < rig_.size(); ++i) {
    std::string data = "#timestamp [ns],filename\n", exp = "#timestamp [ns],exposure [s]\n";
    for (size_t k = 0; k < times_.size(); ++k) {
      data += std::to_string(times_[k]) + "," + std::to_string(times_[k]) + ".png\n";
      exp += std::to_string(times_[k]) + "," + exact_number(exposures_[i][k]) + "\n";
    }
    write_file_atomic(root / cam_dir(i) / "data.csv", data);
    write_file_atomic(root / cam_dir(i) / "exposures.csv", exp);
    write_file_atomic(root / cam_dir(i) / "sensor.yaml", sensor_yaml(rig_.cameras[i], i, rig_.rate_hz));
  }
  fs::create_directories(root / "mav0/state_groundtruth_estimate0");
  write_euroc_groundtruth((root / "mav0/state_groundtruth_estimate0/data.csv").string(), ground_truth, velocities_world);
  write_file_atomic(root / "mav0/body.yaml", body_yaml(rig_));
  write_tum((root / "groundtruth.tum").string(), ground_truth);
  if (!mocap.empty()) write_tum((root / "mocap.tum").string(), mocap);
  write_file_atomic(root / "camchain.yaml", camchain_yaml(rig_));
  write_file_atomic(root / "scenario.yaml", scenario_yaml_);
  staged_.commit();
  finished_ = true;
}

// -------------------------------------------------------------------------------------------
// Reader

SE3 kitti_T_body_cam0() {
  Mat3 R;
  R.col(0) = Vec3(0, -1, 0);  // camera x (right) = body -y
  R.col(1) = Vec3(0, 0, -1);  // camera y (down)  = body -z
  R.col(2) = Vec3(1, 0, 0);   // camera z (ahead) = body x
  return SE3(R, Vec3::Zero());
}

std::unique_ptr<DatasetReader> DatasetReader::open(const std::string& path) {
  std::unique_ptr<DatasetReader> r(new DatasetReader());
  r->root_ = path;
  const fs::path p(path);
  if (!fs::is_directory(p)) throw InputError(path, 0, "", "dataset folder not found");
  if (fs::is_directory(p / "mav0")) {
    r->open_euroc();
  } else if (fs::exists(p / "calib.txt") && fs::is_directory(p / "image_0") && fs::is_directory(p / "image_1")) {
    r->open_kitti("image_0", "image_1");
  } else if (fs::exists(p / "calib.txt") && fs::is_directory(p / "image_l") && fs::is_directory(p / "image_r")) {
    r->open_kitti("image_l", "image_r");
  } else {
    throw InputError(path, 0, "",
                     "not a dataset: expected an EuRoC layout (mav0/cam<i>/...) or a KITTI odometry sequence "
                     "(calib.txt with image_0/image_1 or image_l/image_r)");
  }
  return r;
}

void DatasetReader::open_euroc() {
  format_ = "euroc";
  const fs::path root(root_);
  int n = 0;
  while (fs::is_directory(root / cam_dir(n))) ++n;
  if (n == 0) throw InputError((root / "mav0").string(), 0, "", "no camera folder mav0/cam0");
  double rate = 20.0;
  bool any_partner = false;
  std::vector<std::vector<int64_t>> cam_times(n);
  std::vector<std::vector<std::string>> cam_files(n);
  std::vector<std::vector<int>> data_csv_lines(n);
  for (int i = 0; i < n; ++i) {
    double r = rate;
    bool has_partner = false;
    rig_.cameras.push_back(read_sensor((root / cam_dir(i) / "sensor.yaml").string(), i, &r, &has_partner));
    if (i == 0) rate = r;
    any_partner = any_partner || has_partner;
    const std::string csv = (root / cam_dir(i) / "data.csv").string();
    for (const CsvRow& row : read_csv(csv)) {
      if (row.cols.size() < 2) throw InputError(csv, row.line, "", "expected 'timestamp [ns],filename'");
      cam_times[i].push_back(parse_ns(row.cols[0], csv, row.line));
      data_csv_lines[i].push_back(row.line);
      const std::string img = (root / cam_dir(i) / "data" / row.cols[1]).string();
      if (!fs::exists(img))
        throw InputError(img, 0, "", "image listed in " + csv + " line " + std::to_string(row.line) + " is missing");
      cam_files[i].push_back(img);
    }
    if (cam_times[i].empty()) throw InputError(csv, 0, "", "no images listed");
    for (size_t k = 1; k < cam_times[i].size(); ++k)
      if (cam_times[i][k] <= cam_times[i][k - 1])
        throw InputError(csv, 0, "", "timestamps must increase (entry " + std::to_string(k) + ")");
  }
  // Real EuRoC stereo: two cameras without mcvo's partner key are a stereo pair.
  if (n == 2 && !any_partner) rig_.cameras[0].stereo_partner = 1, rig_.cameras[1].stereo_partner = 0;
  rig_.rate_hz = rate;
  rig_.illuminators = read_illuminators((root / "mav0/body.yaml").string());
  const std::string rig_err = rig_.check();
  if (!rig_err.empty()) throw InputError((root / "mav0").string(), 0, "", "cameras do not form a rig: " + rig_err);
  const std::string csv0 = (root / cam_dir(0) / "data.csv").string();
  for (int i = 1; i < n; ++i) {
    const std::string csv = (root / cam_dir(i) / "data.csv").string();
    if (cam_times[i].size() != cam_times[0].size())
      throw InputError(csv, 0, "", "lists " + std::to_string(cam_times[i].size()) + " images but " + csv0 + " lists " +
                                       std::to_string(cam_times[0].size()) + ": every camera needs the same frames");
    for (size_t k = 0; k < cam_times[0].size(); ++k)
      if (cam_times[i][k] != cam_times[0][k])
        throw InputError(csv, 0, "", "timestamp " + std::to_string(cam_times[i][k]) + " of entry " + std::to_string(k) +
                                         " differs from " + std::to_string(cam_times[0][k]) + " in " + csv0);
  }
  times_ = cam_times[0];
  const size_t F = times_.size();
  images_.assign(F, std::vector<std::string>(n));
  depths_.assign(F, std::vector<std::string>(n));
  exposures_.assign(F, std::vector<double>(n, 0.0));
  for (int i = 0; i < n; ++i) {
    const fs::path ef = root / cam_dir(i) / "exposures.csv";
    // Real EuRoC data has no exposures.csv: exposure unknown (0). When the file is there, it must
    // give one valid exposure per image, or the photometric model would silently use 0.
    const std::vector<double> exp = fs::exists(ef) ? read_exposures(ef.string(), times_, data_csv_lines[i]) : std::vector<double>();
    for (size_t k = 0; k < F; ++k) {
      images_[k][i] = cam_files[i][k];
      if (!exp.empty()) exposures_[k][i] = exp[k];
      const fs::path d = root / cam_dir(i) / "depth" / (std::to_string(times_[k]) + ".exr");
      if (fs::exists(d)) depths_[k][i] = d.string();
    }
  }
  const fs::path gt_euroc = root / "mav0/state_groundtruth_estimate0/data.csv", gt_tum = root / "groundtruth.tum";
  if (fs::exists(gt_euroc)) {
    ground_truth_ = read_trajectory(gt_euroc.string(), TrajectoryFormat::kEuroc);
    ground_truth_path_ = gt_euroc.string();
  } else if (fs::exists(gt_tum)) {
    ground_truth_ = read_trajectory(gt_tum.string(), TrajectoryFormat::kTum);
    ground_truth_path_ = gt_tum.string();
  }
  if (fs::exists(root / "mocap.tum")) mocap_ = read_trajectory((root / "mocap.tum").string(), TrajectoryFormat::kTum);
  const fs::path sc = root / "scenario.yaml";
  if (fs::exists(sc)) {
    std::ifstream f(sc);
    std::stringstream ss;
    ss << f.rdbuf();
    scenario_yaml_ = ss.str();
    const YAML::Node y = parse_yaml_string(scenario_yaml_, sc.string());
    lighting_ = text_of(y, "lighting", "", sc.string());
  }
}

void DatasetReader::open_kitti(const std::string& left, const std::string& right) {
  format_ = "kitti";
  const fs::path root(root_);
  const std::string calib = (root / "calib.txt").string();
  // P0, P1: labelled lines ("P0: ...") or, as in some copies, the first two unlabelled lines.
  std::map<std::string, std::vector<double>> P;
  std::map<std::string, int> P_line;
  std::vector<std::vector<double>> unlabelled;
  {
    if (fs::is_directory(calib)) throw InputError(calib, 0, "", "is a directory; expected the calibration file");
    std::ifstream f(calib);
    std::string line;
    for (int n = 1; std::getline(f, line); ++n) {
      std::stringstream ss(line);
      std::string first;
      if (!(ss >> first)) continue;
      std::string label;
      std::vector<double> v;
      if (first.back() == ':') {
        label = first.substr(0, first.size() - 1);
      } else {
        ss.clear();
        ss.str(line);
      }
      for (std::string tok; ss >> tok;) {
        double x = 0;
        if (!parse_finite(tok, &x)) throw InputError(calib, n, label, "expected finite numbers, got '" + tok + "'");
        v.push_back(x);
      }
      if ((label.empty() || label[0] == 'P') && v.size() != 12)
        throw InputError(calib, n, label, "expected 12 numbers (a 3x4 projection matrix), got " + std::to_string(v.size()));
      if (label.empty()) {
        unlabelled.push_back(v);
      } else {
        if (P.count(label)) throw InputError(calib, n, label, "each matrix once; " + label + " is given twice");
        P[label] = v;
        P_line[label] = n;
      }
    }
  }
  if (!P.count("P0") && unlabelled.size() >= 2) P["P0"] = unlabelled[0], P["P1"] = unlabelled[1];
  for (const char* key : {"P0", "P1"})
    if (!P.count(key))
      throw InputError(calib, 0, key, std::string("missing: expected projection matrices P0 and P1 (12 numbers each); ") +
                                          key + " is not given");
  const std::vector<double>&P0 = P["P0"], &P1 = P["P1"];
  for (const char* key : {"P0", "P1"})
    if (!(P[key][0] > 0 && P[key][5] > 0))
      throw InputError(calib, P_line[key], key, "focal lengths (entries 1 and 6) must be positive");
  const double baseline = -P1[3] / P1[0];
  if (!(baseline > 0))
    throw InputError(calib, P_line["P1"], "P1", "P1[0][3] must be -fx * baseline < 0 (right camera on the right)");

  const fs::path dl = root / left, dr = root / right;
  const std::vector<std::string> names_l = sorted_pngs(dl), names_r = sorted_pngs(dr);
  if (names_l.empty()) throw InputError(dl.string(), 0, "", "no PNG images");
  if (names_r.size() != names_l.size())
    throw InputError(dr.string(), 0, "", "holds " + std::to_string(names_r.size()) + " images but " + dl.string() +
                                             " holds " + std::to_string(names_l.size()));
  for (size_t k = 0; k < names_l.size(); ++k)
    if (names_l[k] != names_r[k])
      throw InputError((dr / names_l[k]).string(), 0, "", "missing: every left image needs a right image of the same name");
  const auto [w, h] = read_image_size((dl / names_l[0]).string());
  if (w < 8 || h < 8 || w > 16384 || h > 16384)
    throw InputError((dl / names_l[0]).string(), 0, "",
                     "an image of 8 to 16384 pixels a side; its header says " + std::to_string(w) + "x" + std::to_string(h));

  RigCamera c0, c1;
  c0.name = "cam0", c1.name = "cam1";
  c0.camera = Camera(Pinhole{P0[0], P0[5], P0[2], P0[6]}, w, h);
  c1.camera = Camera(Pinhole{P1[0], P1[5], P1[2], P1[6]}, w, h);
  c0.T_body_cam = kitti_T_body_cam0();
  c1.T_body_cam = kitti_T_body_cam0() * SE3(Quat::Identity(), Vec3(baseline, 0, 0));
  c0.stereo_partner = 1, c1.stereo_partner = 0;
  rig_.cameras = {c0, c1};

  const fs::path times_file = root / "times.txt";
  times_.clear();
  if (fs::exists(times_file)) {
    if (fs::is_directory(times_file)) throw InputError(times_file.string(), 0, "", "is a directory; expected a file");
    std::ifstream f(times_file);
    std::string line;
    for (int n = 1; std::getline(f, line); ++n) {
      const size_t a = line.find_first_not_of(" \t\r"), b = line.find_last_not_of(" \t\r");
      if (a == std::string::npos) continue;
      double t = 0;
      if (!parse_finite(line.substr(a, b - a + 1), &t) || std::abs(t) > 9e9)
        throw InputError(times_file.string(), n, "", "expected one time in seconds per line, got '" + line + "'");
      if (!times_.empty() && s_to_ns(t) <= times_.back())
        throw InputError(times_file.string(), n, "", "times must increase");
      times_.push_back(s_to_ns(t));
    }
    if (times_.size() != names_l.size())
      throw InputError(times_file.string(), 0, "", "lists " + std::to_string(times_.size()) + " times for " +
                                                       std::to_string(names_l.size()) + " images");
    // The span in seconds from each end (back - front in ns overflows int64 for times near +-9e9 s).
    rig_.rate_hz = times_.size() > 1 ? (times_.size() - 1) / (ns_to_s(times_.back()) - ns_to_s(times_.front())) : 10.0;
  } else {
    for (size_t k = 0; k < names_l.size(); ++k) times_.push_back(static_cast<int64_t>(k) * 100'000'000);
    rig_.rate_hz = 10.0;
  }
  const std::string rig_err = rig_.check();
  if (!rig_err.empty()) throw InputError(calib, 0, "", "cameras do not form a rig: " + rig_err);
  for (size_t k = 0; k < names_l.size(); ++k) {
    images_.push_back({(dl / names_l[k]).string(), (dr / names_l[k]).string()});
    depths_.push_back({"", ""});
    exposures_.push_back({0.0, 0.0});
  }

  const fs::path poses = root / "poses.txt";
  if (fs::exists(poses)) {
    // poses.txt holds T_w0_cam0 in camera axes (w0 = the first camera frame). The world frame
    // here is the first body frame, so T_world_body = T_body_cam0 * T_w0_cam0 * T_cam0_body.
    const Trajectory raw = read_trajectory(poses.string(), TrajectoryFormat::kKitti,
                                           fs::exists(times_file) ? times_file.string() : "", 10.0);
    if (raw.size() != names_l.size())
      throw InputError(poses.string(), 0, "", "holds " + std::to_string(raw.size()) + " poses for " +
                                                  std::to_string(names_l.size()) + " images");
    const SE3 T_bc = kitti_T_body_cam0(), T_cb = T_bc.inverse();
    Trajectory gt;
    for (size_t k = 0; k < raw.size(); ++k) gt.push_back({times_[k], T_bc * raw[k].T_world_body * T_cb});
    ground_truth_ = gt;
    ground_truth_path_ = poses.string();
  }
}

std::string DatasetReader::calibration_file(int camera) const {
  if (format_ == "kitti") return (fs::path(root_) / "calib.txt").string() + " and the first left image";
  return (fs::path(root_) / cam_dir(camera) / "sensor.yaml").string();
}

void DatasetReader::read_frame(int index, MultiFrame* out) const {
  if (index < 0 || index >= num_frames()) throw std::out_of_range("DatasetReader::read_frame index");
  out->t_ns = times_[index];
  out->cameras.assign(rig_.size(), CameraImage{});
  for (int i = 0; i < rig_.size(); ++i) {
    CameraImage& ci = out->cameras[i];
    const Camera& cam = rig_.cameras[i].camera;
    // The header first: a corrupt file may claim any size, and decoding would allocate it.
    const auto [w, h] = read_image_size(images_[index][i]);
    if (w != cam.width() || h != cam.height())
      throw InputError(images_[index][i], 0, "",
                       "image is " + std::to_string(w) + "x" + std::to_string(h) + " but the calibration (" +
                           calibration_file(i) + ") says " + std::to_string(cam.width()) + "x" +
                           std::to_string(cam.height()));
    ci.image = read_image8(images_[index][i]);
    ci.exposure_s = exposures_[index][i];
    if (!depths_[index][i].empty()) ci.depth_m = read_image_float(depths_[index][i]);
  }
}

bool DatasetReader::next(MultiFrame* out) {
  if (cursor_ >= num_frames()) return false;
  read_frame(cursor_++, out);
  return true;
}

}  // namespace mcvo
