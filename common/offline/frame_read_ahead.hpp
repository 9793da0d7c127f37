#pragma once
// Decode-ahead for a sweep read from files: while the caller measures frame k, a thread of its own loads (decodes)
// the next frames, at most `ahead` of them held, so the PNG decode and the focus measure run on both cores.
//
// The frames are loaded strictly in plane order (1..N) by the one thread, so a FrameSource whose load is not
// thread-safe but is called from one thread at a time (as `depth`'s file loader with its frame-size check) stays
// correct. A load that throws is not reported early: its exception is handed to the caller when the caller asks for
// that plane, so a bad file stops the run exactly where the sequential run would, with the same message, and the
// frames after it are never loaded.
#include <opencv2/core.hpp>

#include <condition_variable>
#include <deque>
#include <exception>
#include <mutex>
#include <thread>

#include "offline/sweep_depth.hpp"

namespace focusdepth {

class FrameReadAhead {
 public:
  // Starts loading planes 1..num_planes of `frames` (which must outlive this); ahead >= 1 frames are held at most.
  FrameReadAhead(const FrameSource& frames, int num_planes, int ahead);
  ~FrameReadAhead();  // stops the loader (after the load in progress) and joins it
  FrameReadAhead(const FrameReadAhead&) = delete;
  FrameReadAhead& operator=(const FrameReadAhead&) = delete;

  // The frames in plane order: load(p) must ask for p = 1, 2, … in turn (std::logic_error otherwise); it waits for
  // the frame, or rethrows the exception its load threw (std::logic_error when asked past that failure). name is
  // the wrapped source's.
  FrameSource source();

 private:
  struct Loaded {
    cv::Mat frame;
    std::exception_ptr failure;
  };
  cv::Mat take(int plane);
  void run();
  void load_in_order();

  const FrameSource& frames_;
  const int num_planes_;
  const std::size_t ahead_;
  int next_taken_ = 1;  // the plane take() expects next (caller's thread only)
  std::mutex mutex_;
  std::condition_variable changed_;
  std::deque<Loaded> ready_;  // planes next_taken_, next_taken_ + 1, … in order
  bool stop_ = false;
  bool loader_done_ = false;  // the loader has returned (all loaded, a load failed, or stopped)
  std::thread loader_;
};

}  // namespace focusdepth
