// `mcvo bench stereo`: the keyframe's static-stereo depth initialisation (plane sweep against the
// rig partner) on real frames, the candidates selected as VoSystem::make_keyframe selects them.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <fstream>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "core/build_info.hpp"
#include "core/cpu.hpp"
#include "core/error.hpp"
#include "experiments/cli/commands.hpp"
#include "sim/dataset.hpp"
#include "vo/depth_init.hpp"
#include "vo/options.hpp"
#include "vo/pyramid.hpp"
#include "vo/selection.hpp"

namespace mcvo::cli {
namespace {

struct StereoBenchArgs {
  std::vector<std::string> datasets;
  std::string cameras = "0,1,2,3";  // host cameras (those without a partner are skipped)
  int frames = 6;                   // keyframes per dataset
  int every = 3;                    // one keyframe every this many frames (as the VO makes them)
  int repeat = 3;
  int threads = 2;
  std::vector<std::string> sets;    // VO option overrides (--set depth.min_zncc=0.9)
  std::string dump;                 // optional: every candidate's rho, for old/new comparisons
};

double load_average() {
  std::ifstream f("/proc/loadavg");
  double l = -1;
  f >> l;
  return f ? l : -1.0;
}

// CPU time of the whole process (all threads), ms: on a shared machine wall time also measures
// the neighbours, CPU time only our own work.
double process_cpu_ms() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return ts.tv_sec * 1e3 + ts.tv_nsec * 1e-6;
}

double median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

std::vector<int> parse_host_cameras(const std::string& text, int rig_size) {
  std::vector<int> out;
  size_t pos = 0;
  while (pos <= text.size()) {
    const size_t comma = std::min(text.find(',', pos), text.size());
    const std::string item = text.substr(pos, comma - pos);
    pos = comma + 1;
    if (item.empty()) continue;
    const int c = std::atoi(item.c_str());
    if (c >= 0 && c < rig_size) out.push_back(c);
  }
  return out;
}

// One keyframe-camera's work: its pyramid (with gradients, as make_keyframe adds them) and the
// pixels select_candidates picked.
struct StereoJob {
  int frame = 0, camera = 0;
  std::vector<Vec2> pixels;
  std::vector<double> truth;  // ground-truth inverse distance per pixel where the dataset has depth (0: none)
};

struct DatasetJobs {
  Rig rig;
  std::vector<vo::FramePyramids> pyramids;  // one per keyframe
  std::vector<StereoJob> jobs;              // job.frame indexes pyramids
};

DatasetJobs prepare(const std::string& path, const StereoBenchArgs& a, const vo::VoOptions& o) {
  auto reader = DatasetReader::open(path);
  DatasetJobs d;
  d.rig = reader->rig();
  const bool lit = o.photometric.active_illumination || (o.photometric.rig_lamps && !d.rig.illuminators.empty());
  int levels = o.pyramid.levels;
  for (const auto& c : d.rig.cameras)
    levels = std::min(levels, o.pyramid.levels_for(c.camera.width(), c.camera.height(), lit));
  vo::PhotometricModel photometric;
  if (o.photometric.calibration) photometric = vo::PhotometricModel(d.rig, levels);
  const std::vector<int> hosts = parse_host_cameras(a.cameras, d.rig.size());
  for (int k = 0; k < a.frames; ++k) {
    const int index = k * a.every;
    if (index >= reader->num_frames()) break;
    MultiFrame f;
    reader->read_frame(index, &f);
    vo::FramePyramids pyr = vo::build_frame_pyramids(f, d.rig, levels, &photometric, false);
    for (int c : hosts) {
      if (d.rig.cameras[c].stereo_partner < 0) continue;
      vo::add_gradients(&pyr.cams[c]);
      StereoJob job;
      job.frame = static_cast<int>(d.pyramids.size());
      job.camera = c;
      for (const auto& cd : vo::select_candidates(pyr.cams[c], o.selection)) job.pixels.push_back(cd.u);
      const Camera& camera = d.rig.cameras[c].camera;
      job.truth = f.cameras[c].depth_m ? vo::groundtruth_depths(*f.cameras[c].depth_m, camera, job.pixels)
                                       : std::vector<double>(job.pixels.size(), 0.0);
      d.jobs.push_back(std::move(job));
    }
    d.pyramids.push_back(std::move(pyr));
  }
  return d;
}

// Against ground-truth depth, as tests/vo_integration's StereoOnRendered scores it: accepted share
// of the candidates with a true depth, share within 5 % inverse-distance error, outliers (> 25 %).
struct Truth {
  size_t with_truth = 0, accepted = 0, within5 = 0, outliers = 0;
  std::vector<double> errors;
  void add(const std::vector<double>& rho, const std::vector<double>& truth) {
    for (size_t i = 0; i < rho.size(); ++i) {
      if (!(truth[i] > 0)) continue;
      ++with_truth;
      if (!(rho[i] > 0)) continue;
      ++accepted;
      const double e = std::abs(rho[i] - truth[i]) / truth[i];
      within5 += e <= 0.05;
      outliers += e > 0.25;
      errors.push_back(e);
    }
  }
  std::string line() const {
    char buf[256];
    std::snprintf(buf, sizeof buf,
                  "%zu candidates with a true depth, %.1f %% accepted, %.1f %% of them within 5 %%, %.2f %% outliers "
                  "(> 25 %%), median error %.4f",
                  with_truth, 100.0 * accepted / std::max<size_t>(1, with_truth),
                  100.0 * within5 / std::max<size_t>(1, accepted), 100.0 * outliers / std::max<size_t>(1, accepted),
                  median(errors));
    return buf;
  }
};

void bench_dataset(const std::string& path, const StereoBenchArgs& a, const vo::VoOptions& o, std::ofstream* dump) {
  const DatasetJobs d = prepare(path, a, o);
  if (d.jobs.empty()) throw InputError(path, 0, "--cameras", "host cameras with a stereo partner");
  std::vector<double> per_job_ms, per_job_cpu_ms;  // per repeat: mean over the keyframe-cameras
  std::vector<std::vector<double>> rho(d.jobs.size());
  for (int r = 0; r < a.repeat; ++r) {
    const auto t0 = std::chrono::steady_clock::now();
    const double cpu0 = process_cpu_ms();
    for (size_t j = 0; j < d.jobs.size(); ++j)
      rho[j] = vo::partner_stereo_depths(d.pyramids[d.jobs[j].frame], d.rig, d.jobs[j].camera, d.jobs[j].pixels,
                                         o.depth);
    const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    per_job_ms.push_back(ms / d.jobs.size());
    per_job_cpu_ms.push_back((process_cpu_ms() - cpu0) / d.jobs.size());
  }
  size_t candidates = 0, accepted = 0;
  Truth truth;
  for (size_t j = 0; j < d.jobs.size(); ++j) {
    candidates += d.jobs[j].pixels.size();
    for (double v : rho[j]) accepted += v > 0;
    truth.add(rho[j], d.jobs[j].truth);
    if (dump)
      for (size_t i = 0; i < rho[j].size(); ++i)
        *dump << path << ' ' << d.jobs[j].frame << ' ' << d.jobs[j].camera << ' ' << d.jobs[j].pixels[i].x() << ' '
              << d.jobs[j].pixels[i].y() << ' ' << rho[j][i] << ' ' << d.jobs[j].truth[i] << '\n';
  }
  const Camera& cam = d.rig.cameras[d.jobs[0].camera].camera;
  char line[512];
  std::snprintf(line, sizeof line, "| %s | %dx%d | %zu | %.0f | %.1f | %.1f | %.1f | %.1f | %zu (%.1f %%) |",
                path.c_str(), cam.width(), cam.height(), d.jobs.size(), double(candidates) / d.jobs.size(),
                median(per_job_ms), *std::min_element(per_job_ms.begin(), per_job_ms.end()),
                *std::max_element(per_job_ms.begin(), per_job_ms.end()), median(per_job_cpu_ms), accepted,
                100.0 * accepted / std::max<size_t>(1, candidates));
  std::cout << line << std::endl;
  if (truth.with_truth > 0) std::cout << "  " << path << ": " << truth.line() << std::endl;
}

void bench_stereo(const StereoBenchArgs& a) {
  if (a.repeat < 1) throw InputError("mcvo bench stereo", 0, "--repeat", "an integer >= 1");
  if (a.frames < 1 || a.every < 1) throw InputError("mcvo bench stereo", 0, "--frames/--every", "integers >= 1");
  if (a.threads < 1) throw InputError("mcvo bench stereo", 0, "--threads", "an integer >= 1");
  vo::VoOptions o = vo::load_vo_options("", a.sets);
  o.depth.num_threads = a.threads;
  std::unique_ptr<std::ofstream> dump;
  if (!a.dump.empty()) dump = std::make_unique<std::ofstream>(a.dump);
  const BuildInfo& b = build_info();
  std::cout << "mcvo bench stereo: " << a.frames << " keyframes per dataset (every " << a.every
            << " frames), host cameras " << a.cameras << ", " << a.threads << " thread(s), " << a.repeat
            << " repeats\nbinary " << b.source() << " (" << b.build_type << ", baseline ISA " << b.baseline_isa
            << "); cpu " << cpu_model_name() << "; load average " << load_average() << " before\n";
  std::cout << "| dataset | image | keyframe-cameras | candidates per camera | median ms per keyframe-camera | "
               "min | max | median CPU ms (all threads) | accepted |\n|---|---|---:|---:|---:|---:|---:|---:|---:|\n";
  for (const std::string& path : a.datasets) bench_dataset(path, a, o, dump.get());
  std::cout << "load average " << load_average() << " after\n";
}

}  // namespace

void register_stereo_bench(CLI::App& bench) {
  auto a = std::make_shared<StereoBenchArgs>();
  CLI::App* s = bench.add_subcommand(
      "stereo", "Static-stereo depth initialisation (plane sweep) per keyframe-camera on real datasets");
  s->add_option("datasets", a->datasets, "Dataset folders (EuRoC layout or KITTI); required")->required();
  s->add_option("--cameras", a->cameras, "Host cameras, comma separated (default 0,1,2,3)");
  s->add_option("--frames", a->frames, "Keyframes per dataset (default 6)");
  s->add_option("--every", a->every, "Frames between keyframes (default 3)");
  s->add_option("--repeat", a->repeat, "Repeats; the row reports the median (default 3)");
  s->add_option("--threads", a->threads, "Plane-sweep threads (default 2)");
  s->add_option("--set", a->sets, "VO option override, e.g. --set depth.min_zncc=0.9");
  s->add_option("--dump", a->dump, "Write every candidate's inverse distance to this text file");
  s->callback([a] { bench_stereo(*a); });
}

}  // namespace mcvo::cli
