#include "vo/local_mapper.hpp"

#include <chrono>
#include <climits>
#include <cmath>

#ifdef MCVO_VO_HAVE_WINDOW_OPTIMIZER
#include "vo/mapping/window_optimizer.hpp"
#endif

namespace mcvo::vo {

struct LocalMapper::State {
#ifdef MCVO_VO_HAVE_WINDOW_OPTIMIZER
  std::unique_ptr<WindowOptimizer> optimizer;
  std::vector<WindowKeyframe> keyframes;
  std::vector<WindowPoint> points;
  // Which keyframe point each window point is: (host keyframe id, camera, x*8, y*8) -> index in
  // Keyframe::points[camera]. Entries of a keyframe are erased when it is marginalised (its
  // points leave the window with it), so the map holds at most the window's points.
  std::map<std::tuple<int64_t, int, int, int>, int> index_of;
#endif
  int64_t sequence = 0;
};

LocalMapper::LocalMapper(const Rig& rig, const VoOptions& options, StepHook before_step)
    : rig_(rig), options_(options), state_(std::make_unique<State>()), before_step_(std::move(before_step)) {
#ifdef MCVO_VO_HAVE_WINDOW_OPTIMIZER
  WindowOptions wo;
  wo.max_iterations = options.mapper.iterations;
  wo.huber = options.photometric.huber;
  wo.gradient_c = options.photometric.gradient_c;
  wo.outlier_threshold = options.photometric.outlier_threshold;
  wo.max_points_per_camera = options.mapper.max_points_per_camera;
  wo.solver = options.mapper.solver;
  // Ceres was measured slower with two threads (VO-NOTES); the native solver's result does not
  // depend on the count.
  wo.num_threads = options.mapper.solver == "native" ? options.mapper.num_threads : 1;
  wo.use_exposure = options.photometric.use_exposure;
  wo.active_illumination = options.photometric.active_illumination;
  wo.white_level = options.photometric.white_level;
  if (options.mapper.enabled) state_->optimizer = std::make_unique<WindowOptimizer>(rig, wo);
#endif
  if (options_.mapper.threaded) thread_ = std::thread([this] { worker(); });
}

// A worker error nobody asked for after it happened stays unreported here: destructors must not
// throw, and VoSystem::finish() (wait()) is where a caller collects it.
LocalMapper::~LocalMapper() {
  if (thread_.joinable()) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      stop_ = true;
    }
    cv_.notify_all();
    thread_.join();
  }
}

bool LocalMapper::optimizer_available() const {
#ifdef MCVO_VO_HAVE_WINDOW_OPTIMIZER
  return state_->optimizer != nullptr;
#else
  return false;
#endif
}

int LocalMapper::runs() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return runs_;
}

int LocalMapper::dropped() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return dropped_;
}

double LocalMapper::total_ms() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return total_ms_;
}

std::size_t LocalMapper::remembered_points() const {
#ifdef MCVO_VO_HAVE_WINDOW_OPTIMIZER
  return state_->index_of.size();
#else
  return 0;
#endif
}

namespace {
std::tuple<int64_t, int, int, int> point_key(int64_t kf, int cam, const Vec2& u) {
  return {kf, cam, static_cast<int>(std::lround(u.x() * 8)), static_cast<int>(std::lround(u.y() * 8))};
}

// Erases every entry of keyframe `kf` (the keys start with the keyframe id).
template <class Map>
void forget_keyframe(int64_t kf, Map* index_of) {
  index_of->erase(index_of->lower_bound({kf, INT_MIN, INT_MIN, INT_MIN}),
                  index_of->lower_bound({kf + 1, INT_MIN, INT_MIN, INT_MIN}));
}
}  // namespace

