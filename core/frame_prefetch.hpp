#pragma once
// Reads the next multi-frame of a FrameSource on its own thread while the caller processes the
// current one: decoding a frame's images (PNG) then overlaps the VO's work instead of adding to
// it. The frames and their order are exactly the source's; only the timing changes.
#include <condition_variable>
#include <exception>
#include <mutex>
#include <optional>
#include <thread>

#include "core/image.hpp"

namespace mcvo {

class PrefetchingSource final : public FrameSource {
 public:
  // `source` must outlive this object and must not be used by anyone else meanwhile.
  explicit PrefetchingSource(FrameSource& source);
  ~PrefetchingSource() override;  // waits for a read in progress, then stops
  PrefetchingSource(const PrefetchingSource&) = delete;
  PrefetchingSource& operator=(const PrefetchingSource&) = delete;

  const Rig& rig() const override { return source_.rig(); }
  int num_frames() const override { return source_.num_frames(); }
  // The source's next frame; false at its end. An error the source threw while reading this
  // frame is rethrown here, in the caller's thread.
  bool next(MultiFrame* out) override;

 private:
  void worker();

  FrameSource& source_;
  std::mutex mutex_;
  std::condition_variable cv_;
  std::optional<MultiFrame> ready_;  // the frame read ahead (empty while reading or consumed)
  bool end_ = false;                 // the source has no more frames
  bool stop_ = false;                // the destructor asks the worker to finish
  bool want_ = true;                 // the worker may read the next frame
  std::exception_ptr error_;
  std::thread thread_;
};

}  // namespace mcvo
