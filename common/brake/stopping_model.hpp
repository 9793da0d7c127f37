#pragma once
// How far the vehicle needs to stop, how long until it reaches an obstacle, and how fast it may go for a given range.
#include "brake/brake_params.hpp"

namespace focusdepth {

// v·t_reaction + v²/(2·a) + margin; speeds <= 0 need only the margin.
double stopping_distance_m(double speed_mps, const StoppingParams& p);

// distance / closing speed; +infinity when not closing (speed <= 0).
double time_to_collision_s(double distance_m, double closing_speed_mps);

// The largest speed whose stopping distance is within `range_m` (the inverse of stopping_distance_m); 0 when even
// the margin does not fit.
double protected_speed_mps(double range_m, const StoppingParams& p);

}  // namespace focusdepth
