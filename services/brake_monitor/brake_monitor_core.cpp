#include "brake_monitor/brake_monitor_core.hpp"

#include <cmath>
#include <cstdio>

#include "brake/obstacle_finder.hpp"
#include "brake/stopping_model.hpp"
#include "brake/sweep_range.hpp"
#include "config/config_error.hpp"
#include "optics/focal_sweep_plan.hpp"
#include "optics/optics_params.hpp"

namespace focusdepth {
namespace {

DepthWatchdog::Clock::duration seconds(double s) {
  return std::chrono::duration_cast<DepthWatchdog::Clock::duration>(std::chrono::duration<double>(s));
}

// Seconds from stamp `from_ns` to `to_ns`, negative when `to` is earlier.
double seconds_between(std::uint64_t from_ns, std::uint64_t to_ns) {
  return (static_cast<double>(to_ns) - static_cast<double>(from_ns)) * 1e-9;
}

std::string format_s(double s) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3g s", s);
  return buf;
}

constexpr std::size_t kSweepRangesKept = 32;  // SweepInfo of sweeps whose map may still come

}  // namespace

BrakeMonitorConfig BrakeMonitorConfig::from_yaml(YamlSection& s) {
  BrakeMonitorConfig c;
  c.brake = BrakeParams::from_yaml(s);
  c.depth_deadline_s = s.get<double>("depth_deadline_s", c.depth_deadline_s, {0.01, 60.0});
  c.startup_grace_s = s.get<double>("startup_grace_s", c.startup_grace_s, {0.0, 600.0});
  c.max_capture_age_s = s.get<double>("max_capture_age_s", c.max_capture_age_s, {0.01, 60.0});
  c.min_frames_fraction = s.get<double>("min_frames_fraction", c.min_frames_fraction, {0.0, 1.0});
  c.blind_timeout_s = s.get<double>("blind_timeout_s", c.blind_timeout_s, {0.0, 60.0});
  c.vehicle_timeout_s = s.get<double>("vehicle_timeout_s", c.vehicle_timeout_s, {0.01, 60.0});
  c.min_speed_mps = s.get<double>("min_speed_mps", c.min_speed_mps, {-100.0, 0.0});
  c.max_speed_mps = s.get<double>("max_speed_mps", c.max_speed_mps, {0.0, 150.0});
  c.max_abs_accel_mps2 = s.get<double>("max_abs_accel_mps2", c.max_abs_accel_mps2, {0.1, 100.0});
  c.max_future_stamp_s = s.get<double>("max_future_stamp_s", c.max_future_stamp_s, {0.0, 10.0});
  c.check_period_s = s.get<double>("check_period_s", c.check_period_s, {0.001, 1.0});
  c.health_period_s = s.get<double>("health_period_s", c.health_period_s, {0.05, 60.0});
  c.print_decisions = s.get<bool>("print_decisions", c.print_decisions);
  if (c.check_period_s >= c.depth_deadline_s) s.fail("check_period_s", "must be shorter than depth_deadline_s");
  s.finish();
  return c;
}

BrakeMonitorConfig BrakeMonitorConfig::from_deployment(YamlSection& deployment) {
  YamlSection own = deployment.section("brake_monitor", true);
  BrakeMonitorConfig c = from_yaml(own);
  YamlSection optics = deployment.section("optics");
  YamlSection sweep = deployment.section("sweep");
  c.plan_distances_m = FocalSweepPlan::from_yaml(sweep, TwoLensOptics(OpticsParams::from_yaml(optics))).distances_m();
  return c;
}

BrakeMonitorCore::BrakeMonitorCore(BrakeMonitorConfig config, Instant start)
    : config_(std::move(config)),
      watchdog_(seconds(config_.depth_deadline_s), seconds(config_.startup_grace_s), start.steady),
      plan_range_m_(sweep_visible_range_m(config_.plan_distances_m)),
      last_(fault_verdict("starting: no DepthMap yet")) {}

double BrakeMonitorCore::protected_speed_mps() const {
  return focusdepth::protected_speed_mps(protected_range_m(plan_range_m_, config_.brake), config_.brake.stopping);
}

BrakeVerdict BrakeMonitorCore::record(BrakeVerdict v) {
  if (v.state == BrakeState::brake) latched_ = true;
  if (v.state == BrakeState::fault) {
    ++counters_.faults;
    if (latched_) v.reason += " (BRAKE latched)";
  }
  last_ = v;
  return v;
}

BrakeVerdict BrakeMonitorCore::on_depth_map_refused(const std::string& why) {
  ++counters_.maps_stale;
  return record(fault_verdict(why));
}

