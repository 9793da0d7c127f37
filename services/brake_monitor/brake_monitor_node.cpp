#include "brake_monitor/brake_monitor_node.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <thread>

#include "brake_monitor/brake_monitor_inputs.hpp"
#include "dds/stamp.hpp"

namespace focusdepth {
namespace {

constexpr const char* kService = "brake_monitor";

msg::BrakeState to_msg(BrakeState s) {
  switch (s) {
    case BrakeState::clear: return msg::CLEAR;
    case BrakeState::warn: return msg::WARN;
    case BrakeState::brake: return msg::BRAKE;
    case BrakeState::fault: return msg::FAULT;
  }
  return msg::FAULT;
}

Instant now() { return {BrakeMonitorCore::Clock::now(), stamp_now_ns()}; }

std::chrono::milliseconds to_ms(double s) { return std::chrono::milliseconds(static_cast<long long>(std::ceil(s * 1e3))); }

}  // namespace

BrakeMonitorNode::BrakeMonitorNode(const DdsSettings& dds, const BrakeMonitorConfig& config)
    : config_(config),
      participant_(dds, kService),
      decision_writer_(participant_.make_writer<msg::BrakeDecision>()),
      health_(participant_, kService, 0, std::chrono::milliseconds(static_cast<int>(config.health_period_s * 1000))),
      core_(config, now()),
      protected_speed_mps_(core_.protected_speed_mps()) {
  {
    std::lock_guard lock(mutex_);
    update_counters();
    publish(core_.last_verdict(), 0, std::string("FAULT  (") + core_.last_verdict().reason + ")");
  }
  sweep_reader_ = participant_.make_reader<msg::SweepInfo>([this](const msg::SweepInfo& s) { on_sweep_info(s); });
  vehicle_reader_ =
      participant_.make_reader<msg::VehicleState>([this](const msg::VehicleState& v) { on_vehicle_state(v); });
  ReaderOptions map_options;
  // The reader asks for what the core tolerates (no shorter than the topic's offered deadline, so it matches), and
  // hears DDS say so as well as its own timer.
  map_options.deadline = std::max(to_ms(config.depth_deadline_s), std::chrono::milliseconds(topic::kDepthMap.deadline_ms));
  map_options.on_deadline_missed = [this] {
    std::lock_guard lock(mutex_);
    on_depth_event(core_.on_depth_deadline_missed(now()));
  };
  map_options.on_liveliness_changed = [this](int alive) {
    std::lock_guard lock(mutex_);
    on_depth_event(core_.on_depth_writers_alive(alive, now()));
  };
  map_reader_ = participant_.make_reader<msg::DepthMap>([this](const msg::DepthMap& m) { on_depth_map(m); },
                                                        std::move(map_options));
  health_.set_state(msg::HEALTH_OK);
}

BrakeMonitorNode::~BrakeMonitorNode() {
  map_reader_.reset();
  vehicle_reader_.reset();
  sweep_reader_.reset();
}

void BrakeMonitorNode::on_sweep_info(const msg::SweepInfo& info) {
  std::lock_guard lock(mutex_);
  core_.on_sweep_info(info.sweep_id(), std::vector<double>(info.distance_m().begin(), info.distance_m().end()));
}

void BrakeMonitorNode::on_vehicle_state(const msg::VehicleState& state) {
  std::lock_guard lock(mutex_);
  std::optional<BrakeVerdict> fault;
  try {
    fault = core_.on_vehicle_state(to_vehicle_state_input(state), now());
  } catch (const InputError& e) {
    fault = core_.on_vehicle_refused(e.what(), now());
  }
  if (fault) {
    health_.error(fault->reason);
    publish_fault(*fault);
  }
}

void BrakeMonitorNode::on_depth_event(const std::optional<BrakeVerdict>& fault) {
  if (fault) publish_fault(*fault);
}

void BrakeMonitorNode::on_depth_map(const msg::DepthMap& map) {
  std::lock_guard lock(mutex_);
  health_.count_received();
  DepthMapInput in;
  BrakeVerdict verdict;
  try {
    in = to_depth_map_input(map);
    verdict = core_.on_depth_map(in, now());
  } catch (const InputError& e) {
    health_.error(e.what());
    verdict = core_.on_depth_map_refused(e.what());
  }
  last_sweep_ = map.sweep_id();
  publish(verdict, map.sweep_id(), describe_decision(in, verdict));
}

void BrakeMonitorNode::update_counters() {
  const BrakeMonitorCounters& c = core_.counters();
  // Millimetres per second: ServiceHealth counters are integers.
  health_.set_counter("protected_speed_mmps", static_cast<std::uint64_t>(std::lround(protected_speed_mps_ * 1e3)));
  health_.set_counter("faults", c.faults);
  health_.set_counter("maps_stale", c.maps_stale);
  health_.set_counter("vehicle_rejected", c.vehicle_rejected);
  health_.set_counter("dds_depth_events", c.dds_events);
  health_.set_counter("brake_latched", core_.brake_latched() ? 1 : 0);
}

void BrakeMonitorNode::publish_fault(const BrakeVerdict& fault) {
  publish(fault, last_sweep_,
          std::string("after sweep ") + std::to_string(last_sweep_) + "  FAULT  (" + fault.reason + ")");
}

void BrakeMonitorNode::publish(const BrakeVerdict& v, std::uint32_t sweep_id, const std::string& line) {
  msg::BrakeDecision d;
  d.stamp_ns(stamp_now_ns());
  d.sweep_id(sweep_id);
  d.state(to_msg(v.state));
  d.reason(v.reason.substr(0, 160));
  d.distance_m(v.distance_m);
  d.ttc_s(v.ttc_s);
  if (decision_writer_->publish(d)) {
    health_.count_published();
  } else {
    health_.error("BrakeDecision not accepted by DDS");
  }
  update_counters();
  if (config_.print_decisions) {
    std::printf("%s\n", line.c_str());
    std::fflush(stdout);
  }
}

void BrakeMonitorNode::spin(const volatile std::sig_atomic_t& stop, WatchdogKicker& watchdog) {
  using Clock = BrakeMonitorCore::Clock;
  const auto period =
      std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(config_.check_period_s));
  Clock::time_point next = Clock::now();
  while (stop == 0) {
    {
      std::lock_guard lock(mutex_);
      if (const auto fault = core_.on_timer(now())) publish_fault(*fault);
    }
    // The kick comes from this evaluation loop, after a pass through the core under the mutex the listeners take:
    // while the deadline checks run, systemd hears of it; when they stop (a deadlock on mutex_, a listener stuck
    // in the core, SIGSTOP), it does not, and restarts the service after WatchdogSec. A separate kicking thread
    // would keep a hung decision-maker alive.
    watchdog.alive();
    next += period;
    std::this_thread::sleep_until(next);
  }
}

}  // namespace focusdepth
