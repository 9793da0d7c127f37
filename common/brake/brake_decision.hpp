#pragma once
// CLEAR / WARN / BRAKE from the nearest obstacle and the vehicle's speed; FAULT when depth is missing or stale.
#include <string>

#include "brake/brake_params.hpp"
#include "brake/obstacle_finder.hpp"

namespace focusdepth {

enum class BrakeState { clear, warn, brake, fault };
const char* to_string(BrakeState s);  // "CLEAR", "WARN", "BRAKE", "FAULT"

struct BrakeVerdict {
  BrakeState state = BrakeState::fault;
  std::string reason;
  double distance_m = 0;           // nearest obstacle; NaN when none was found
  double ttc_s = 0;                // time to collision; +infinity when not closing or no obstacle
  double stopping_distance_m = 0;  // what the vehicle needs at its current speed
};

// The obstacle is assumed static, so the closing speed is the vehicle's speed (the conservative choice when the
// obstacle's own motion is unknown). BRAKE when it is within the stopping distance, WARN when it is within the
// distance covered in warn_lead_s more. An incomplete map is used at face value for what it shows (missing planes can
// hide an obstacle, not invent one) but never gives CLEAR: at best WARN, saying the map was incomplete.
BrakeVerdict decide_brake(const Obstacle& obstacle, double speed_mps, bool map_complete, const BrakeParams& p);

// A FAULT verdict with the given reason (no distance, infinite TTC).
BrakeVerdict fault_verdict(std::string reason);

}  // namespace focusdepth
