#include "brake/brake_decision.hpp"

#include <cmath>
#include <limits>
#include <sstream>

#include "brake/stopping_model.hpp"

namespace focusdepth {

const char* to_string(BrakeState s) {
  switch (s) {
    case BrakeState::clear: return "CLEAR";
    case BrakeState::warn: return "WARN";
    case BrakeState::brake: return "BRAKE";
    case BrakeState::fault: return "FAULT";
  }
  return "FAULT";
}

BrakeVerdict fault_verdict(std::string reason) {
  BrakeVerdict v;
  v.state = BrakeState::fault;
  v.reason = std::move(reason);
  v.distance_m = std::numeric_limits<double>::quiet_NaN();
  v.ttc_s = std::numeric_limits<double>::infinity();
  return v;
}

BrakeVerdict decide_brake(const Obstacle& obstacle, double speed_mps, bool map_complete, const BrakeParams& p) {
  BrakeVerdict v;
  const double speed = std::max(0.0, speed_mps);
  v.stopping_distance_m = stopping_distance_m(speed, p.stopping);
  const char* partial = map_complete ? "" : " (incomplete depth map)";
  std::ostringstream why;
  why.precision(3);
  if (!obstacle.found) {
    v.distance_m = std::numeric_limits<double>::quiet_NaN();
    v.ttc_s = std::numeric_limits<double>::infinity();
    v.state = map_complete ? BrakeState::clear : BrakeState::warn;
    why << "no obstacle in ROI (" << obstacle.valid_pixels << " valid px)" << partial;
    v.reason = why.str();
    return v;
  }
  v.distance_m = obstacle.distance_m;
  v.ttc_s = time_to_collision_s(obstacle.distance_m, speed);
  const double warn_distance = v.stopping_distance_m + speed * p.stopping.warn_lead_s;
  if (obstacle.distance_m <= v.stopping_distance_m) {
    v.state = BrakeState::brake;
    why << "obstacle at " << obstacle.distance_m << " m within stopping distance " << v.stopping_distance_m << " m";
  } else if (obstacle.distance_m <= warn_distance) {
    v.state = BrakeState::warn;
    why << "obstacle at " << obstacle.distance_m << " m within warning distance " << warn_distance << " m";
  } else {
    v.state = map_complete ? BrakeState::clear : BrakeState::warn;
    why << "obstacle at " << obstacle.distance_m << " m beyond warning distance " << warn_distance << " m";
  }
  why << partial;
  v.reason = why.str();
  return v;
}

}  // namespace focusdepth
