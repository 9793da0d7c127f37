#pragma once
// brake_monitor's pure core: the latest vehicle speed, the depth deadline, and the decision per depth map.
// Time is injected; the node calls on_timer() from a periodic timer so FAULT is raised when the deadline passes.
#include <chrono>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "brake/brake_decision.hpp"
#include "brake/brake_params.hpp"
#include "brake/depth_watchdog.hpp"
#include "config/yaml_section.hpp"

namespace focusdepth {

struct BrakeMonitorConfig {
  BrakeParams brake;                 // the decision's keys, flat in the section (see BrakeParams::from_yaml)
  double depth_deadline_s = 1.5;     // a DepthMap at least this often, else FAULT
  double startup_grace_s = 10.0;     // first DepthMap due this long after start
  double vehicle_timeout_s = 1.0;    // a VehicleState at least this often, else FAULT (speed unknown)
  double check_period_s = 0.02;      // timer period of the deadline check
  double health_period_s = 1.0;
  bool print_decisions = true;       // one line per decision on stdout (the demo's output)
  // The `brake_monitor:` section; calls finish().
  static BrakeMonitorConfig from_yaml(YamlSection& section);
};

// What the core needs of a DepthMap sample.
struct DepthMapInput {
  std::uint32_t sweep_id = 0;
  cv::Mat depth;                     // CV_32F, NaN unknown
  cv::Mat confidence;                // CV_32F or empty
  bool metric = false;
  bool complete = false;
  int frames_used = 0;
  int frames_expected = 0;
  double coverage = 0;
  double latency_s = 0;
  std::vector<std::uint32_t> missing_planes;
};

class BrakeMonitorCore {
 public:
  using Clock = DepthWatchdog::Clock;
  BrakeMonitorCore(BrakeMonitorConfig config, Clock::time_point start);

  void on_vehicle_state(double speed_mps, Clock::time_point now);

  // The decision for this map. A map that cannot be judged (not metric, no frames, malformed) gives FAULT and does
  // not count as fresh depth; neither does a map while the vehicle speed is stale (FAULT, speed unknown). A BRAKE
  // is held while the vehicle moves and the ROI has fewer than min_pixels valid depths (no evidence of free space).
  BrakeVerdict on_depth_map(const DepthMapInput& map, Clock::time_point now);

  // FAULT when the depth deadline has passed: returned at the transition and then once per deadline period while
  // depth stays missing, so a late subscriber hears it too; nothing otherwise.
  std::optional<BrakeVerdict> on_timer(Clock::time_point now);

  BrakeState state() const { return last_.state; }
  const BrakeVerdict& last_verdict() const { return last_; }
  const BrakeMonitorConfig& config() const { return config_; }
  std::uint64_t faults() const { return faults_; }

 private:
  BrakeVerdict record(BrakeVerdict v);

  BrakeMonitorConfig config_;
  DepthWatchdog watchdog_;
  std::optional<double> speed_mps_;
  Clock::time_point speed_at_{};
  BrakeVerdict last_;
  Clock::time_point next_fault_repeat_{};
  bool stale_fault_ = false;
  std::uint64_t faults_ = 0;
};

// "sweep 12  frames 30/30  latency 45.1 ms  coverage 62.0%  nearest 4.23 m  ttc 1.05 s  BRAKE  (reason)"
std::string describe_decision(const DepthMapInput& map, const BrakeVerdict& v);

}  // namespace focusdepth
