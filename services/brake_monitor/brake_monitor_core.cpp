#include "brake_monitor_core.hpp"

#include <cmath>
#include <cstdio>

#include "brake/obstacle_finder.hpp"
#include "config/config_error.hpp"

namespace focusdepth {
namespace {

DepthWatchdog::Clock::duration seconds(double s) {
  return std::chrono::duration_cast<DepthWatchdog::Clock::duration>(std::chrono::duration<double>(s));
}

}  // namespace

BrakeMonitorConfig BrakeMonitorConfig::from_yaml(YamlSection& s) {
  BrakeMonitorConfig c;
  c.brake = BrakeParams::from_yaml(s);
  c.depth_deadline_s = s.get<double>("depth_deadline_s", c.depth_deadline_s, {0.01, 60.0});
  c.startup_grace_s = s.get<double>("startup_grace_s", c.startup_grace_s, {0.0, 600.0});
  c.vehicle_timeout_s = s.get<double>("vehicle_timeout_s", c.vehicle_timeout_s, {0.01, 60.0});
  c.check_period_s = s.get<double>("check_period_s", c.check_period_s, {0.001, 1.0});
  c.health_period_s = s.get<double>("health_period_s", c.health_period_s, {0.05, 60.0});
  c.print_decisions = s.get<bool>("print_decisions", c.print_decisions);
  if (c.check_period_s >= c.depth_deadline_s) s.fail("check_period_s", "must be shorter than depth_deadline_s");
  s.finish();
  return c;
}

BrakeMonitorCore::BrakeMonitorCore(BrakeMonitorConfig config, Clock::time_point start)
    : config_(std::move(config)),
      watchdog_(seconds(config_.depth_deadline_s), seconds(config_.startup_grace_s), start),
      last_(fault_verdict("starting: no DepthMap yet")) {}

void BrakeMonitorCore::on_vehicle_state(double speed_mps, Clock::time_point now) {
  if (!std::isfinite(speed_mps)) return;  // an unusable speed is the same as none: it goes stale
  speed_mps_ = speed_mps;
  speed_at_ = now;
}

BrakeVerdict BrakeMonitorCore::record(BrakeVerdict v) {
  if (v.state == BrakeState::fault) ++faults_;
  last_ = v;
  return v;
}

BrakeVerdict BrakeMonitorCore::on_depth_map(const DepthMapInput& map, Clock::time_point now) {
  const std::string sweep = "sweep " + std::to_string(map.sweep_id) + ": ";
  if (map.frames_used <= 0 || map.depth.empty()) return record(fault_verdict(sweep + "depth map has no frames"));
  if (!map.metric) return record(fault_verdict(sweep + "depth map is not metric (no focus distances)"));
  if (!speed_mps_ || now - speed_at_ > seconds(config_.vehicle_timeout_s)) {
    return record(fault_verdict(sweep + "no VehicleState within " + std::to_string(config_.vehicle_timeout_s) + " s"));
  }
  Obstacle obstacle;
  try {
    obstacle = find_nearest_obstacle(map.depth, map.confidence, config_.brake.obstacle);
  } catch (const InputError& e) {
    return record(fault_verdict(sweep + e.what()));
  }
  watchdog_.on_map(now);
  stale_fault_ = false;
  BrakeVerdict v = decide_brake(obstacle, *speed_mps_, map.complete, config_.brake);
  // BRAKE latches while the vehicle moves until the ROI positively shows free space: an obstacle closer than the
  // near plane, or one without texture, leaves no valid depth at all — which is no reason to release the brake.
  if (last_.state == BrakeState::brake && v.state != BrakeState::brake && *speed_mps_ > 0 &&
      obstacle.valid_pixels < config_.brake.obstacle.min_pixels) {
    v.state = BrakeState::brake;
    v.reason = "BRAKE held: no evidence of free space (" + std::to_string(obstacle.valid_pixels) + " valid px in ROI)";
  }
  return record(v);
}

std::optional<BrakeVerdict> BrakeMonitorCore::on_timer(Clock::time_point now) {
  if (!watchdog_.expired(now)) return std::nullopt;
  if (stale_fault_ && now < next_fault_repeat_) return std::nullopt;
  stale_fault_ = true;
  next_fault_repeat_ = now + watchdog_.deadline();
  const std::string what = watchdog_.ever_received() ? "no DepthMap within " : "no first DepthMap within ";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3g s",
                watchdog_.ever_received() ? config_.depth_deadline_s : config_.startup_grace_s);
  return record(fault_verdict(what + buf));
}

std::string describe_decision(const DepthMapInput& map, const BrakeVerdict& v) {
  char buf[512];
  char nearest[32] = "none";
  char ttc[32] = "inf";
  if (std::isfinite(v.distance_m)) std::snprintf(nearest, sizeof nearest, "%.2f m", v.distance_m);
  if (std::isfinite(v.ttc_s)) std::snprintf(ttc, sizeof ttc, "%.2f s", v.ttc_s);
  std::snprintf(buf, sizeof buf, "sweep %u  frames %d/%d%s  latency %.1f ms  coverage %.1f%%  nearest %s  ttc %s  %s  (%s)",
                map.sweep_id, map.frames_used, map.frames_expected, map.complete ? "" : " INCOMPLETE",
                map.latency_s * 1e3, map.coverage * 100.0, nearest, ttc, to_string(v.state), v.reason.c_str());
  return buf;
}

}  // namespace focusdepth
