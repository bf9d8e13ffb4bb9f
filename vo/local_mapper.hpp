#pragma once
// The local mapper: at each keyframe it hands the window (default 7 keyframes) to the mapper's
// WindowOptimizer (vo/mapping), marginalises the oldest keyframe when the window is full, and
// returns refined keyframe poses, affine parameters and point depths. Runs inline (default,
// bit-identical repeats) or in its own thread (mapper.threaded). Without vo/mapping built, it
// keeps the keyframes unchanged (depths stay those of the stereo initialisation).
//
// Errors: inline, an exception of a window step reaches the caller of add_keyframe directly. In
// its own thread, the first exception stops the worker (queued keyframes are dropped) and is
// rethrown, as the original exception, by every later call of add_keyframe, reset, wait and
// latest, so the caller sees it at the next frame or at the latest in finish().
//
// Threaded, the caller never waits for a window step: the queue holds at most one pending
// keyframe (besides the one being optimised) and the latest keyframe wins. A keyframe that
// arrives while another is still pending replaces it (the older one never enters the window:
// dropped(), its points keep their stereo depths); a reset drops everything pending before it.
#include <condition_variable>
#include <cstddef>
#include <cstdint>
#include <deque>
#include <exception>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <thread>
#include <tuple>
#include <vector>

#include "core/rig.hpp"
#include "vo/keyframe.hpp"
#include "vo/options.hpp"

namespace mcvo::vo {

struct MapperUpdate {
  int64_t sequence = 0;                        // increases with every finished run
  std::map<int, SE3> poses;                    // keyframe id -> T_world_body
  std::map<int, std::vector<AffineAB>> affine; // keyframe id -> per camera
  // (keyframe id, camera, point index) -> rho (<= 0: outlier, deactivate)
  std::map<std::tuple<int, int, int>, double> rho;
  double solve_ms = 0;
  int active_points = 0;
};

class LocalMapper {
 public:
  // Called with each keyframe at the start of its window step, on the thread that runs the step;
  // tests use it to inject a failure.
  using StepHook = std::function<void(const Keyframe&)>;

  LocalMapper(const Rig& rig, const VoOptions& options, StepHook before_step = {});
  ~LocalMapper();
  LocalMapper(const LocalMapper&) = delete;
  LocalMapper& operator=(const LocalMapper&) = delete;

  // Queues (threaded) or runs (inline) one window step with the new keyframe.
  void add_keyframe(const Keyframe& kf);
  // The newest finished update, if newer than `after_sequence`.
  bool latest(int64_t after_sequence, MapperUpdate* out);
  // Waits until every queued keyframe has been processed (or the worker failed: then rethrows).
  void wait();
  // Drops the window (after a tracking reset).
  void reset();

  bool optimizer_available() const;
  int runs() const;
  double total_ms() const;
  // Keyframes dropped from the threaded queue because a newer one arrived before their step began.
  int dropped() const;
  // Window points whose keyframe index the mapper remembers (for the rho it returns). Bounded by
  // the points of the window's keyframes: entries leave with their keyframe. Threaded: call after
  // wait() (the worker owns this state while it runs).
  std::size_t remembered_points() const;

 private:
  struct Job {
    Keyframe kf;  // images level 0, pose, affine, points
    bool reset = false;
  };
  struct State;
  void run(const Job& job);
  void worker();
  // Rethrows the worker's exception, if any. Caller holds mutex_.
  void rethrow_worker_error() const;
  void enqueue(Job job);

  Rig rig_;
  VoOptions options_;
  std::unique_ptr<State> state_;
  StepHook before_step_;
  mutable std::mutex mutex_;  // guards everything below, shared with the worker
  std::condition_variable cv_, done_cv_;
  std::deque<Job> queue_;
  bool busy_ = false, stop_ = false;
  std::thread thread_;
  MapperUpdate latest_;
  int runs_ = 0;
  int dropped_ = 0;
  double total_ms_ = 0;
  std::exception_ptr worker_error_;  // first exception of the worker; it stopped then
};

}  // namespace mcvo::vo
