// mcvo_vo_soak: memory over a long VO run on the analytic synthetic world (no renderer, no disk).
// A stereo rig drives circles inside a box at constant speed and yaw rate, the VO (default
// options: inline mapper, window 7) tracks it, and every --every frames one CSV row reports the
// resident set (VmRSS) and its peak so far (VmHWM) from /proc/self/status.
//
// Usage: mcvo_vo_soak [--frames N] [--every K] [--threaded] [--width W --height H]
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>

#include "vo/synthetic.hpp"
#include "vo/system.hpp"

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

int int_arg(int argc, char** argv, int& i) {
  if (i + 1 >= argc) {
    std::cerr << "mcvo_vo_soak: " << argv[i] << " needs a value\n";
    std::exit(2);
  }
  return std::atoi(argv[++i]);
}

}  // namespace

int main(int argc, char** argv) {
  using namespace mcvo;
  int frames = 12000, every = 200, width = 320, height = 240;
  bool threaded = false;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--frames")) frames = int_arg(argc, argv, i);
    else if (!std::strcmp(argv[i], "--every")) every = int_arg(argc, argv, i);
    else if (!std::strcmp(argv[i], "--width")) width = int_arg(argc, argv, i);
    else if (!std::strcmp(argv[i], "--height")) height = int_arg(argc, argv, i);
    else if (!std::strcmp(argv[i], "--threaded")) threaded = true;
    else {
      std::cerr << "usage: mcvo_vo_soak [--frames N] [--every K] [--threaded] [--width W --height H]\n";
      return 2;
    }
  }
  if (frames < 1 || every < 1 || width < 64 || height < 48) {
    std::cerr << "mcvo_vo_soak: --frames and --every must be >= 1, --width >= 64, --height >= 48\n";
    return 2;
  }
  RigOptions ro;
  ro.preset = "stereo";
  ro.width = width;
  ro.height = height;
  const Rig rig = make_rig(ro);
  vo::VoOptions o;
  o.mapper.threaded = threaded;
  vo::VoSystem system(rig, o);
  // Circles of radius 10 m about the centre of a 40 m x 40 m box: 5 m/s, one lap per 12.6 s.
  const double radius = 10.0, speed = 5.0;
  const double yaw_rate_dps = speed / radius * 180.0 / M_PI;
  vo::SyntheticStream stream(rig, vo::make_box_scene(6, 20.0, 40.0, 10.0), frames, speed, yaw_rate_dps,
                             SE3(Quat::Identity(), Vec3(0, -radius, 0)));
  std::printf("frame,t_s,rss_mib,peak_rss_mib,keyframes,segments,lost_frames,mapper_runs\n");
  MultiFrame f;
  int frame = 0, lost = 0;
  while (stream.next(&f)) {
    const vo::FrameStatus st = system.process(f);
    lost += st.quality == vo::Quality::kLost ? 1 : 0;
    ++frame;
    if (frame % every == 0 || frame == frames) {
      if (frame == frames) system.finish();
      std::printf("%d,%.2f,%.1f,%.1f,%d,%d,%d,%d\n", frame, frame / rig.rate_hz, status_mib("VmRSS"),
                  status_mib("VmHWM"), system.num_keyframes(), system.num_segments(), lost, system.mapper_runs());
      std::fflush(stdout);
    }
  }
  return 0;
}
