#include "offline/frame_read_ahead.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>

namespace focusdepth {

FrameReadAhead::FrameReadAhead(const FrameSource& frames, int num_planes, int ahead)
    : frames_(frames), num_planes_(num_planes), ahead_(static_cast<std::size_t>(std::max(1, ahead))) {
  loader_ = std::thread([this] { run(); });
}

FrameReadAhead::~FrameReadAhead() {
  {
    const std::lock_guard lock(mutex_);
    stop_ = true;
  }
  changed_.notify_all();
  loader_.join();
}

void FrameReadAhead::run() {
  load_in_order();
  {
    const std::lock_guard lock(mutex_);
    loader_done_ = true;
  }
  changed_.notify_all();
}

void FrameReadAhead::load_in_order() {
  for (int plane = 1; plane <= num_planes_; ++plane) {
    {
      std::unique_lock lock(mutex_);
      changed_.wait(lock, [&] { return stop_ || ready_.size() < ahead_; });
      if (stop_) return;
    }
    Loaded loaded;
    try {
      loaded.frame = frames_.load(plane);
    } catch (...) {
      loaded.failure = std::current_exception();
    }
    const bool failed = static_cast<bool>(loaded.failure);
    {
      const std::lock_guard lock(mutex_);
      ready_.push_back(std::move(loaded));
    }
    changed_.notify_all();
    if (failed) return;  // the run stops at this plane: nothing after it is loaded
  }
}

cv::Mat FrameReadAhead::take(int plane) {
  if (plane != next_taken_ || plane > num_planes_) {
    throw std::logic_error("FrameReadAhead: plane " + std::to_string(plane) + " asked for, expected " +
                           std::to_string(next_taken_));
  }
  Loaded loaded;
  {
    std::unique_lock lock(mutex_);
    changed_.wait(lock, [&] { return !ready_.empty() || loader_done_; });
    if (ready_.empty()) throw std::logic_error("FrameReadAhead: plane " + std::to_string(plane) + " after a failure");
    loaded = std::move(ready_.front());
    ready_.pop_front();
  }
  changed_.notify_all();
  ++next_taken_;
  if (loaded.failure) std::rethrow_exception(loaded.failure);
  return loaded.frame;
}

FrameSource FrameReadAhead::source() {
  return {[this](int plane) { return take(plane); }, frames_.name};
}

}  // namespace focusdepth
