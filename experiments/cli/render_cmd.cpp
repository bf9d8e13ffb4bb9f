// `mcvo render SCENARIO --out DIR` and `mcvo bench render` (renderer module).
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <memory>
#include <sstream>
#include <thread>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/build_info_json.hpp"
#include "core/config.hpp"
#include "core/error.hpp"
#include "core/fs.hpp"
#include "experiments/cli/commands.hpp"
#include "renderer/stream.hpp"
#include "sim/dataset.hpp"
#include "sim/ground_truth.hpp"
#include "sim/scenario.hpp"

namespace mcvo::cli {
namespace {

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

struct RenderArgs {
  std::string scenario;
  std::string out;
  std::vector<std::string> sets;
  int threads = -1;  // -1: render.threads of the scenario
  bool print_keys = false;
  bool force = false;
};

// --threads given by the user must be >= 0 (-1 is only the "not given" default).
void check_threads(const CLI::Option* opt, int threads) {
  if (opt->count() > 0 && threads < 0)
    throw InputError("--threads", 0, "--threads", "an integer >= 0 (0 = all cores), got " + std::to_string(threads));
}

struct BenchArgs {
  std::string scenario;
  std::vector<std::string> sets;
  int frames = 6;
  int threads = -1;
  int repeats = 3;         // full/bare measurements in this run (medians reported)
  bool core_only = false;  // only the full/bare comparison (quick, for profiling)
  std::string out;  // optional markdown report
  bool force = false;
};

// Progress on a terminal: a bar rewritten in place; otherwise plain lines every ~10 %.
class Progress {
 public:
  Progress(int total, int images_per_frame)
      : total_(total), per_(images_per_frame), tty_(isatty(STDERR_FILENO)), t0_(Clock::now()) {}
  void update(int done) {
    const double el = seconds_since(t0_);
    const double ips = el > 0 ? done * per_ / el : 0.0;
    const double left = done > 0 ? el * (total_ - done) / done : 0.0;
    char line[200];
    if (tty_) {
      const int width = 30, fill = total_ ? width * done / total_ : width;
      std::snprintf(line, sizeof line, "\r[%-*s] %d/%d frames  %.1f images/s  %.0f s left ", width,
                    std::string(fill, '#').c_str(), done, total_, ips, left);
      std::cerr << line << (done == total_ ? "\n" : "") << std::flush;
    } else if (done == total_ || done * 10 / std::max(total_, 1) != last_decile_) {
      last_decile_ = done * 10 / std::max(total_, 1);
      std::snprintf(line, sizeof line, "render: %d/%d frames, %.1f images/s, %.0f s left", done, total_, ips, left);
      std::cerr << line << "\n";
    }
  }

