#pragma once
// CLEAR / WARN / BRAKE from the nearest obstacle, the free space observed and the vehicle's speed; FAULT when depth
// is missing or stale.
#include <limits>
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
  double observed_free = std::numeric_limits<double>::quiet_NaN();  // ROI fraction seen free beyond the warning
  bool blind = false;              // no obstacle seen and too little free space seen: nothing to judge by
  bool free_space_seen = false;    // a complete map, nothing within the stopping distance, which is within the
                                   // protected range, and min_observed_fraction of the ROI seen free: what releases
                                   // a held BRAKE
};

// What the decision needs besides the map's obstacle.
struct BrakeSituation {
  double speed_mps = 0;
  bool map_complete = false;
  // How far the sweep can show an obstacle (sweep_range.hpp); NaN = unknown, then max_range_m alone bounds it.
  double visible_range_m = std::numeric_limits<double>::quiet_NaN();
};

// The range within which an obstacle is certain to be seen: the sweep's visible range and max_range_m, the smaller.
double protected_range_m(double visible_range_m, const BrakeParams& p);

// The obstacle is assumed static, so the closing speed is the vehicle's speed (the conservative choice when the
// obstacle's own motion is unknown); a negative speed is taken by its magnitude (a sign error must not hide an
// obstacle) and never gives CLEAR (the map does not look where a reversing vehicle goes). BRAKE when the obstacle is
// within the stopping distance, WARN when it is within the distance covered in warn_lead_s more. Without an obstacle
// so near, CLEAR needs all of: the stopping distance within the protected range (else WARN "speed above protected
// range"), at least min_observed_fraction of the ROI observed free beyond the warning distance (else WARN "blind",
// verdict.blind set) and a complete map (an incomplete one can hide an obstacle, not invent one: WARN).
BrakeVerdict decide_brake(const Obstacle& obstacle, const BrakeSituation& situation, const BrakeParams& p);

// A FAULT verdict with the given reason (no distance, infinite TTC).
BrakeVerdict fault_verdict(std::string reason);

}  // namespace focusdepth
