#include "acquisition/ramp_sweeper.hpp"

#include <cmath>
#include <stdexcept>
#include <utility>

namespace focusdepth {

RampCounters& RampCounters::operator+=(const RampCounters& o) {
  frames_in_ramps += o.frames_in_ramps;
  frames_straddling += o.frames_straddling;
  frames_late += o.frames_late;
  frames_falling += o.frames_falling;
  frames_before_first_ramp += o.frames_before_first_ramp;
  sweeps += o.sweeps;
  short_ramps += o.short_ramps;
  frames_in_short_ramps += o.frames_in_short_ramps;
  return *this;
}

RampSweeper::RampSweeper(TriangleSweep wave, double exposure_s, double lag_s, int min_frames, bool both_ramps)
    : wave_(std::move(wave)), exposure_s_(exposure_s), lag_s_(lag_s), min_frames_(min_frames), both_ramps_(both_ramps) {
  if (!(std::isfinite(exposure_s_) && exposure_s_ >= 0.0)) throw std::invalid_argument("RampSweeper: exposure_s >= 0");
  if (!std::isfinite(lag_s_)) throw std::invalid_argument("RampSweeper: lag_s must be finite");
  if (min_frames_ < 1) throw std::invalid_argument("RampSweeper: min_frames >= 1");
}

RampSweeper::Placement RampSweeper::place(double exposure_start_s) const {
  // The lens's view: the exposure window moved back by the lag, in half-cycles since the origin.
  const double a = exposure_start_s - lag_s_, b = a + exposure_s_;
  const double half = 0.5 * wave_.period_s();
  const double ha = std::floor((a - wave_.origin_s()) / half), hb = std::floor((b - wave_.origin_s()) / half);
  Placement p;
  p.power_dpt = wave_.frame_power(exposure_start_s, exposure_s_, lag_s_);
  p.half = static_cast<std::int64_t>(ha);
  p.cycle = static_cast<std::int64_t>(std::floor(ha / 2.0));
  // b on the very turn (b - origin an exact multiple of half) still belongs to the half-cycle it ends.
  const bool ends_on_turn = hb != ha && b - wave_.origin_s() == hb * half && hb == ha + 1;
  if (ha != hb && !ends_on_turn) {
    p.where = Where::straddles;
  } else {
    p.where = p.half % 2 == 0 ? Where::rising : Where::falling;
  }
  return p;
}

std::optional<RampSweep> RampSweeper::close() {
  std::optional<RampSweep> out;
  if (!open_) return out;
  last_closed_ = open_->half;
  if (static_cast<int>(open_->frames.size()) >= min_frames_) {
    ++counters_.sweeps;
    out = std::move(open_);
  } else {
    ++counters_.short_ramps;
    counters_.frames_in_short_ramps += open_->frames.size();
  }
  open_.reset();
  return out;
}

std::optional<RampSweep> RampSweeper::add(std::uint64_t key, double exposure_start_s) {
  const Placement p = place(exposure_start_s);
  if (!first_half_) first_half_ = p.half + 1;  // whatever half-cycle the first frame is in, the next one is whole
  if (p.half < *first_half_) {
    ++counters_.frames_before_first_ramp;
    return std::nullopt;
  }
  const bool usable = p.where == Where::rising || (both_ramps_ && p.where == Where::falling);
  if ((open_ && p.half < open_->half) || (usable && last_closed_ && p.half <= *last_closed_)) {
    ++counters_.frames_late;
    return std::nullopt;
  }
  std::optional<RampSweep> closed;
  // A frame of a later half-cycle, or one across a turn, completes the open ramp.
  if (open_ && (p.half != open_->half || p.where == Where::straddles)) closed = close();
  if (p.where == Where::straddles) {
    ++counters_.frames_straddling;
  } else if (!usable) {
    ++counters_.frames_falling;
  } else {
    ++counters_.frames_in_ramps;
    if (!open_) open_ = RampSweep{p.half, p.where == Where::rising, {}};
    open_->frames.push_back({key, p.power_dpt});
  }
  return closed;
}

std::optional<RampSweep> RampSweeper::flush() { return close(); }

}  // namespace focusdepth
