#include "vo/soak.hpp"

#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "vo/synthetic.hpp"
#include "vo/system.hpp"

namespace mcvo::vo {
namespace {

// A "VmRSS:   1234 kB" style line of /proc/self/status, in MiB (-1 if missing).
double status_mib(const std::string& key) {
  std::ifstream in("/proc/self/status");
  std::string line;
  while (std::getline(in, line))
    if (line.rfind(key + ":", 0) == 0) {
      std::istringstream ls(line.substr(key.size() + 1));
      double kb = 0;
      ls >> kb;
      return kb / 1024.0;
    }
  return -1;
}

}  // namespace

std::string SoakOptions::check() const {
  if (frames < 1) return "soak.frames must be >= 1";
  if (every < 1) return "soak.every must be >= 1";
  if (width < 64 || width > 4096) return "soak.width must be in [64, 4096]";
  if (height < 48 || height > 4096) return "soak.height must be in [48, 4096]";
  return {};
}

std::vector<SoakRow> run_soak(const SoakOptions& so, const VoOptions& o,
                              const std::function<void(const SoakRow&)>& on_row) {
  if (const std::string e = so.check(); !e.empty()) throw std::invalid_argument(e);
  RigOptions ro;
  ro.preset = "stereo";
  ro.width = so.width;
  ro.height = so.height;
  const Rig rig = make_rig(ro);
  VoSystem system(rig, o);
  // Circles of radius 10 m about the centre of a 40 m x 40 m box: 5 m/s, one lap per 12.6 s.
  const double radius = 10.0, speed = 5.0;
  const double yaw_rate_dps = speed / radius * 180.0 / M_PI;
  SyntheticStream stream(rig, make_box_scene(6, 20.0, 40.0, 10.0), so.frames, speed, yaw_rate_dps,
                         SE3(Quat::Identity(), Vec3(0, -radius, 0)));
  std::vector<SoakRow> rows;
  MultiFrame f;
  int frame = 0, lost = 0;
  while (stream.next(&f)) {
    const FrameStatus st = system.process(f);
    lost += st.quality == Quality::kLost ? 1 : 0;
    ++frame;
    if (frame % so.every != 0 && frame != so.frames) continue;
    if (frame == so.frames) system.finish();
    SoakRow r;
    r.frame = frame;
    r.t_s = frame / rig.rate_hz;
    r.rss_mib = status_mib("VmRSS");
    r.peak_rss_mib = status_mib("VmHWM");
    r.keyframes = system.num_keyframes();
    r.segments = system.num_segments();
    r.lost_frames = lost;
    r.mapper_runs = system.mapper_runs();
    rows.push_back(r);
    if (on_row) on_row(r);
  }
  return rows;
}

double rss_growth_mib_per_min(const std::vector<SoakRow>& rows, double warmup_s) {
  // Least-squares slope: the allocator moves the resident set by a few MiB either way between
  // rows, which a slope between two rows would take for growth.
  double n = 0, mt = 0, mr = 0;
  for (const SoakRow& r : rows)
    if (r.t_s >= warmup_s) {
      n += 1;
      mt += r.t_s;
      mr += r.rss_mib;
    }
  if (n < 2) return 0.0;
  mt /= n;
  mr /= n;
  double cov = 0, var = 0;
  for (const SoakRow& r : rows)
    if (r.t_s >= warmup_s) {
      cov += (r.t_s - mt) * (r.rss_mib - mr);
      var += (r.t_s - mt) * (r.t_s - mt);
    }
  return var > 0 ? 60.0 * cov / var : 0.0;
}

}  // namespace mcvo::vo
