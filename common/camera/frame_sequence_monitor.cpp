#include "camera/frame_sequence_monitor.hpp"

namespace focusdepth {

std::uint64_t FrameSequenceMonitor::forward_distance(std::uint64_t from, std::uint64_t to) const {
  if (id_limit_ == 0) return to > from ? to - from : 0;
  const std::uint64_t period = id_limit_ - 1;  // ids 1..id_limit-1
  return ((to % id_limit_) + period - (from % id_limit_)) % period;
}

FrameGap FrameSequenceMonitor::observe(std::uint64_t frame_id) {
  FrameGap gap;
  ++frames_;
  if (have_last_) {
    const std::uint64_t d = forward_distance(last_, frame_id);
    // More than half the id space ahead is far likelier an id from the past than ~32k lost frames.
    const bool behind = d == 0 || (id_limit_ != 0 && d > (id_limit_ - 1) / 2);
    if (behind) {
      gap.out_of_order = true;
      ++out_of_order_;
    } else {
      gap.dropped = d - 1;
      dropped_ += gap.dropped;
    }
  }
  last_ = frame_id;  // resynchronise after a restart rather than flag every later frame
  have_last_ = true;
  return gap;
}

void FrameSequenceMonitor::reset() {
  have_last_ = false;
  last_ = frames_ = dropped_ = out_of_order_ = 0;
}

}  // namespace focusdepth