std::optional<BrakeVerdict> BrakeMonitorCore::on_vehicle_state(const VehicleStateInput& s, Instant now) {
  const double age_s = seconds_between(s.stamp_ns, now.system_ns);
  char buf[160];
  if (!(s.speed_mps >= config_.min_speed_mps && s.speed_mps <= config_.max_speed_mps)) {
    std::snprintf(buf, sizeof buf, "VehicleState speed %.4g m/s outside [%.4g, %.4g]", s.speed_mps,
                  config_.min_speed_mps, config_.max_speed_mps);
    return on_vehicle_refused(buf, now);
  }
  if (!(std::abs(s.accel_mps2) <= config_.max_abs_accel_mps2)) {
    std::snprintf(buf, sizeof buf, "VehicleState acceleration %.4g m/s2 beyond +-%.4g", s.accel_mps2,
                  config_.max_abs_accel_mps2);
    return on_vehicle_refused(buf, now);
  }
  if (age_s > config_.vehicle_timeout_s) {
    return on_vehicle_refused(
        "VehicleState stamped " + format_s(age_s) + " ago (vehicle_timeout_s " + format_s(config_.vehicle_timeout_s) + ")",
        now);
  }
  if (-age_s > config_.max_future_stamp_s) {
    return on_vehicle_refused("VehicleState stamped " + format_s(-age_s) + " in the future (clocks not synchronised?)",
                              now);
  }
  vehicle_ = s;
  vehicle_ever_ = true;
  vehicle_refused_.clear();
  // Valid while its stamp is younger than the timeout, counted from here on the steady clock.
  vehicle_valid_until_ = now.steady + seconds(config_.vehicle_timeout_s - std::max(0.0, age_s));
  return std::nullopt;
}

std::optional<BrakeVerdict> BrakeMonitorCore::on_vehicle_refused(const std::string& why, Instant now) {
  ++counters_.vehicle_rejected;
  vehicle_.reset();  // an implausible state is no state: the speed is unknown from now on
  const bool repeated = !vehicle_refused_.empty() && last_.state == BrakeState::fault;
  vehicle_refused_ = why;
  if (repeated) return std::nullopt;  // said once; the timer repeats it once per period
  return raise(why, now);
}

BrakeVerdict BrakeMonitorCore::raise(const std::string& why, Instant now) {
  timer_fault_ = why;
  next_fault_repeat_ = now.steady + watchdog_.deadline();
  return record(fault_verdict(why));
}

void BrakeMonitorCore::on_sweep_info(std::uint32_t sweep_id, const std::vector<double>& distances_m) {
  const double range = sweep_visible_range_m(distances_m);
  if (std::isnan(range)) return;
  sweep_ranges_[sweep_id] = range;
  while (sweep_ranges_.size() > kSweepRangesKept) sweep_ranges_.erase(sweep_ranges_.begin());
}

double BrakeMonitorCore::visible_range_m(std::uint32_t sweep_id) const {
  const auto it = sweep_ranges_.find(sweep_id);
  return it != sweep_ranges_.end() ? it->second : plan_range_m_;
}

std::optional<std::string> BrakeMonitorCore::vehicle_unusable(Instant now) const {
  if (!vehicle_refused_.empty()) return vehicle_refused_;
  if (!vehicle_ || now.steady > vehicle_valid_until_) {
    return "no VehicleState within " + format_s(config_.vehicle_timeout_s);
  }
  return std::nullopt;
}

std::optional<std::string> BrakeMonitorCore::map_unusable(const DepthMapInput& map, Instant now) const {
  if (map.frames_used == 0) return std::string("depth map has no frames");
  if (map.depth.empty()) {
    return "depth map has no depth values (from " + std::to_string(map.frames_used) + " of " +
           std::to_string(map.frames_expected) + " planes)";
  }
  if (!map.metric) return std::string("depth map is not metric (no focus distances)");
  const bool counts_agree = map.frames_used + map.missing_planes.size() == map.frames_expected;
  if (!counts_agree || map.complete != map.missing_planes.empty()) {
    return "depth map inconsistent: complete " + std::string(map.complete ? "true" : "false") + ", " +
           std::to_string(map.frames_used) + " of " + std::to_string(map.frames_expected) + " planes, " +
           std::to_string(map.missing_planes.size()) + " missing";
  }
  if (map.frames_used < config_.min_frames_fraction * map.frames_expected) {
    char buf[96];
    std::snprintf(buf, sizeof buf, "depth map from %u of %u planes (min_frames_fraction %.2f)", map.frames_used,
                  map.frames_expected, config_.min_frames_fraction);
    return std::string(buf);
  }
  if (!(map.latency_s >= 0)) return "depth map with negative latency_s " + format_s(map.latency_s);
  // The capture time is the first frame's stamp (stamp_ns - latency_s): what the map shows is that old, however
  // fresh its arrival. In seconds, so that no latency, however large, overflows.
  const double age_s = seconds_between(map.stamp_ns, now.system_ns) + map.latency_s;
  if (age_s > config_.max_capture_age_s) {
    return "depth map captured " + format_s(age_s) + " ago (max_capture_age_s " +
           format_s(config_.max_capture_age_s) + ")";
  }
  if (-seconds_between(map.stamp_ns, now.system_ns) > config_.max_future_stamp_s) {
    return "depth map stamped " + format_s(-seconds_between(map.stamp_ns, now.system_ns)) +
           " in the future (clocks not synchronised?)";
  }
  return std::nullopt;
}

