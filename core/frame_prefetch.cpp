#include "core/frame_prefetch.hpp"

#include <utility>

namespace mcvo {

PrefetchingSource::PrefetchingSource(FrameSource& source) : source_(source) {
  thread_ = std::thread([this] { worker(); });
}

PrefetchingSource::~PrefetchingSource() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  cv_.notify_all();
  thread_.join();
}

void PrefetchingSource::worker() {
  for (;;) {
    {
      std::unique_lock<std::mutex> lock(mutex_);
      cv_.wait(lock, [this] { return stop_ || want_; });
      if (stop_) return;
      want_ = false;
    }
    MultiFrame frame;
    bool have = false;
    std::exception_ptr error;
    try {
      have = source_.next(&frame);
    } catch (...) {
      error = std::current_exception();
    }
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (error) {
        error_ = error;
      } else if (have) {
        ready_ = std::move(frame);
      } else {
        end_ = true;
      }
    }
    cv_.notify_all();
    if (error || !have) return;  // nothing more to read after an error or the end
  }
}

bool PrefetchingSource::next(MultiFrame* out) {
  std::unique_lock<std::mutex> lock(mutex_);
  cv_.wait(lock, [this] { return ready_.has_value() || end_ || error_; });
  if (ready_) {
    *out = std::move(*ready_);
    ready_.reset();
    want_ = true;  // read the following frame while the caller works on this one
    lock.unlock();
    cv_.notify_all();
    return true;
  }
  if (error_) {
    end_ = true;  // the worker has stopped: later calls report the end
    std::rethrow_exception(std::exchange(error_, nullptr));
  }
  return false;
}

}  // namespace mcvo
