// `mcvo bench window`: one WindowOptimizer::optimize() (and one marginalize()) on a realistic
// window, native solver vs the Ceres reference in the same run.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <memory>
#include <numeric>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "core/build_info.hpp"
#include "core/cpu.hpp"
#include "core/error.hpp"
#include "experiments/cli/commands.hpp"
#include "vo/mapping/window_optimizer.hpp"
#include "vo/pyramid.hpp"
#include "vo/synthetic.hpp"

namespace mcvo::cli {
namespace {

struct WindowBenchArgs {
  int cameras = 4;
  int keyframes = 7;
  int points = 800;      // max_points_per_camera
  int iterations = 6;    // mapper.iterations default
  int threads = 1;
  int repeat = 3;
  std::string solvers = "native,ceres";
};

double load_average() {
  std::ifstream f("/proc/loadavg");
  double l = -1;
  f >> l;
  return f ? l : -1.0;
}

double median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

// Keyframes 0.4 m apart along the box scene's corridor (gentle yaw), the rig's first `cameras`
// cameras at 640x480; per keyframe-camera the strongest-gradient pixel of every 12x12 cell with
// its exact inverse distance. Later keyframes moved by ~1 cm / 0.1 deg and every rho by ~3 %: the
// state a new keyframe leaves the window in.
void make_window(const WindowBenchArgs& a, Rig* rig, std::vector<vo::WindowKeyframe>* kfs,
                 std::vector<vo::WindowPoint>* pts) {
  RigOptions ro;
  ro.preset = "surround-4x2";
  const Rig full = make_rig(ro);
  if (a.cameras < 1 || a.cameras > full.size())
    throw InputError("mcvo bench window", 0, "--cameras", "1.." + std::to_string(full.size()));
  std::vector<int> idx(a.cameras);
  std::iota(idx.begin(), idx.end(), 0);
  *rig = full.subset(idx);
  const vo::SyntheticScene scene = vo::make_box_scene(1);
  for (int k = 0; k < a.keyframes; ++k) {
    const SE3 T_wb(so3_exp(Vec3(0, 0, (k % 2 ? 1.0 : -0.5) * M_PI / 180.0)), Vec3(-20 + 0.4 * k, 0.05 * std::sin(k), 1.5));
    const MultiFrame f = vo::render_synthetic_frame(scene, *rig, T_wb, k * 50'000'000LL);
    vo::WindowKeyframe kf;
    kf.id = k;
    kf.T_world_body = T_wb;
    for (int c = 0; c < rig->size(); ++c) {
      kf.images.push_back(vo::to_float_mat(f.cameras[c].image));
      kf.affine.push_back({});
      kf.exposure_s.push_back(0.0);
      const cv::Mat& img = kf.images.back();
      const Camera& cam = rig->cameras[c].camera;
      const int cell = 12;
      for (int y0 = 8; y0 + cell <= img.rows - 8; y0 += cell)
        for (int x0 = 8; x0 + cell <= img.cols - 8; x0 += cell) {
          double best = 0;
          int bx = 0, by = 0;
          for (int y = y0; y < y0 + cell; ++y)
            for (int x = x0; x < x0 + cell; ++x) {
              const double gx = 0.5 * (img.at<float>(y, x + 1) - img.at<float>(y, x - 1));
              const double gy = 0.5 * (img.at<float>(y + 1, x) - img.at<float>(y - 1, x));
              if (gx * gx + gy * gy > best) {
                best = gx * gx + gy * gy;
                bx = x;
                by = y;
              }
            }
          if (best < 25) continue;
          Vec3 f_unit;
          if (!cam.unproject(Vec2(bx, by), &f_unit) || !f.cameras[c].depth_m) continue;
          const double z = f.cameras[c].depth_m->at(bx, by);
          if (!(z > 0) || !(f_unit.z() > 1e-6)) continue;
          vo::WindowPoint p;
          p.host_keyframe_id = kf.id;
          p.host_camera = c;
          p.uv = Vec2(bx, by);
          p.rho = f_unit.z() / z;  // 1 / distance along the unit bearing
          pts->push_back(p);
        }
    }
    kfs->push_back(std::move(kf));
  }
  std::mt19937 rng(7);
  std::normal_distribution<double> n(0.0, 1.0);
  for (size_t k = 1; k < kfs->size(); ++k) {
    Vec6 d;
    for (int i = 0; i < 3; ++i) d(i) = 0.01 * n(rng);
    for (int i = 3; i < 6; ++i) d(i) = 0.1 * M_PI / 180.0 * n(rng);
    (*kfs)[k].T_world_body = SE3::exp(d) * (*kfs)[k].T_world_body;
  }
  for (vo::WindowPoint& p : *pts) p.rho *= 1.0 + 0.03 * n(rng);
}

void bench_window(const WindowBenchArgs& a) {
  if (a.repeat < 1) throw InputError("mcvo bench window", 0, "--repeat", "an integer >= 1");
  if (a.keyframes < 2) throw InputError("mcvo bench window", 0, "--keyframes", "an integer >= 2");
  std::vector<std::string> solvers;
  {
    std::stringstream ss(a.solvers);
    std::string s;
    while (std::getline(ss, s, ','))
      if (s == "native" || s == "ceres") solvers.push_back(s);
      else throw InputError("mcvo bench window", 0, "--solvers", "native and/or ceres, got " + s);
  }
  Rig rig;
  std::vector<vo::WindowKeyframe> kfs0;
  std::vector<vo::WindowPoint> pts0;
  make_window(a, &rig, &kfs0, &pts0);
  const BuildInfo& b = build_info();
  std::cout << "mcvo bench window: " << a.keyframes << " keyframes, " << a.cameras << " cameras (surround-4x2, 640x480), "
            << pts0.size() << " candidate points, budget " << a.points << " per camera, " << a.iterations
            << " iterations, " << a.threads << " thread(s), " << a.repeat << " runs per solver\n"
            << "binary " << b.source() << "; cpu " << cpu_model_name() << "; load average " << load_average()
            << " before\n";
  std::cout << "| solver | optimize median (ms) | min (ms) | marginalize median (ms) | iterations | blocks | "
               "initial cost | final cost |\n|---|---:|---:|---:|---:|---:|---:|---:|\n";
  std::vector<double> medians;
  std::vector<vo::WindowSummary> last;
  for (const std::string& solver : solvers) {
    vo::WindowOptions o;
    o.solver = solver;
    o.max_iterations = a.iterations;
    o.max_points_per_camera = a.points;
    o.num_threads = a.threads;
    std::vector<double> ms, marg_ms;
    vo::WindowSummary s;
    for (int r = 0; r < a.repeat; ++r) {
      std::vector<vo::WindowKeyframe> kfs = kfs0;
      std::vector<vo::WindowPoint> pts = pts0;
      vo::WindowOptimizer opt(rig, o);
      s = opt.optimize(kfs, pts);
      ms.push_back(s.solve_ms);
      const auto t = std::chrono::steady_clock::now();
      opt.marginalize(kfs.front().id, kfs, pts);
      marg_ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t).count());
    }
    char line[320];
    std::snprintf(line, sizeof line, "| %s | %.1f | %.1f | %.1f | %d | %d | %.6g | %.6g |", solver.c_str(), median(ms),
                  *std::min_element(ms.begin(), ms.end()), median(marg_ms), s.iterations,
                  s.temporal_blocks + s.stereo_blocks, s.initial_cost, s.final_cost);
    std::cout << line << "\n";
    medians.push_back(median(ms));
    last.push_back(s);
  }
  for (size_t i = 0; i < solvers.size(); ++i)
    if (solvers[i] == "native") {
      const vo::WindowSummary& s = last[i];
      std::printf("native, last run (ms): build %.1f, linearize %.1f, eliminate rho %.1f, factorise + back-substitute "
                  "%.1f, candidate costs %.1f, outlier residuals %.1f, total %.1f\n",
                  s.build_ms, s.linearize_ms, s.eliminate_ms, s.factor_ms, s.evaluate_ms, s.outlier_ms, s.solve_ms);
    }
  if (medians.size() == 2 && medians[0] > 0)
    std::printf("%s / %s optimize time: %.2f\n", solvers[1].c_str(), solvers[0].c_str(), medians[1] / medians[0]);
  std::cout << "load average " << load_average() << " after\n";
}

}  // namespace

void register_window_bench(CLI::App& bench) {
  auto a = std::make_shared<WindowBenchArgs>();
  CLI::App* w = bench.add_subcommand(
      "window", "One window optimisation and marginalisation on a synthetic window (box scene): native vs Ceres");
  w->add_option("--cameras", a->cameras, "Rig cameras, first N of surround-4x2 (default 4)");
  w->add_option("--keyframes", a->keyframes, "Keyframes in the window (default 7)");
  w->add_option("--points", a->points, "max_points_per_camera (default 800)");
  w->add_option("--iterations", a->iterations, "LM iterations (default 6)");
  w->add_option("--threads", a->threads, "Solver threads (default 1)");
  w->add_option("--repeat", a->repeat, "Runs per solver; the row reports the median (default 3)");
  w->add_option("--solvers", a->solvers, "Comma-separated: native, ceres (default native,ceres)");
  w->callback([a] { bench_window(*a); });
}

}  // namespace mcvo::cli