BrakeVerdict BrakeMonitorCore::on_depth_map(const DepthMapInput& map, Instant now) {
  const std::string sweep = "sweep " + std::to_string(map.sweep_id) + ": ";
  if (const auto why = map_unusable(map, now)) return on_depth_map_refused(sweep + *why);
  if (const auto why = vehicle_unusable(now)) return record(fault_verdict(sweep + *why));
  Obstacle obstacle;
  try {
    obstacle = find_nearest_obstacle(map.depth, map.confidence, config_.brake.obstacle);
  } catch (const InputError& e) {
    return on_depth_map_refused(sweep + e.what());
  }
  watchdog_.on_map(now.steady);
  dds_fault_.reset();
  timer_fault_.clear();
  const BrakeSituation situation{vehicle_->speed_mps, map.complete, visible_range_m(map.sweep_id)};
  BrakeVerdict v = decide_brake(obstacle, situation, config_.brake);
  if (v.blind) {
    if (!blind_since_) blind_since_ = now.steady;
    if (now.steady - *blind_since_ >= seconds(config_.blind_timeout_s)) {
      const std::string why = "blind for " + format_s(std::chrono::duration<double>(now.steady - *blind_since_).count());
      BrakeVerdict f = raise(why, now);
      f.reason = sweep + why + ": " + v.reason + (latched_ ? " (BRAKE latched)" : "");
      last_.reason = f.reason;
      return f;
    }
  } else {
    blind_since_.reset();
  }
  // BRAKE latches until the ROI positively shows free space: an obstacle closer than the near plane, or one without
  // texture, leaves no valid depth at all — which is no reason to release the brake; nor is a FAULT in between.
  if (latched_ && v.state != BrakeState::brake) {
    if (v.free_space_seen) {
      latched_ = false;
    } else {
      v.state = BrakeState::brake;
      v.reason = "BRAKE held: no free space seen since (" + v.reason + ")";
    }
  }
  return record(v);
}

std::optional<BrakeVerdict> BrakeMonitorCore::event_fault(const std::string& why, Instant now) {
  ++counters_.dds_events;
  dds_fault_ = why;
  return raise(why, now);
}

std::optional<BrakeVerdict> BrakeMonitorCore::on_depth_deadline_missed(Instant now) {
  return event_fault("DDS: DepthMap deadline " + format_s(config_.depth_deadline_s) + " missed", now);
}

std::optional<BrakeVerdict> BrakeMonitorCore::on_depth_writers_alive(int alive, Instant now) {
  const bool was_alive = writers_alive_;
  writers_alive_ = alive > 0;
  if (alive > 0 || !was_alive) return std::nullopt;
  return event_fault("DDS: DepthMap writer lost liveliness (none alive)", now);
}

std::optional<std::string> BrakeMonitorCore::timer_fault(Instant now) const {
  if (watchdog_.expired(now.steady)) {
    return watchdog_.ever_received() ? "no DepthMap within " + format_s(config_.depth_deadline_s)
                                     : "no first DepthMap within " + format_s(config_.startup_grace_s);
  }
  if (dds_fault_) return dds_fault_;
  // The vehicle's timeout runs from its first state, or from the end of the startup grace.
  if (vehicle_ever_ || now.steady > watchdog_.startup_end()) {
    if (const auto why = vehicle_unusable(now)) return why;
  }
  if (blind_since_ && now.steady - *blind_since_ >= seconds(config_.blind_timeout_s)) {
    return "blind for " + format_s(std::chrono::duration<double>(now.steady - *blind_since_).count());
  }
  return std::nullopt;
}

std::optional<BrakeVerdict> BrakeMonitorCore::on_timer(Instant now) {
  const auto why = timer_fault(now);
  if (!why) {
    timer_fault_.clear();
    return std::nullopt;
  }
  // A FAULT standing (from here, a DDS event or a map) is said again once per period, whatever words the timer or
  // DDS find for it: the depth deadline and the DDS deadline are one condition seen twice.
  if (!timer_fault_.empty() && now.steady < next_fault_repeat_) return std::nullopt;
  timer_fault_ = *why;
  next_fault_repeat_ = now.steady + watchdog_.deadline();
  return record(fault_verdict(*why));
}

std::string describe_decision(const DepthMapInput& map, const BrakeVerdict& v) {
  char buf[640];
  char nearest[32] = "none";
  char ttc[32] = "inf";
  char free[16] = "-";
  if (std::isfinite(v.distance_m)) std::snprintf(nearest, sizeof nearest, "%.2f m", v.distance_m);
  if (std::isfinite(v.ttc_s)) std::snprintf(ttc, sizeof ttc, "%.2f s", v.ttc_s);
  if (std::isfinite(v.observed_free)) std::snprintf(free, sizeof free, "%.0f%%", v.observed_free * 100.0);
  std::snprintf(buf, sizeof buf,
                "sweep %u  frames %u/%u%s  latency %.1f ms  coverage %.1f%%  free %s  nearest %s  ttc %s  %s  (%s)",
                map.sweep_id, map.frames_used, map.frames_expected, map.complete ? "" : " INCOMPLETE",
                map.latency_s * 1e3, map.coverage * 100.0, free, nearest, ttc, to_string(v.state), v.reason.c_str());
  return buf;
}

}  // namespace focusdepth