 private:
  int total_, per_;
  bool tty_;
  Clock::time_point t0_;
  int last_decile_ = 0;
};

void run_render(const RenderArgs& a) {
  if (a.print_keys) {
    std::cout << markdown_key_table(renderer::render_key_docs());
    return;
  }
  if (a.out.empty()) throw InputError("--out", 0, "--out", "an output directory");
  // Before the scene is built or a frame rendered: the output path must be new or an earlier
  // `mcvo render` output (with --force), never the folder holding the scenario.
  OutputRules rules;
  rules.flag = "--out";
  rules.command = "render";
  rules.inputs = {a.scenario};
  rules.force = a.force;
  check_output_dir(a.out, rules);
  const Scenario sc = load_scenario(a.scenario, a.sets);
  renderer::StreamOptions so;
  so.threads = a.threads;
  // Everything is validated (keys, files, cameras inside walls) before the first frame.
  renderer::RenderedStream stream(sc, so);
  DatasetWriter writer(a.out, stream.rig(), sc.resolved_yaml);  // with the photometric calibration
  std::cerr << "render: " << stream.num_frames() << " frames x " << sc.rig.size() << " cameras, lighting "
            << sc.lighting << ", " << stream.renderer().num_triangles() << " triangles, "
            << stream.renderer().num_lamps() << " lamps, scene built in " << stream.renderer().build_seconds()
            << " s\n";
  Progress progress(stream.num_frames(), sc.rig.size());
  MultiFrame frame;
  int done = 0;
  while (stream.next(&frame)) {
    writer.write_frame(frame);
    progress.update(++done);
  }
  // Which SIMD paths made the images (renderer bytes differ between Embree ISAs in the last bits).
  const renderer::IsaChoice& isa = stream.renderer().isa();
  const nlohmann::json render_info = {{"embree_isa", isa.embree},
                                      {"embree_isa_source", isa.embree_source},
                                      {"shading_isa", isa.shading},
                                      {"shading_isa_source", isa.shading_source},
                                      {"cpu_best_isa", renderer::cpu_best_isa()},
                                      {"cpu", cpu_model_name()},
                                      {"binary", build_info_json()}};
  write_file_atomic(writer.staging_path() / "render.json", render_info.dump(2) + "\n");
  const Trajectory mocap = simulate_mocap(stream.trajectory(), sc.mocap, sc.duration_ns(), sc.seed);
  mark_output(writer.staging_path(), "render");
  writer.finish(stream.ground_truth(), stream.velocities_world(), mocap);
  std::cerr << "render: wrote " << writer.final_path().string() << "\n";
}

long peak_rss_kb() {
  std::ifstream f("/proc/self/status");
  for (std::string line; std::getline(f, line);)
    if (line.rfind("VmHWM:", 0) == 0) return std::stol(line.substr(6));
  return -1;
}

struct Timing {
  double seconds = 0;
  int images = 0;
  uint64_t rays = 0;
  double images_per_s() const { return images / seconds; }
  double rays_per_s() const { return rays / seconds; }
};

// Renders `frames` multi-frames of the stream's trajectory (radiance + sensor, as in next()).
Timing time_pipeline(const Scenario& sc, int frames, int threads, const std::vector<int64_t>& times,
                     const std::vector<std::string>& extra_sets, double* build_s = nullptr) {
  std::vector<std::string> sets = extra_sets;
  Scenario s2 = sc;
  if (!sets.empty()) {
    YAML::Node sections = YAML::Clone(sc.renderer_sections);
    apply_overrides(sections, sets);
    // reset(), not operator=: YAML::Node assignment writes through to the node shared with sc
    // (the copy is shallow), which leaked render.spp=4 into the motion-blur run.
    s2.renderer_sections.reset(sections);
  }
  renderer::StreamOptions so;
  so.threads = threads;
  so.depth = false;
  renderer::RenderedStream stream(s2, so);
  if (build_s) *build_s = stream.renderer().build_seconds();
  MultiFrame f;
  stream.next(&f);  // warm-up (and auto-exposure metering)
  const renderer::RayStats before = stream.ray_stats();
  const auto t0 = Clock::now();
  int n = 0;
  while (n < frames && stream.next(&f)) ++n;
  Timing t;
  t.seconds = seconds_since(t0);
  t.images = n * sc.rig.size();
  t.rays = stream.ray_stats().total() - before.total();
  (void)times;
  return t;
}

void run_bench(const BenchArgs& a) {
  if (!a.out.empty()) {
    OutputRules rules;
    rules.flag = "--out";
    rules.command = "bench render";
    rules.inputs = {a.scenario};
    rules.force = a.force;
    check_output_file(a.out, rules);
  }
  std::vector<std::string> sets = {"rig.width=640", "rig.height=480", "lighting=day", "duration_s=60"};
  sets.insert(sets.end(), a.sets.begin(), a.sets.end());
  const Scenario sc = load_scenario(a.scenario, sets);
  const int frames = std::max(1, a.frames);
  std::ostringstream rep;
  char buf[400];

  // Full pipeline, 1 spp with shadows.
  double build_s = 0;
  renderer::StreamOptions so;
  so.threads = a.threads;
  so.depth = false;
  renderer::RenderedStream stream(sc, so);
  build_s = stream.renderer().build_seconds();
  MultiFrame f;
  stream.next(&f);
  // Full pipeline then bare traversal of the same primary + sun shadow rays (same poses), repeated
  // on successive frames: the medians are robust to the load of a shared machine.
  const auto& times = stream.frame_times_ns();
  const int repeats = std::max(1, a.repeats);
  std::vector<double> full_ips, full_rps_v, bare_rps_v, bare_ips, ratios;
  int images = 0;
  for (int r = 0; r < repeats; ++r) {
    const int first = stream.frames_done();
    const renderer::RayStats before = stream.ray_stats();
    auto t0 = Clock::now();
    int n = 0;
    while (n < frames && stream.next(&f)) ++n;
    const double full_s = seconds_since(t0);
    const uint64_t full_rays = stream.ray_stats().total() - before.total();
    images = n * sc.rig.size();
    uint64_t bare_rays = 0;
    t0 = Clock::now();
    for (int k = first; k < first + n; ++k)
      for (int c = 0; c < sc.rig.size(); ++c)
        bare_rays += stream.renderer().trace_only(c, stream.trajectory().T_world_body(times[k]));
    const double bare_s = seconds_since(t0);
    full_ips.push_back(images / full_s);
    bare_ips.push_back(images / bare_s);
    full_rps_v.push_back(full_rays / full_s);
    bare_rps_v.push_back(bare_rays / bare_s);
    ratios.push_back((full_rays / full_s) / (bare_rays / bare_s));
  }
  auto median = [](std::vector<double> v) {
    std::sort(v.begin(), v.end());
    const size_t m = v.size() / 2;
    return v.size() % 2 ? v[m] : 0.5 * (v[m - 1] + v[m]);
  };
  const double full_ips_med = median(full_ips), full_rps = median(full_rps_v), bare_rps = median(bare_rps_v);
  const double ratio_med = median(ratios), bare_ips_med = median(bare_ips);
  const double full_s = images / full_ips_med, bare_s = images / bare_ips_med;
  (void)bare_s;
  if (a.core_only) {
    std::snprintf(buf, sizeof buf, "full images/s %.1f  bare images/s %.1f  ratio %.3f  (medians of %d; ratios", full_ips_med,
                  bare_ips_med, ratio_med, repeats);
    rep << buf;
    for (double r : ratios) {
      std::snprintf(buf, sizeof buf, " %.3f", r);
      rep << buf;
    }
    rep << ")\n";
    std::cout << rep.str();
    return;
  }

  const Timing spp4 = time_pipeline(sc, std::max(1, frames / 2), a.threads, times, {"render.spp=4"});
  const Timing blur = time_pipeline(sc, std::max(1, frames / 2), a.threads, times, {"render.motion_blur=true"});
  const Timing nir = time_pipeline(Scenario(load_scenario(a.scenario, [&] {
                                     auto s = sets;
                                     s.push_back("lighting=nir");
                                     return s;
                                   }())),
                                   std::max(1, frames / 2), a.threads, times, {});
  const Timing unlit = time_pipeline(Scenario(load_scenario(a.scenario, [&] {
                                       auto s = sets;
                                       s.push_back("lighting=unlit");
                                       return s;
                                     }())),
                                     std::max(1, frames / 2), a.threads, times, {});
  const long rss_before_10 = peak_rss_kb();
  auto sets10 = sets;
  sets10.push_back("rig.preset=ring-10");
  const Timing ten = time_pipeline(load_scenario(a.scenario, sets10), 1, a.threads, times, {});
  const long rss_10 = peak_rss_kb();

  const unsigned hw = std::thread::hardware_concurrency();
  rep << "# Renderer benchmark\n\n";
  std::snprintf(buf, sizeof buf, "%s, %d cameras at %dx%d, lighting day, 1 spp, sun shadows, %d threads (%u cores)\n\n",
                sc.file.c_str(), sc.rig.size(), sc.rig.cameras[0].camera.width(), sc.rig.cameras[0].camera.height(),
                a.threads > 0 ? a.threads : static_cast<int>(hw), hw);
  rep << buf;
  rep << "Binary " << build_info().id() << " (`mcvo --version`). CPU " << cpu_model_name() << "; "
      << stream.renderer().isa().summary() << "\n\n";
  rep << "| figure | value |\n|---|---|\n";
  auto row = [&](const char* name, const char* fmt, double v) {
    char val[100];
    std::snprintf(val, sizeof val, fmt, v);
    rep << "| " << name << " | " << val << " |\n";
  };
  row("scene triangles", "%.0f", static_cast<double>(stream.renderer().num_triangles()));
  row("scene build (s)", "%.3f", build_s);
  row("full pipeline images/s (render + sensor)", "%.1f", full_ips_med);
  row("full pipeline rays/s (primary + shadow)", "%.3g", full_rps);
  row("bare Embree traversal rays/s (same rays)", "%.3g", bare_rps);
  row("ratio full / bare (median of per-repeat ratios)", "%.2f", ratio_med);
  row("bare traversal images/s", "%.1f", bare_ips_med);
  row("4 spp images/s", "%.1f", spp4.images_per_s());
  row("4 spp cost vs 1 spp", "%.2fx", (images / full_s) / spp4.images_per_s());
  row("motion blur (8 poses) images/s", "%.1f", blur.images_per_s());
  row("motion blur cost vs none", "%.2fx", (images / full_s) / blur.images_per_s());
  row("nir lighting images/s", "%.1f", nir.images_per_s());
  row("unlit lighting images/s", "%.1f", unlit.images_per_s());
  row("10-camera rig (ring-10) images/s", "%.1f", ten.images_per_s());
  row("peak RSS before the 10-camera rig (MB)", "%.0f", rss_before_10 / 1024.0);
  row("peak RSS with the 10-camera rig (MB)", "%.0f", rss_10 / 1024.0);
  std::cout << rep.str();
  if (!a.out.empty()) write_file_atomic(a.out, rep.str());
}

}  // namespace

void register_render_commands(CLI::App& app, CLI::App& bench) {
  auto ra = std::make_shared<RenderArgs>();
  CLI::App* r = app.add_subcommand("render", "Render a scenario into a dataset (EuRoC layout, N cameras)");
  r->add_option("scenario", ra->scenario, "scenario YAML file (\"\" for the built-in defaults)");
  r->add_option("--out", ra->out, "output dataset directory (written atomically; a new path, see --force)");
  r->add_flag("--force", ra->force, "replace an earlier `mcvo render` dataset at --out");
  r->add_option("--set", ra->sets, "override a key: --set render.spp=4 (repeatable)");
  CLI::Option* threads = r->add_option("--threads", ra->threads, "render threads (0 = all cores; images do not depend on it)");
  r->add_flag("--print-keys", ra->print_keys, "print the renderer's keys as a Markdown table and exit");
  r->callback([ra, threads] {
    check_threads(threads, ra->threads);
    run_render(*ra);
  });

  auto ba = std::make_shared<BenchArgs>();
  CLI::App* b = bench.add_subcommand("render", "Renderer throughput: pipeline vs bare Embree traversal, spp, blur, RSS");
  b->add_option("--scenario", ba->scenario, "scenario (default: built-in; rig forced to 640x480, lighting day)");
  b->add_option("--set", ba->sets, "override a key (repeatable)");
  b->add_option("--frames", ba->frames, "multi-frames timed (after one warm-up frame)");
  CLI::Option* bthreads = b->add_option("--threads", ba->threads, "render threads (0 = all cores)");
  b->add_option("--repeats", ba->repeats, "full/bare measurements on successive frames (medians reported)");
  b->add_flag("--core-only", ba->core_only, "only the full pipeline vs bare traversal comparison");
  b->add_option("--out", ba->out, "also write the report (Markdown) to this file (a new file, see --force)");
  b->add_flag("--force", ba->force, "overwrite an existing file at --out");
  b->callback([ba, bthreads] {
    check_threads(bthreads, ba->threads);
    run_bench(*ba);
  });
}

}  // namespace mcvo::cli
