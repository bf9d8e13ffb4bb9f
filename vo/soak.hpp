#pragma once
// Memory over a long VO run on the analytic synthetic world (no renderer, no disk): a stereo rig
// drives circles inside a box at constant speed and yaw rate, the VO (the given options) tracks
// it, and every `every` frames a row reports the resident set and its peak so far. Shared by the
// mcvo_vo_soak tool and `mcvo bench soak`.
#include <functional>
#include <string>
#include <vector>

#include "vo/options.hpp"

namespace mcvo::vo {

struct SoakOptions {
  int frames = 1200;  // 60 s at 20 Hz
  int every = 100;    // a row every this many frames (and at the last)
  int width = 640, height = 480;
  std::string check() const;  // empty if usable, else the field and bound
};

struct SoakRow {
  int frame = 0;
  double t_s = 0;               // driven time
  double rss_mib = 0, peak_rss_mib = 0;  // VmRSS and VmHWM of this process
  int keyframes = 0, segments = 0, lost_frames = 0, mapper_runs = 0;
};

// Runs the drive; on_row (if set) sees each row as it is made. Throws std::invalid_argument on bad
// options.
std::vector<SoakRow> run_soak(const SoakOptions& soak, const VoOptions& vo,
                              const std::function<void(const SoakRow&)>& on_row = {});

// Growth of the resident set over the rows at or after warmup_s (least-squares slope), in MiB per
// minute of driven time (0 with fewer than two such rows).
double rss_growth_mib_per_min(const std::vector<SoakRow>& rows, double warmup_s);

}  // namespace mcvo::vo
