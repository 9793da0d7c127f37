#include "lens/triangle_sweep.hpp"

#include <cmath>
#include <stdexcept>

namespace focusdepth {

TriangleSweep::TriangleSweep(double low_dpt, double high_dpt, double period_s, double origin_s)
    : low_(low_dpt), high_(high_dpt), period_(period_s), origin_(origin_s) {
  if (!(std::isfinite(low_) && std::isfinite(high_) && low_ < high_))
    throw std::invalid_argument("TriangleSweep: needs finite low_dpt < high_dpt");
  if (!(std::isfinite(period_) && period_ > 0.0)) throw std::invalid_argument("TriangleSweep: needs period_s > 0");
  if (!std::isfinite(origin_)) throw std::invalid_argument("TriangleSweep: origin_s must be finite");
}

double TriangleSweep::power_at(double t_s) const {
  const double u = (t_s - origin_) / period_;
  const double phase = u - std::floor(u);  // 0..1 within the cycle
  const double up = phase < 0.5 ? 2.0 * phase : 2.0 - 2.0 * phase;
  return low_ + (high_ - low_) * up;
}

bool TriangleSweep::rising_at(double t_s) const {
  const double u = (t_s - origin_) / period_;
  return u - std::floor(u) < 0.5;
}

double TriangleSweep::integral_from_origin(double t_s) const {
  const double u = (t_s - origin_) / period_;
  const double cycles = std::floor(u);
  const double s = (u - cycles) * period_;  // seconds into the current cycle
  const double span = high_ - low_, half = 0.5 * period_;
  // Within one cycle: rising ramp low + span·2s/T, then falling ramp high − span·2(s − T/2)/T.
  double within = 0;
  if (s <= half) {
    within = low_ * s + span * s * s / period_;
  } else {
    const double r = s - half;
    within = low_ * half + span * half * half / period_ + high_ * r - span * r * r / period_;
  }
  return cycles * period_ * 0.5 * (low_ + high_) + within;
}

double TriangleSweep::mean_power(double start_s, double duration_s) const {
  if (!(duration_s > 0.0)) return power_at(start_s);
  return (integral_from_origin(start_s + duration_s) - integral_from_origin(start_s)) / duration_s;
}

double TriangleSweep::frame_power(double exposure_start_s, double exposure_s, double lag_s) const {
  return mean_power(exposure_start_s - lag_s, exposure_s);
}

double TriangleSweep::next_fall_start_s(double t_s) const {
  const double first = origin_ + 0.5 * period_;
  const double k = std::ceil((t_s - first) / period_);
  return first + k * period_;
}

}  // namespace focusdepth
