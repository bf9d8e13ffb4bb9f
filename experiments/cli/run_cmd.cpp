// `mcvo run DATASET --out DIR` and `mcvo bench track` (vo module).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <numeric>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/frame_prefetch.hpp"
#include "core/build_info_json.hpp"
#include "core/config.hpp"
#include "core/error.hpp"
#include "core/fs.hpp"
#include "core/trajectory_io.hpp"
#include "experiments/cli/commands.hpp"
#include "experiments/runner/experiments.hpp"
#include "experiments/runner/stats.hpp"
#include "renderer/isa.hpp"
#include "sim/dataset.hpp"
#include "vo/options.hpp"
#include "vo/run_output.hpp"
#include "vo/synthetic.hpp"
#include "vo/soak.hpp"
#include "vo/system.hpp"

namespace mcvo::cli {
namespace {

using Clock = std::chrono::steady_clock;
namespace fs = std::filesystem;

nlohmann::json yaml_to_json(const YAML::Node& n) {
  if (n.IsMap()) {
    nlohmann::json j = nlohmann::json::object();
    for (const auto& kv : n) j[kv.first.as<std::string>()] = yaml_to_json(kv.second);
    return j;
  }
  if (n.IsSequence()) {
    nlohmann::json j = nlohmann::json::array();
    for (const auto& v : n) j.push_back(yaml_to_json(v));
    return j;
  }
  if (n.IsScalar()) {
    const std::string s = n.Scalar();
    if (s == "true") return true;
    if (s == "false") return false;
    try {
      size_t pos = 0;
      const double d = std::stod(s, &pos);
      if (pos == s.size()) {
        if (s.find_first_of(".eE") == std::string::npos) return static_cast<int64_t>(std::llround(d));
        return d;
      }
    } catch (...) {
    }
    return s;
  }
  return nullptr;
}

std::vector<int> parse_cameras(const std::string& text, int rig_size) {
  std::vector<int> out;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    try {
      size_t pos = 0;
      const int v = std::stoi(item, &pos);
      if (pos != item.size() || v < 0 || v >= rig_size) throw std::invalid_argument("range");
      if (std::find(out.begin(), out.end(), v) != out.end()) throw std::invalid_argument("dup");
      out.push_back(v);
    } catch (const std::exception&) {
      throw InputError("--cameras", 0, item,
                       "distinct camera indices in [0, " + std::to_string(rig_size - 1) + "], comma separated");
    }
  }
  if (out.empty()) throw InputError("--cameras", 0, text, "at least one camera index");
  return out;
}

MultiFrame select_cameras(const MultiFrame& f, const std::vector<int>& idx) {
  MultiFrame out;
  out.t_ns = f.t_ns;
  for (int i : idx) out.cameras.push_back(f.cameras[i]);
  return out;
}

struct Stats {
  double mean = 0, p95 = 0, max = 0;
};
Stats stats_of(std::vector<double> v) {
  Stats s;
  if (v.empty()) return s;
  std::sort(v.begin(), v.end());
  s.mean = std::accumulate(v.begin(), v.end(), 0.0) / v.size();
  s.p95 = v[std::min(v.size() - 1, static_cast<size_t>(std::ceil(0.95 * v.size())) - 1)];
  s.max = v.back();
  return s;
}

struct RunArgs {
  std::string dataset, out, config, cameras, overlays;
  std::vector<std::string> sets;
  int overlay_every = 10;
  int max_frames = -1;          // -1: every frame
  bool max_frames_given = false;
  bool quiet = false;
  bool force = false;
  bool print_keys = false;
};

// Frames lost above this fraction earn a warning (stderr and run.json "warnings").
constexpr double kLostWarningFraction = 0.10;

// Refuses, before any work, output paths that would delete or overwrite what this run did not
// make, or its inputs (docs/experiments.md, "Outputs and --force").
void check_run_outputs(const RunArgs& a) {
  OutputRules rules;
  rules.command = "run";
  rules.inputs = {a.dataset, a.config};
  rules.force = a.force;
  rules.flag = "--out";
  check_output_dir(a.out, rules);
  if (!a.overlays.empty()) {
    rules.flag = "--overlays";
    check_output_dir(a.overlays, rules);
    check_distinct_outputs({{"--out", a.out}, {"--overlays", a.overlays}});
  }
}

// The most frequent failure reason among the lost frames ("" when none was given).
std::string main_failure(const std::vector<vo::FrameStatus>& statuses) {
  std::vector<std::pair<std::string, int>> counts;
  for (const auto& s : statuses) {
    if (s.quality != vo::Quality::kLost || s.failure.empty()) continue;
    auto it = std::find_if(counts.begin(), counts.end(), [&](const auto& c) { return c.first == s.failure; });
    if (it == counts.end()) counts.emplace_back(s.failure, 1);
    else ++it->second;
  }
  if (counts.empty()) return "";
  return std::max_element(counts.begin(), counts.end(), [](const auto& x, const auto& y) { return x.second < y.second; })
      ->first;
}

void run_vo(const RunArgs& a) {
  if (a.max_frames_given && a.max_frames < 1)
    throw InputError("--max-frames", 0, "--max-frames", "an integer >= 1, got " + std::to_string(a.max_frames));
  if (a.overlay_every < 1) throw InputError("--overlay-every", 0, std::to_string(a.overlay_every), "an integer >= 1");
  check_run_outputs(a);
  const vo::VoOptions options = vo::load_vo_options(a.config, a.sets);
  auto reader = DatasetReader::open(a.dataset);
  Rig rig = reader->rig();
  std::vector<int> cams(rig.size());
  std::iota(cams.begin(), cams.end(), 0);
  if (!a.cameras.empty()) {
    cams = parse_cameras(a.cameras, rig.size());
    rig = rig.subset(cams);
  }
  vo::VoSystem system(rig, options);
  StagedDirectory out(a.out, "run");
  std::unique_ptr<StagedDirectory> overlays;
  if (!a.overlays.empty()) overlays = std::make_unique<StagedDirectory>(a.overlays, "run");

  const auto t0 = Clock::now();
  MultiFrame frame;
  int n = 0;
  int64_t t_first = 0, t_last = 0;
  PrefetchingSource frames(*reader);  // decodes frame n + 1 while the VO works on frame n
  while ((a.max_frames < 0 || n < a.max_frames) && frames.next(&frame)) {
    if (!a.cameras.empty()) frame = select_cameras(frame, cams);
    const vo::FrameStatus st = system.process(frame);
    if (n == 0) t_first = frame.t_ns;
    t_last = frame.t_ns;
    if (overlays && n % a.overlay_every == 0) {
      const auto pngs = vo::overlay_pngs(system, frame);
      for (size_t c = 0; c < pngs.size(); ++c) {
        char name[64];
        std::snprintf(name, sizeof name, "%06d_cam%d.png", n, cams[c]);
        write_file_atomic(overlays->path() / name, std::string(pngs[c].begin(), pngs[c].end()));
      }
    }
    if (!a.quiet && (n % 20 == 0 || st.quality == vo::Quality::kLost))
      std::cerr << "frame " << n << " " << vo::to_string(st.quality) << " " << vo::to_string(st.stage)
                << " inliers " << st.inliers << " rmse " << st.photometric_rmse << " kf " << st.keyframe_id
                << " track " << st.track_ms << " ms" << (st.failure.empty() ? "" : " (" + st.failure + ")") << "\n";
    ++n;
  }
  system.finish();
  const double wall = std::chrono::duration<double>(Clock::now() - t0).count();
  const auto& sts = system.statuses();

  write_tum((out.path() / "trajectory.tum").string(), system.trajectory());
  if (system.num_segments() > 1)
    for (int s = 0; s < system.num_segments(); ++s)
      write_tum((out.path() / ("trajectory_segment" + std::to_string(s) + ".tum")).string(),
                system.segment_trajectory(s));
  write_file_atomic(out.path() / "frames.csv", vo::frames_csv(sts, rig.size()));
  // The dataset's own convention, so its community's tools score the run unchanged: KITTI's
  // poses.txt of the left camera (the dataset's camera 0, whatever --cameras chose), one line per
  // frame. (EuRoC's convention is the body frame: trajectory.tum already is.)
  if (reader->format() == "kitti")
    write_kitti((out.path() / "poses.txt").string(),
                vo::camera_trajectory_every_frame(sts, reader->rig().cameras[0].T_body_cam));

  std::vector<double> track_ms, frame_ms;
  int good = 0, bad = 0, lost = 0, kfs = 0;
  for (const auto& s : sts) {
    track_ms.push_back(s.track_ms);
    frame_ms.push_back(s.frame_ms);
    good += s.quality == vo::Quality::kGood;
    bad += s.quality == vo::Quality::kBad;
    lost += s.quality == vo::Quality::kLost;
    kfs += s.is_keyframe;
  }
  const double rate = rig.rate_hz > 0 ? rig.rate_hz : 20.0;
  const double duration = n > 1 ? ns_to_s(t_last - t_first) + 1.0 / rate : n / rate;
  nlohmann::json j;
  j["dataset"] = fs::absolute(a.dataset).string();
  j["cameras"] = cams;
  // The options the system ran with (it turns active illumination on when the rig lists lamps).
  j["options"] = yaml_to_json(vo::vo_options_to_yaml(system.options()));
  j["config"] = a.config;
  j["overrides"] = a.sets;
  j["counts"] = {{"frames", n},        {"good", good},
                 {"bad", bad},         {"lost", lost},
                 {"keyframes", kfs},   {"resets", system.num_resets()},
                 {"segments", system.num_segments()}};
  const Stats ts = stats_of(track_ms), fsx = stats_of(frame_ms);
  j["timings_ms"] = {{"track_mean", ts.mean}, {"track_p95", ts.p95}, {"track_max", ts.max},
                     {"frame_mean", fsx.mean}, {"frame_p95", fsx.p95}, {"frame_max", fsx.max},
                     {"mapper_total", system.mapper_total_ms()}, {"mapper_runs", system.mapper_runs()}};
  j["mapper_optimizer"] = system.mapper_optimizer_available();
  j["input_duration_s"] = duration;
  j["wall_s"] = wall;
  j["realtime_factor"] = wall > 0 ? duration / wall : 0.0;
  j["peak_rss_mib"] = vo::peak_rss_mib();
  j["binary"] = build_info_json();  // the binary that ran (core/build_info.hpp)
  j["simd"] = {{"vo_compiled_isa", build_info().baseline_isa},
               {"cpu_best_isa", renderer::cpu_best_isa()},
               {"cpu", cpu_model_name()}};
  // A rendered dataset says which SIMD paths made its images (docs/dataset.md, render.json).
  if (std::ifstream rf(fs::path(a.dataset) / "render.json"); rf) {
    const nlohmann::json render_info = nlohmann::json::parse(rf, nullptr, /*allow_exceptions=*/false);
    if (!render_info.is_discarded()) j["simd"]["dataset_render"] = render_info;
  }
  const int tracked = good + bad;
  std::vector<std::string> warnings;
  std::string no_pose_reason;
  if (tracked == 0) {
    const std::string why = main_failure(sts);
    no_pose_reason = n == 0 ? "the dataset has no frames"
                            : "every one of the " + std::to_string(n) + " frames was lost" +
                                  (why.empty() ? std::string() : " (mostly: " + why + ")");
    warnings.push_back("no pose estimated: " + no_pose_reason);
  } else if (lost > kLostWarningFraction * n) {
    char pct[32];
    std::snprintf(pct, sizeof pct, "%.0f", 100.0 * lost / n);
    const std::string why = main_failure(sts);
    warnings.push_back(std::to_string(lost) + " of " + std::to_string(n) + " frames (" + pct + " %) lost" +
                       (why.empty() ? std::string() : " (mostly: " + why + ")"));
  }
  j["warnings"] = warnings;
  j["trajectory_note"] =
      "trajectory.tum holds T_world_body of every tracked (good or bad) frame; lost frames are omitted. "
      "After a reset a new segment starts (frames.csv column segment; trajectory_segment<k>.tum) whose "
      "poses are not continuous with the previous segment.";
  if (reader->format() == "kitti")
    j["poses_txt_note"] =
        "poses.txt (KITTI odometry format) holds the left camera's pose in the first tracked frame's left-camera "
        "frame, one line per input frame; a lost frame repeats the last pose (the devkit needs every frame).";
  write_file_atomic(out.path() / "run.json", j.dump(2) + "\n");
  out.commit();
  if (overlays) overlays->commit();
  std::cout << "mcvo run: " << n << " frames (" << good << " good, " << bad << " bad, " << lost << " lost), "
            << kfs << " keyframes, " << system.num_resets() << " resets; track " << ts.mean << " ms mean, "
            << ts.p95 << " ms p95; realtime factor " << (wall > 0 ? duration / wall : 0.0) << " -> " << a.out
            << "\n";
  for (const auto& w : warnings)
    if (tracked > 0) std::cerr << "mcvo run: warning: " << w << "\n";
  if (tracked == 0) {
    std::cerr << "mcvo run: no pose estimated: " << no_pose_reason << " (exit " << kExitNoPose << ")\n";
    throw ExitCode{kExitNoPose};
  }
}

struct BenchArgs {
  std::string dataset;
  std::string out;  // also write the report here (Markdown)
  bool force = false;
  std::vector<std::string> sets;
  int frames = 30;
  std::string counts = "1,2,4,8";
  int repeat = 3;
};

// The 1-minute load average (/proc/loadavg), -1 if unreadable.
double load_average() {
  std::ifstream f("/proc/loadavg");
  double l = -1;
  f >> l;
  return f ? l : -1.0;
}

void bench_track(const BenchArgs& a) {
  if (!a.out.empty()) {
    OutputRules rules;
    rules.command = "bench track";
    rules.inputs = {a.dataset};
    rules.force = a.force;
    rules.flag = "--out";
    check_output_file(a.out, rules);
  }
  std::ostringstream os;  // the report: printed, and written to --out
  vo::VoOptions options = vo::load_vo_options("", a.sets);
  // The tracker alone: the window optimizer is timed by `mcvo run` (run.json mapper_total).
  options.mapper.enabled = false;
  std::vector<MultiFrame> frames;
  Rig rig;
  std::string source;
  if (!a.dataset.empty()) {
    auto reader = DatasetReader::open(a.dataset);
    rig = reader->rig();
    MultiFrame f;
    while (static_cast<int>(frames.size()) < a.frames && reader->next(&f)) frames.push_back(f);
    source = a.dataset;
  } else {
    RigOptions ro;
    ro.preset = "surround-4x2";
    rig = make_rig(ro);
    vo::SyntheticStream stream(rig, vo::make_box_scene(1), a.frames, 10.0, 5.0);
    MultiFrame f;
    while (stream.next(&f)) frames.push_back(f);
    source = "synthetic box scene (vo/synthetic), surround-4x2 640x480, 10 m/s";
  }
  // Depths from the frames when they carry them: a single camera has no stereo partner, and the
  // benchmark times the alignment, not the depth initialisation.
  bool have_depth = !frames.empty();
  for (const auto& c : frames.empty() ? std::vector<CameraImage>{} : frames[0].cameras)
    have_depth = have_depth && c.depth_m.has_value();
  if (have_depth) options.depth.source = "groundtruth";
  std::vector<int> counts;
  {
    std::stringstream ss(a.counts);
    std::string item;
    while (std::getline(ss, item, ',')) counts.push_back(std::stoi(item));
  }
  if (a.repeat < 1) throw InputError("", 0, "--repeat", "an integer >= 1, got " + std::to_string(a.repeat));
  const BuildInfo& b = build_info();
  os << "mcvo bench track: " << frames.size() << " frames from " << source << "; keyframe depths from "
            << options.depth.source << "; " << a.repeat << " runs per row\n"
            << "binary " << b.source() << "; cpu " << cpu_model_name() << ", VO compiled for " << b.baseline_isa << " (CPU best "
            << renderer::cpu_best_isa() << "); load average " << load_average() << " before\n";
  os << "| cameras | track median (ms) | track p95 (ms) | per camera (ms) | per camera CPU (ms) | "
               "hypotheses / frame | lost |\n"
            << "|---:|---:|---:|---:|---:|---:|---:|\n";
  std::vector<std::string> evaluation_lines;
  for (int n : counts) {
    if (n > rig.size()) {
      os << "| " << n << " | (rig has " << rig.size() << " cameras) | | | | | |\n";
      continue;
    }
    std::vector<int> idx(n);
    std::iota(idx.begin(), idx.end(), 0);
    const Rig sub = rig.subset(idx);
    // Each run: the mean over its tracked frames; the row: the median of the runs' means (wall and
    // thread CPU time), the p95 over the frames of all runs.
    std::vector<double> run_wall, run_cpu, all_ms;
    int lost = 0, hyps = 0, tracked = 0, evals_frames = 0;
    std::vector<long> evals;
    for (int r = 0; r < a.repeat; ++r) {
      vo::VoSystem system(sub, options);
      std::vector<double> ms, cpu;
      lost = 0;
      for (const auto& f : frames) {
        const vo::FrameStatus st = system.process(select_cameras(f, idx));
        if (st.stage == vo::Stage::kTracking && st.quality != vo::Quality::kLost) {
          ms.push_back(st.track_ms);
          cpu.push_back(st.track_cpu_ms);
          hyps += st.hypotheses_tried;
          ++tracked;
        }
        lost += st.quality == vo::Quality::kLost;
      }
      if (r == 0 && !ms.empty()) {
        evals = system.tracker_evaluations();
        evals_frames = static_cast<int>(ms.size());
      }
      run_wall.push_back(stats_of(ms).mean);
      run_cpu.push_back(stats_of(cpu).mean);
      all_ms.insert(all_ms.end(), ms.begin(), ms.end());
    }
    char line[240];
    if (tracked == 0) {
      // No tracked frame: there is no tracking time to report (a mean over nothing would read 0).
      std::snprintf(line, sizeof line, "| %d | lost | lost | lost | lost | | %d |", n, lost);
    } else {
      const double wall = runner::median(run_wall), cpu = runner::median(run_cpu);
      std::snprintf(line, sizeof line, "| %d | %.2f | %.2f | %.2f | %.2f | %.2f | %d |", n, wall,
                    stats_of(all_ms).p95, wall / n, cpu / n, static_cast<double>(hyps) / tracked, lost);
    }
    os << line << "\n";
    std::string per_level;
    for (size_t l = 0; l < evals.size(); ++l) {
      char e[48];
      std::snprintf(e, sizeof e, "%s%zu: %.1f", l ? ", " : "", l, evals_frames ? double(evals[l]) / evals_frames : 0.0);
      per_level += e;
    }
    if (!per_level.empty()) evaluation_lines.push_back("  " + std::to_string(n) + " cameras: " + per_level);
  }
  if (!evaluation_lines.empty()) {
    os << "energy evaluations per tracked frame by pyramid level (first run):\n";
    for (const auto& l : evaluation_lines) os << l << "\n";
  }
  os << "(track time = pyramids + alignment incl. hypotheses, without keyframe creation; "
               "CPU = the thread's CPU clock; lost = frames lost in the last run. Target <= 3 ms per camera.)\n"
            << "load average " << load_average() << " after\n";
  std::cout << os.str();
  if (!a.out.empty()) {
    std::string command = "mcvo bench track";
    if (!a.dataset.empty()) command += " --dataset " + a.dataset;
    command += " --frames " + std::to_string(a.frames) + " --counts " + a.counts + " --repeat " + std::to_string(a.repeat);
    for (const auto& s : a.sets) command += " --set " + s;
    write_file_atomic(a.out, "# Tracker benchmark: time per multi-frame by camera count\n\nWritten by `" + command +
                                 " --out " + a.out + "` on " + runner::utc_now() + ".\n\n```\n" + os.str() + "```\n");
  }
}
struct SoakArgs {
  double seconds = 60;
  int width = 640, height = 480, every = 100;
  std::vector<std::string> sets;
};

// Memory over a long run (vo/soak.hpp): the resident set every `every` frames and its growth after
// the first 10 s, when the window and the pools have filled.
void bench_soak(const SoakArgs& a) {
  if (!(a.seconds >= 1 && a.seconds <= 3600))
    throw InputError("mcvo bench soak", 0, "--seconds", "a driven time in [1, 3600] s");
  vo::SoakOptions so;
  so.frames = static_cast<int>(std::lround(a.seconds * 20.0));  // the synthetic rig runs at 20 Hz
  so.every = a.every;
  so.width = a.width;
  so.height = a.height;
  if (const std::string e = so.check(); !e.empty()) throw InputError("mcvo bench soak", 0, "--width/--height/--every", e);
  const vo::VoOptions options = vo::load_vo_options("", a.sets);
  const BuildInfo& b = build_info();
  std::cout << "mcvo bench soak: stereo rig " << a.width << "x" << a.height << ", 20 Hz, " << so.frames
            << " frames in circles of the synthetic box; binary " << b.source() << "; cpu " << cpu_model_name()
            << "; load average " << load_average() << " before\n"
            << "| frame | driven (s) | RSS (MiB) | peak RSS (MiB) | keyframes | segments | lost frames | mapper runs |\n"
            << "|---:|---:|---:|---:|---:|---:|---:|---:|\n";
  const auto rows = vo::run_soak(so, options, [](const vo::SoakRow& r) {
    char line[200];
    std::snprintf(line, sizeof line, "| %d | %.1f | %.1f | %.1f | %d | %d | %d | %d |", r.frame, r.t_s, r.rss_mib,
                  r.peak_rss_mib, r.keyframes, r.segments, r.lost_frames, r.mapper_runs);
    std::cout << line << std::endl;
  });
  constexpr double kWarmupS = 10.0;
  std::cout << "RSS growth after the first " << kWarmupS << " s: " << vo::rss_growth_mib_per_min(rows, kWarmupS)
            << " MiB per minute of driving; peak " << rows.back().peak_rss_mib << " MiB; load average "
            << load_average() << " after\n";
}

}  // namespace

