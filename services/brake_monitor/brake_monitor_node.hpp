#pragma once
// brake_monitor's DDS node: DepthMap + VehicleState (+ SweepInfo, for each map's far plane) → BrakeMonitorCore →
// BrakeDecision (one line on stdout each, when configured); a periodic check raises FAULT as soon as depth or the
// vehicle state is overdue, and DepthMap's DDS deadline and liveliness events raise it at once; ServiceHealth
// heartbeat with the protected speed and the refusal counters.
#include <csignal>
#include <cstdint>
#include <memory>
#include <mutex>
#include <optional>

#include <focusdepth.h>

#include "brake_monitor/brake_monitor_core.hpp"
#include "dds/health_reporter.hpp"
#include "dds/participant.hpp"
#include "program/watchdog_kicker.hpp"

namespace focusdepth {

class BrakeMonitorNode {
 public:
  BrakeMonitorNode(const DdsSettings& dds, const BrakeMonitorConfig& config);
  ~BrakeMonitorNode();
  BrakeMonitorNode(const BrakeMonitorNode&) = delete;
  BrakeMonitorNode& operator=(const BrakeMonitorNode&) = delete;

  // Runs the deadline check until `stop` becomes non-zero; every pass tells `watchdog` it is alive (systemd's
  // WatchdogSec: a pass that hangs, e.g. on mutex_ held by a stuck listener, stops the kicks).
  void spin(const volatile std::sig_atomic_t& stop, WatchdogKicker& watchdog);
  double protected_speed_mps() const { return protected_speed_mps_; }

 private:
  void on_depth_map(const msg::DepthMap& map);  // listener threads
  void on_vehicle_state(const msg::VehicleState& state);
  void on_sweep_info(const msg::SweepInfo& info);
  void on_depth_event(const std::optional<BrakeVerdict>& fault);          // mutex_ held
  void publish(const BrakeVerdict& verdict, std::uint32_t sweep_id, const std::string& line);  // mutex_ held
  void publish_fault(const BrakeVerdict& fault);                            // mutex_ held
  void update_counters();                                                   // mutex_ held

  BrakeMonitorConfig config_;
  DdsParticipant participant_;  // first: destroyed last
  std::unique_ptr<Writer<msg::BrakeDecision>> decision_writer_;
  HealthReporter health_;

  std::mutex mutex_;  // guards core_ and last_sweep_
  BrakeMonitorCore core_;
  const double protected_speed_mps_;
  std::uint32_t last_sweep_ = 0;

  // Last: no callback before the rest exists.
  std::unique_ptr<Reader<msg::SweepInfo>> sweep_reader_;
  std::unique_ptr<Reader<msg::VehicleState>> vehicle_reader_;
  std::unique_ptr<Reader<msg::DepthMap>> map_reader_;
};

}  // namespace focusdepth
