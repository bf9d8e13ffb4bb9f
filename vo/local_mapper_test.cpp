#include "vo/local_mapper.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <mutex>
#include <numeric>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "vo/synthetic.hpp"
#include "vo/system.hpp"

namespace mcvo::vo {
namespace {

Rig stereo_rig() {
  RigOptions o;
  o.preset = "stereo";
  o.width = 320;
  o.height = 240;
  return make_rig(o);
}

// Real keyframes for the mapper under test: the VO with its own mapper off makes one at every
// frame of a synthetic drive (images, stereo depths, tracked poses).
std::vector<Keyframe> drive_keyframes(const Rig& rig, int frames) {
  VoOptions o;
  o.mapper.enabled = false;
  o.keyframes.max_interval_s = 1e-6;
  o.selection.points_per_camera = 300;
  VoSystem vo(rig, o);
  SyntheticStream stream(rig, make_box_scene(6), frames, 10.0, 8.0);
  std::vector<Keyframe> kfs;
  MultiFrame f;
  while (stream.next(&f)) {
    const FrameStatus st = vo.process(f);
    if (st.is_keyframe && vo.reference() != nullptr) kfs.push_back(*vo.reference());
  }
  return kfs;
}

const std::vector<Keyframe>& keyframes() {
  static const std::vector<Keyframe> kfs = drive_keyframes(stereo_rig(), 12);
  return kfs;
}

VoOptions mapper_options(bool threaded, int window) {
  VoOptions o;
  o.mapper.threaded = threaded;
  o.mapper.window = window;
  return o;
}

// Throws on the keyframe with id `failing_id`: a stand-in for any exception of a window step
// (Ceres, OpenCV, std::bad_alloc, the optimizer's own std::invalid_argument).
LocalMapper::StepHook fail_at(int failing_id) {
  return [failing_id](const Keyframe& kf) {
    if (kf.id == failing_id) throw std::runtime_error("injected failure at keyframe " + std::to_string(kf.id));
  };
}

TEST(LocalMapper, ThreadedWorkerExceptionIsRethrownByWaitNotTerminating) {
  const auto& kfs = keyframes();
  ASSERT_GE(kfs.size(), 3u);
  LocalMapper mapper(stereo_rig(), mapper_options(true, 4), fail_at(kfs[1].id));
  mapper.add_keyframe(kfs[0]);
  mapper.wait();  // else kfs[1] may replace kfs[0] in the queue (the latest keyframe wins)
  mapper.add_keyframe(kfs[1]);
  try {
    mapper.wait();
    FAIL() << "wait() returned although the worker threw";
  } catch (const std::runtime_error& e) {
    EXPECT_EQ(std::string(e.what()), "injected failure at keyframe " + std::to_string(kfs[1].id));
  }
  // The step before the failure finished and counted; nothing after it ran.
  if (mapper.optimizer_available()) {
    EXPECT_EQ(mapper.runs(), 1);
  }
}

TEST(LocalMapper, ThreadedWorkerErrorStaysAndDropsTheQueue) {
  const auto& kfs = keyframes();
  ASSERT_GE(kfs.size(), 3u);
  std::atomic<int> steps{0};
  LocalMapper mapper(stereo_rig(), mapper_options(true, 4), [&steps, first = kfs[0].id](const Keyframe& kf) {
    ++steps;
    if (kf.id == first) throw std::runtime_error("injected");
  });
  // Queued behind the failing step: must be dropped, and wait() must not hang on them.
  mapper.add_keyframe(kfs[0]);
  // Once its step has begun (else kfs[1] would replace it in the queue: the latest keyframe wins).
  while (steps.load() == 0) std::this_thread::sleep_for(std::chrono::milliseconds(1));
  try {
    mapper.add_keyframe(kfs[1]);
    mapper.add_keyframe(kfs[2]);
  } catch (const std::runtime_error&) {
    // The worker may already have failed: then these calls report it, which is also right.
  }
  EXPECT_THROW(mapper.wait(), std::runtime_error);
  // Every later call into the mapper reports the same error.
  MapperUpdate up;
  EXPECT_THROW(mapper.latest(0, &up), std::runtime_error);
  EXPECT_THROW(mapper.add_keyframe(kfs[1]), std::runtime_error);
  EXPECT_THROW(mapper.reset(), std::runtime_error);
  EXPECT_THROW(mapper.wait(), std::runtime_error);
  EXPECT_EQ(steps, 1);
  EXPECT_EQ(mapper.runs(), 0);
}  // the destructor joins the stopped worker without throwing

TEST(LocalMapper, InlineStepExceptionReachesTheCallerDirectly) {
  const auto& kfs = keyframes();
  LocalMapper mapper(stereo_rig(), mapper_options(false, 4), fail_at(kfs[0].id));
  EXPECT_THROW(mapper.add_keyframe(kfs[0]), std::runtime_error);
}

// The index from window points back to keyframe points used to keep every point of every
// keyframe of the run; it must hold only those of the keyframes still in the window.
TEST(LocalMapper, RemembersOnlyThePointsOfTheWindowsKeyframes) {
  const auto& kfs = keyframes();
  ASSERT_GE(kfs.size(), 10u);
  const int window = 3;
  LocalMapper mapper(stereo_rig(), mapper_options(false, window));
  if (!mapper.optimizer_available()) GTEST_SKIP() << "vo/mapping not built: the mapper keeps no window";
  std::vector<int> active;  // per keyframe, all cameras
  for (const Keyframe& kf : kfs) {
    int n = 0;
    for (int c = 0; c < static_cast<int>(kf.points.size()); ++c) n += kf.num_active(c);
    active.push_back(n);
  }
  for (size_t k = 0; k < kfs.size(); ++k) {
    mapper.add_keyframe(kfs[k]);
    // After a step the window keeps its newest window - 1 keyframes.
    const size_t keep = window - 1;
    const size_t first_kept = k + 1 >= keep ? k + 1 - keep : 0;
    const int kept = std::accumulate(active.begin() + first_kept, active.begin() + k + 1, 0);
    EXPECT_LE(mapper.remembered_points(), static_cast<size_t>(kept)) << "after keyframe " << k;
    EXPECT_GT(mapper.remembered_points(), 0u) << "after keyframe " << k;
  }
  const int all = std::accumulate(active.begin(), active.end(), 0);
  EXPECT_LT(mapper.remembered_points() * 3, static_cast<size_t>(all));  // far below the old growth
  mapper.reset();
  EXPECT_EQ(mapper.remembered_points(), 0u);
}

TEST(LocalMapper, RunsAndTotalTimeCountFinishedSteps) {
  const auto& kfs = keyframes();
  LocalMapper mapper(stereo_rig(), mapper_options(true, 3));
  for (size_t k = 0; k < 4; ++k) {
    mapper.add_keyframe(kfs[k]);
    mapper.wait();  // one at a time: none is replaced in the queue
  }
  EXPECT_EQ(mapper.dropped(), 0);
  if (mapper.optimizer_available()) {
    EXPECT_EQ(mapper.runs(), 4);
    EXPECT_GT(mapper.total_ms(), 0.0);
  }
}

// Threaded, keyframes arriving while a step runs: add_keyframe returns without waiting for the
// step (here the step is held until all are queued: a waiting add_keyframe would hang), the queue
// keeps only the latest pending keyframe, and that one is optimised next.
TEST(LocalMapper, ThreadedQueueKeepsTheLatestKeyframe) {
  const auto& kfs = keyframes();
  ASSERT_GE(kfs.size(), 6u);
  std::vector<int> stepped;
  std::mutex m;
  std::condition_variable cv;
  bool entered = false, release = false;
  LocalMapper mapper(stereo_rig(), mapper_options(true, 4), [&](const Keyframe& kf) {
    std::unique_lock<std::mutex> lock(m);
    stepped.push_back(kf.id);
    entered = true;
    cv.notify_all();
    cv.wait(lock, [&] { return release; });
  });
  mapper.add_keyframe(kfs[0]);
  {
    std::unique_lock<std::mutex> lock(m);
    cv.wait(lock, [&] { return entered; });
  }
  for (size_t k = 1; k < 6; ++k) mapper.add_keyframe(kfs[k]);  // the step of kfs[0] is still running
  {
    std::lock_guard<std::mutex> lock(m);
    release = true;
  }
  cv.notify_all();
  mapper.wait();
  EXPECT_EQ(stepped, (std::vector<int>{kfs[0].id, kfs[5].id}));
  EXPECT_EQ(mapper.dropped(), 4);
}

}  // namespace
}  // namespace mcvo::vo
