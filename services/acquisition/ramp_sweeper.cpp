#include "ramp_sweeper.hpp"

#include <cmath>
#include <stdexcept>
#include <utility>

namespace focusdepth {

RampSweeper::RampSweeper(TriangleSweep wave, double exposure_s, double lag_s, int min_frames)
    : wave_(std::move(wave)), exposure_s_(exposure_s), lag_s_(lag_s), min_frames_(min_frames) {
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
  p.cycle = static_cast<std::int64_t>(std::floor(ha / 2.0));
  // b on the very turn (b - origin an exact multiple of half) still belongs to the half-cycle it ends.
  const bool ends_on_turn = hb != ha && b - wave_.origin_s() == hb * half && hb == ha + 1;
  if (ha != hb && !ends_on_turn) {
    p.where = Where::straddles;
  } else {
    p.where = static_cast<std::int64_t>(ha) % 2 == 0 ? Where::rising : Where::falling;
  }
  return p;
}

std::optional<RampSweep> RampSweeper::close() {
  std::optional<RampSweep> out;
  if (!open_) return out;
  last_closed_ = open_->ramp;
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
  if (!first_cycle_) first_cycle_ = p.cycle + 1;  // whatever half-cycle the first frame is in, the next rise is whole
  if (p.cycle < *first_cycle_) {
    ++counters_.frames_before_first_ramp;
    return std::nullopt;
  }
  if ((open_ && p.cycle < open_->ramp) || (p.where == Where::rising && last_closed_ && p.cycle <= *last_closed_)) {
    ++counters_.frames_late;
    return std::nullopt;
  }
  std::optional<RampSweep> closed;
  // A frame past the open ramp's rising half (falling, a turn, or a later cycle) completes it.
  if (open_ && (p.cycle > open_->ramp || p.where != Where::rising)) closed = close();
  switch (p.where) {
    case Where::falling: ++counters_.frames_falling; break;
    case Where::straddles: ++counters_.frames_straddling; break;
    case Where::rising:
      ++counters_.frames_in_ramps;
      if (!open_) open_ = RampSweep{p.cycle, {}};
      open_->frames.push_back({key, p.power_dpt});
      break;
  }
  return closed;
}

std::optional<RampSweep> RampSweeper::flush() { return close(); }

}  // namespace focusdepth