void LocalMapper::run(const Job& job) {
  if (!job.reset && before_step_) before_step_(job.kf);
  MapperUpdate up;
  const auto t0 = std::chrono::steady_clock::now();
#ifdef MCVO_VO_HAVE_WINDOW_OPTIMIZER
  State& s = *state_;
  if (job.reset) {
    s.keyframes.clear();
    s.points.clear();
    s.index_of.clear();
    if (s.optimizer) s.optimizer->reset();
    return;
  }
  if (!s.optimizer) return;
  const Keyframe& kf = job.kf;
  WindowKeyframe wk;
  wk.id = kf.id;
  wk.T_world_body = kf.T_world_body;
  for (int c = 0; c < rig_.size(); ++c) {
    wk.affine.push_back({kf.affine[c].a, kf.affine[c].b});
    wk.images.push_back(kf.pyramids.cams[c].image[0]);
    wk.exposure_s.push_back(kf.pyramids.cams[c].exposure_s);
    const cv::Mat* v = kf.pyramids.cams[c].vignetting_at(0);
    wk.vignetting.push_back(v ? *v : cv::Mat());
  }
  s.keyframes.push_back(std::move(wk));
  for (int c = 0; c < rig_.size(); ++c)
    for (size_t i = 0; i < kf.points[c].size(); ++i) {
      const MapPoint& p = kf.points[c][i];
      if (!p.active) continue;
      WindowPoint wp;
      wp.host_keyframe_id = kf.id;
      wp.host_camera = c;
      wp.uv = p.u;
      wp.rho = p.rho;
      s.index_of[point_key(kf.id, c, p.u)] = static_cast<int>(i);
      s.points.push_back(wp);
    }
  const WindowSummary sum = s.optimizer->optimize(s.keyframes, s.points);
  if (sum.ok) {
    for (const auto& k : s.keyframes) {
      up.poses[static_cast<int>(k.id)] = k.T_world_body;
      std::vector<AffineAB> ab;
      for (const auto& a : k.affine) ab.push_back({a.a, a.b});
      up.affine[static_cast<int>(k.id)] = ab;
    }
    for (const auto& p : s.points) {
      const auto it = s.index_of.find(point_key(p.host_keyframe_id, p.host_camera, p.uv));
      if (it == s.index_of.end()) continue;
      up.rho[{static_cast<int>(p.host_keyframe_id), p.host_camera, it->second}] = p.outlier ? -1.0 : p.rho;
    }
    up.active_points = sum.active_points;
  }
  while (static_cast<int>(s.keyframes.size()) > options_.mapper.window - 1) {
    const int64_t leaving = s.keyframes.front().id;
    s.optimizer->marginalize(leaving, s.keyframes, s.points);  // erases its keyframe and points
    forget_keyframe(leaving, &s.index_of);
  }
#else
  (void)job;
#endif
  up.solve_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  std::lock_guard<std::mutex> lock(mutex_);
  up.sequence = ++state_->sequence;
  latest_ = std::move(up);
  ++runs_;
  total_ms_ += latest_.solve_ms;
}

void LocalMapper::worker() {
  for (;;) {
    Job job;
    {
      std::unique_lock<std::mutex> lock(mutex_);
      cv_.wait(lock, [&] { return stop_ || !queue_.empty(); });
      if (stop_ && queue_.empty()) return;
      job = std::move(queue_.front());
      queue_.pop_front();
      busy_ = true;
    }
    std::exception_ptr error;
    try {
      run(job);
    } catch (...) {
      error = std::current_exception();
    }
    {
      std::lock_guard<std::mutex> lock(mutex_);
      busy_ = false;
      if (error) {
        // The window state may be half updated: stop here, drop what is queued, and leave the
        // exception for the caller's next call.
        worker_error_ = error;
        queue_.clear();
      }
    }
    done_cv_.notify_all();
    if (error) return;
  }
}

void LocalMapper::rethrow_worker_error() const {
  if (worker_error_) std::rethrow_exception(worker_error_);
}

void LocalMapper::enqueue(Job job) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    rethrow_worker_error();
    // The latest keyframe wins: a pending keyframe is replaced by the new one; a reset makes
    // everything pending before it moot. So the queue never holds more than a reset and one
    // keyframe, and the caller never waits.
    for (auto it = queue_.begin(); it != queue_.end();) {
      if (job.reset || !it->reset) {
        if (!it->reset) ++dropped_;
        it = queue_.erase(it);
      } else {
        ++it;
      }
    }
    queue_.push_back(std::move(job));
  }
  cv_.notify_all();
}

void LocalMapper::add_keyframe(const Keyframe& kf) {
  Job job;
  job.kf = kf;
  if (!thread_.joinable()) {
    run(job);
    return;
  }
  enqueue(std::move(job));
}

void LocalMapper::reset() {
  Job job;
  job.reset = true;
  if (!thread_.joinable()) {
    run(job);
    return;
  }
  enqueue(std::move(job));
}

void LocalMapper::wait() {
  if (!thread_.joinable()) return;
  std::unique_lock<std::mutex> lock(mutex_);
  done_cv_.wait(lock, [&] { return worker_error_ || (queue_.empty() && !busy_); });
  rethrow_worker_error();
}

bool LocalMapper::latest(int64_t after, MapperUpdate* out) {
  std::lock_guard<std::mutex> lock(mutex_);
  rethrow_worker_error();
  if (latest_.sequence <= after) return false;
  *out = latest_;
  return true;
}

}  // namespace mcvo::vo
