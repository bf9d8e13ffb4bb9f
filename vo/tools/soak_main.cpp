// mcvo_vo_soak: memory over a long VO run on the analytic synthetic world (no renderer, no disk).
// A stereo rig drives circles inside a box at constant speed and yaw rate, the VO (default
// options: inline mapper, window 7) tracks it, and every --every frames one CSV row reports the
// resident set (VmRSS) and its peak so far (VmHWM) from /proc/self/status.
//
// Usage: mcvo_vo_soak [--frames N] [--every K] [--threaded] [--width W --height H]
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <iostream>

#include "vo/soak.hpp"

namespace {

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
  vo::SoakOptions so;
  so.frames = 12000;
  so.every = 200;
  so.width = 320;
  so.height = 240;
  vo::VoOptions o;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--frames")) so.frames = int_arg(argc, argv, i);
    else if (!std::strcmp(argv[i], "--every")) so.every = int_arg(argc, argv, i);
    else if (!std::strcmp(argv[i], "--width")) so.width = int_arg(argc, argv, i);
    else if (!std::strcmp(argv[i], "--height")) so.height = int_arg(argc, argv, i);
    else if (!std::strcmp(argv[i], "--threaded")) o.mapper.threaded = true;
    else {
      std::cerr << "usage: mcvo_vo_soak [--frames N] [--every K] [--threaded] [--width W --height H]\n";
      return 2;
    }
  }
  if (const std::string e = so.check(); !e.empty()) {
    std::cerr << "mcvo_vo_soak: " << e << "\n";
    return 2;
  }
  std::printf("frame,t_s,rss_mib,peak_rss_mib,keyframes,segments,lost_frames,mapper_runs\n");
  vo::run_soak(so, o, [](const vo::SoakRow& r) {
    std::printf("%d,%.2f,%.1f,%.1f,%d,%d,%d,%d\n", r.frame, r.t_s, r.rss_mib, r.peak_rss_mib, r.keyframes, r.segments,
                r.lost_frames, r.mapper_runs);
    std::fflush(stdout);
  });
  return 0;
}