void register_run_commands(CLI::App& app, CLI::App& bench) {
  auto args = std::make_shared<RunArgs>();
  CLI::App* run = app.add_subcommand("run", "Run the multi-camera VO on a dataset (EuRoC layout or KITTI)");
  run->add_option("dataset", args->dataset, "Dataset folder (mcvo render output, EuRoC or KITTI); required");
  run->add_option("--out", args->out,
                  "Output folder: trajectory.tum, frames.csv, run.json, poses.txt for a KITTI dataset (a new path; "
                  "see --force); required");
  run->add_flag("--print-keys", args->print_keys, "Print every vo.yaml key as a Markdown table and exit");
  run->add_flag("--force", args->force, "Replace an earlier `mcvo run` output at --out / --overlays");
  run->add_option("--config", args->config, "vo.yaml with option overrides (experiments/configs/vo.yaml)");
  run->add_option("--cameras", args->cameras, "Subset of the rig, e.g. 0,1 (default: all)");
  run->add_option("--set", args->sets, "Override an option, e.g. --set tracker.min_inliers=80");
  run->add_option("--overlays", args->overlays, "Folder for PNG overlays of the active points");
  run->add_option("--overlay-every", args->overlay_every, "Write overlays every K-th frame (default 10)");
  CLI::Option* max_frames = run->add_option("--max-frames", args->max_frames, "Stop after this many frames (>= 1)");
  run->add_flag("--quiet", args->quiet, "No per-frame progress on stderr");
  run->footer(
      "Exit codes: 0 run written; 2 bad input or output path (nothing written); 3 run written but no pose "
      "estimated (every frame lost: the reason is printed and in run.json \"warnings\"); 1 internal error; "
      "130 / 143 interrupted by SIGINT / SIGTERM (partial output removed). More than 10 % of frames lost: "
      "a warning on stderr and in run.json \"warnings\".");
  run->callback([args, max_frames] {
    if (args->print_keys) {
      std::cout << markdown_key_table(vo::vo_key_docs());
      return;
    }
    if (args->dataset.empty()) throw InputError("mcvo run", 0, "dataset", "a dataset folder (mcvo run DATASET --out DIR)");
    if (args->out.empty()) throw InputError("mcvo run", 0, "--out", "an output folder (mcvo run DATASET --out DIR)");
    args->max_frames_given = max_frames->count() > 0;
    run_vo(*args);
  });

  auto bargs = std::make_shared<BenchArgs>();
  CLI::App* bt = bench.add_subcommand(
      "track", "Tracker time per multi-frame for 1, 2, 4, 8 cameras. Without --dataset: synthetic frames; "
               "for rendered day frames make a dataset with `mcvo render SCENARIO --out DIR` "
               "(8 cameras: --set rig.preset=surround-4x2) and pass --dataset DIR");
  bt->add_option("--dataset", bargs->dataset, "Rendered dataset (needs >= 8 cameras for the 8-camera row)");
  bt->add_option("--out", bargs->out, "Also write the report to this Markdown file (e.g. results/bench/track.md)");
  bt->add_flag("--force", bargs->force, "Replace an earlier `mcvo bench track` report at --out");
  bt->add_option("--frames", bargs->frames, "Frames per camera count (default 30)");
  bt->add_option("--counts", bargs->counts, "Camera counts (default 1,2,4,8)");
  bt->add_option("--repeat", bargs->repeat, "Runs per camera count; the row reports their median (default 3)");
  bt->add_option("--set", bargs->sets, "Override a VO option");
  bt->callback([bargs] { bench_track(*bargs); });

  auto sargs = std::make_shared<SoakArgs>();
  CLI::App* bs = bench.add_subcommand(
      "soak", "Memory over a long VO run on the synthetic world (no renderer, no disk): RSS every K frames and its "
              "growth after the first 10 s");
  bs->add_option("--seconds", sargs->seconds, "Driven time (default 60)");
  bs->add_option("--width", sargs->width, "Image width (default 640)");
  bs->add_option("--height", sargs->height, "Image height (default 480)");
  bs->add_option("--every", sargs->every, "A row every K frames (default 100)");
  bs->add_option("--set", sargs->sets, "Override a VO option");
  bs->callback([sargs] { bench_soak(*sargs); });
  register_window_bench(bench);
}

}  // namespace mcvo::cli
