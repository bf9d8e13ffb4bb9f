#include "core/frame_prefetch.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <stdexcept>
#include <thread>

namespace mcvo {
namespace {

// Frames 0, 1, ... with t_ns = index and a one-pixel image holding the index; throws at
// `fail_at` (negative: never).
class CountingSource final : public FrameSource {
 public:
  CountingSource(int frames, int fail_at) : frames_(frames), fail_at_(fail_at) {}
  const Rig& rig() const override { return rig_; }
  int num_frames() const override { return frames_; }
  bool next(MultiFrame* out) override {
    if (next_ == fail_at_) throw std::runtime_error("bad frame " + std::to_string(next_));
    if (next_ >= frames_) return false;
    out->t_ns = next_;
    out->cameras.assign(1, CameraImage{});
    out->cameras[0].image = Image8(1, 1, static_cast<uint8_t>(next_));
    ++next_;
    return true;
  }
  int reads() const { return next_; }

 private:
  Rig rig_;
  int frames_, fail_at_;
  std::atomic<int> next_{0};  // read by the test while the worker reads frames
};

TEST(PrefetchingSource, DeliversEveryFrameOnceInOrder) {
  CountingSource source(50, -1);
  PrefetchingSource prefetch(source);
  MultiFrame f;
  for (int i = 0; i < 50; ++i) {
    ASSERT_TRUE(prefetch.next(&f)) << i;
    EXPECT_EQ(f.t_ns, i);
    ASSERT_EQ(f.cameras.size(), 1u);
    EXPECT_EQ(f.cameras[0].image.at(0, 0), i);
  }
  EXPECT_FALSE(prefetch.next(&f));
  EXPECT_FALSE(prefetch.next(&f));  // the end stays the end
}

TEST(PrefetchingSource, ReadsAtMostOneFrameAhead) {
  CountingSource source(10, -1);
  PrefetchingSource prefetch(source);
  MultiFrame f;
  ASSERT_TRUE(prefetch.next(&f));
  // Given time, the worker reads frame 1 and then waits for the caller: never frame 2.
  std::this_thread::sleep_for(std::chrono::milliseconds(50));
  EXPECT_EQ(source.reads(), 2);
}

TEST(PrefetchingSource, ErrorIsRethrownInTheCallerAfterTheGoodFrames) {
  CountingSource source(10, 3);
  PrefetchingSource prefetch(source);
  MultiFrame f;
  for (int i = 0; i < 3; ++i) {
    ASSERT_TRUE(prefetch.next(&f));
    EXPECT_EQ(f.t_ns, i);
  }
  EXPECT_THROW(prefetch.next(&f), std::runtime_error);
  EXPECT_FALSE(prefetch.next(&f));
}

TEST(PrefetchingSource, StoppingEarlyDoesNotWaitForTheRest) {
  CountingSource source(1000000, -1);
  {
    PrefetchingSource prefetch(source);
    MultiFrame f;
    ASSERT_TRUE(prefetch.next(&f));
  }  // the destructor returns after at most one more read
  EXPECT_LE(source.reads(), 2);
}

}  // namespace
}  // namespace mcvo
