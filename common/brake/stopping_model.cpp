#include "brake/stopping_model.hpp"

#include <cmath>
#include <limits>

namespace focusdepth {

double stopping_distance_m(double speed_mps, const StoppingParams& p) {
  if (speed_mps <= 0) return p.margin_m;
  return speed_mps * p.reaction_time_s + speed_mps * speed_mps / (2.0 * p.deceleration_mps2) + p.margin_m;
}

double time_to_collision_s(double distance_m, double closing_speed_mps) {
  if (closing_speed_mps <= 0) return std::numeric_limits<double>::infinity();
  return distance_m / closing_speed_mps;
}

double protected_speed_mps(double range_m, const StoppingParams& p) {
  const double room = range_m - p.margin_m;
  if (!(room > 0)) return 0.0;
  // v²/(2a) + v·t = room, the positive root.
  const double a = p.deceleration_mps2, t = p.reaction_time_s;
  return a * (std::sqrt(t * t + 2.0 * room / a) - t);
}

}  // namespace focusdepth
