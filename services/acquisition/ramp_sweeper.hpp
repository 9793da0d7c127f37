#pragma once
// Continuous sweep, acquisition's side: the lens runs a triangle (TriangleSweep) and the camera runs free; each
// rising ramp (low -> high) becomes one sweep, or each ramp (both_ramps: the falling ones too, in descending power). A frame's focal power is TriangleSweep::frame_power of its exposure
// start, its exposure and the configured lag (the lens following the drive late, and whatever offset the frame
// stamp has). A frame whose lagged exposure lies wholly on a rising ramp joins that ramp's sweep; one on a falling
// ramp is not used unless both_ramps; one that straddles a turn (its exposure spans the top or the bottom of the triangle) is
// dropped: its focal power is not one plane. A ramp's sweep is complete once a frame of a later half-cycle arrives
// (or flush()); a ramp with fewer than min_frames frames is dropped whole. Sweeps start with the half-cycle after
// the first frame's, so none is cut short by the camera starting mid-ramp.
#include <cstdint>
#include <optional>
#include <vector>

#include "lens/triangle_sweep.hpp"

namespace focusdepth {

struct RampFrame {
  std::uint64_t key = 0;   // the caller's handle of the frame
  double power_dpt = 0;    // what the frame saw
};

struct RampSweep {
  std::int64_t half = 0;            // the half-cycle index since the waveform's origin (even: rising)
  bool rising = true;
  std::vector<RampFrame> frames;    // in exposure order: ascending focal power on a rising ramp
};

struct RampCounters {
  std::uint64_t frames_in_ramps = 0, frames_straddling = 0, frames_late = 0;
  std::uint64_t frames_falling = 0;  // on a falling ramp, not used (rising ramps only)
  std::uint64_t frames_before_first_ramp = 0;  // of the ramp in progress when the camera started
  std::uint64_t sweeps = 0, short_ramps = 0, frames_in_short_ramps = 0;
  RampCounters& operator+=(const RampCounters& o);  // over the sweepers of one run (one per waveform)
};

class RampSweeper {
 public:
  enum class Where { rising, falling, straddles };
  struct Placement {
    Where where = Where::straddles;
    std::int64_t cycle = 0;         // full cycles since the origin
    std::int64_t half = 0;          // half-cycles since the origin (of the lagged exposure's start)
    double power_dpt = 0;
  };

  // exposure_s >= 0, min_frames >= 1; throws std::invalid_argument otherwise.
  RampSweeper(TriangleSweep wave, double exposure_s, double lag_s, int min_frames, bool both_ramps = false);

  // Where a frame exposed from exposure_start_s (seconds, the waveform's clock) falls, and the power it saw.
  Placement place(double exposure_start_s) const;
  // Takes one frame (in arrival order); returns the sweep of an earlier ramp that this frame closed, if any.
  // A frame older than the ramp being collected (out of order) counts as late and is dropped.
  std::optional<RampSweep> add(std::uint64_t key, double exposure_start_s);
  // The ramp being collected, if it has enough frames (end of the run).
  std::optional<RampSweep> flush();

  const TriangleSweep& wave() const { return wave_; }
  const std::optional<RampSweep>& collecting() const { return open_; }  // the ramp being collected
  const RampCounters& counters() const { return counters_; }

 private:
  std::optional<RampSweep> close();

  TriangleSweep wave_;
  double exposure_s_, lag_s_;
  int min_frames_;
  bool both_ramps_;
  std::optional<RampSweep> open_;
  std::optional<std::int64_t> last_closed_;
  std::optional<std::int64_t> first_half_;  // the first half-cycle that may become a sweep
  RampCounters counters_;
};

}  // namespace focusdepth
