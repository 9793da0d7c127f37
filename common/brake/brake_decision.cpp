#include "brake/brake_decision.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "brake/stopping_model.hpp"

namespace focusdepth {
namespace {

// A standing vehicle's speed sensor jitters around 0: that is not reversing.
constexpr double kReversingBelowMps = -0.1;

}  // namespace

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

double protected_range_m(double visible_range_m, const BrakeParams& p) {
  return std::isnan(visible_range_m) ? p.obstacle.max_range_m : std::min(visible_range_m, p.obstacle.max_range_m);
}

BrakeVerdict decide_brake(const Obstacle& obstacle, const BrakeSituation& s, const BrakeParams& p) {
  BrakeVerdict v;
  const double speed = std::abs(s.speed_mps);
  v.stopping_distance_m = stopping_distance_m(speed, p.stopping);
  const double warn_distance = v.stopping_distance_m + speed * p.stopping.warn_lead_s;
  v.distance_m = obstacle.found ? obstacle.distance_m : std::numeric_limits<double>::quiet_NaN();
  v.ttc_s = obstacle.found ? time_to_collision_s(obstacle.distance_m, speed) : std::numeric_limits<double>::infinity();
  v.observed_free = obstacle.roi_pixels > 0
                        ? static_cast<double>(obstacle.free_pixels(warn_distance)) / obstacle.roi_pixels
                        : 0.0;
  std::ostringstream why;
  why.precision(3);
  if (obstacle.found && obstacle.distance_m <= v.stopping_distance_m) {
    v.state = BrakeState::brake;
    why << "obstacle at " << obstacle.distance_m << " m within stopping distance " << v.stopping_distance_m << " m";
  } else if (obstacle.found && obstacle.distance_m <= warn_distance) {
    v.state = BrakeState::warn;
    why << "obstacle at " << obstacle.distance_m << " m within warning distance " << warn_distance << " m";
  } else {
    v.state = BrakeState::warn;
    const double range = protected_range_m(s.visible_range_m, p);
    if (obstacle.found) {
      why << "obstacle at " << obstacle.distance_m << " m beyond warning distance " << warn_distance << " m";
    } else {
      why << "no obstacle in ROI";
    }
    v.free_space_seen = s.map_complete && v.stopping_distance_m <= range &&
                        v.observed_free >= p.obstacle.min_observed_fraction;
    if (v.stopping_distance_m > range) {
      why << ", but speed above protected range (" << speed << " m/s needs " << v.stopping_distance_m
          << " m, depth is sure to " << range << " m: " << protected_speed_mps(range, p.stopping) << " m/s)";
    } else if (v.observed_free < p.obstacle.min_observed_fraction) {
      v.blind = !obstacle.found;
      why << ", but blind: " << std::lround(v.observed_free * 100) << " % of ROI observed free (need "
          << std::lround(p.obstacle.min_observed_fraction * 100) << " %)";
    } else if (s.speed_mps < kReversingBelowMps) {
      why << ", but reversing: the map does not look where the vehicle goes";
    } else if (!s.map_complete) {
      why << " (incomplete depth map)";
    } else {
      v.state = BrakeState::clear;
      why << ", " << std::lround(v.observed_free * 100) << " % of ROI observed free";
    }
  }
  v.reason = why.str();
  return v;
}

}  // namespace focusdepth
