#pragma once
// brake_monitor's DDS node: DepthMap + VehicleState → BrakeMonitorCore → BrakeDecision (one line on stdout each,
// when configured); a periodic check raises FAULT as soon as depth is overdue; ServiceHealth heartbeat.
#include <csignal>
#include <cstdint>
#include <memory>
#include <mutex>

#include <focusdepth.h>

#include "brake_monitor_core.hpp"
#include "dds/health_reporter.hpp"
#include "dds/participant.hpp"

namespace focusdepth {

class BrakeMonitorNode {
 public:
  BrakeMonitorNode(const DdsSettings& dds, const BrakeMonitorConfig& config);
  ~BrakeMonitorNode();
  BrakeMonitorNode(const BrakeMonitorNode&) = delete;
  BrakeMonitorNode& operator=(const BrakeMonitorNode&) = delete;

  // Runs the deadline check until `stop` becomes non-zero.
  void spin(const volatile std::sig_atomic_t& stop);

 private:
  void on_depth_map(const msg::DepthMap& map);  // listener threads
  void on_vehicle_state(const msg::VehicleState& state);
  void publish(const BrakeVerdict& verdict, std::uint32_t sweep_id, const std::string& line);  // mutex_ held

  BrakeMonitorConfig config_;
  DdsParticipant participant_;  // first: destroyed last
  std::unique_ptr<Writer<msg::BrakeDecision>> decision_writer_;
  HealthReporter health_;

  std::mutex mutex_;  // guards core_ and last_sweep_
  BrakeMonitorCore core_;
  std::uint32_t last_sweep_ = 0;

  std::unique_ptr<Reader<msg::VehicleState>> vehicle_reader_;  // last: no callback before the rest exists
  std::unique_ptr<Reader<msg::DepthMap>> map_reader_;
};

}  // namespace focusdepth
