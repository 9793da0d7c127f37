#pragma once
// Dropped-frame detection from camera frame ids. GigE Vision 1.x block ids are 16 bit and skip 0 when they wrap
// (65535 → 1), and a camera's first id is arbitrary (it does not start at 1), so a gap is the forward distance from
// the previous id, modulo the id space.
#include <cstdint>

namespace focusdepth {

struct FrameGap {
  std::uint64_t dropped = 0;  // frames missing between the previous id and this one
  bool out_of_order = false;  // an id at or behind the previous one (camera restart, stale buffer)
};

class FrameSequenceMonitor {
 public:
  // id_limit: ids run 1..id_limit-1 and wrap (GigE Vision 1.x: 65536); 0 = 64-bit ids that never wrap.
  explicit FrameSequenceMonitor(std::uint64_t id_limit = 0) : id_limit_(id_limit) {}

  FrameGap observe(std::uint64_t frame_id);

  std::uint64_t frames() const { return frames_; }
  std::uint64_t dropped() const { return dropped_; }
  std::uint64_t out_of_order() const { return out_of_order_; }
  void reset();

 private:
  std::uint64_t forward_distance(std::uint64_t from, std::uint64_t to) const;

  std::uint64_t id_limit_;
  bool have_last_ = false;
  std::uint64_t last_ = 0;
  std::uint64_t frames_ = 0;
  std::uint64_t dropped_ = 0;
  std::uint64_t out_of_order_ = 0;
};

}  // namespace focusdepth
