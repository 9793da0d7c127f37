#pragma once
// brake_monitor's pure core: the latest vehicle state, the depth deadline, the staleness rules, and the decision per
// depth map. Both clocks are injected (Instant): the steady clock for deadlines measured here, the system clock for
// the ages of the samples' stamps. The node calls on_timer() from a periodic timer so FAULT is raised when a deadline
// passes, not when (or if) the next sample comes.
#include <chrono>
#include <cstdint>
#include <map>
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
  double depth_deadline_s = 1.5;     // a usable DepthMap at least this often, else FAULT (also the DDS deadline the
                                     // reader requests)
  double startup_grace_s = 10.0;     // first DepthMap due this long after start
  double max_capture_age_s = 2.0;    // a map whose first frame was taken longer ago is stale: FAULT
  double min_frames_fraction = 0.75; // a map made from fewer of its sweep's planes is stale: FAULT
  double blind_timeout_s = 1.0;      // blind (WARN "blind") this long without a break: FAULT
  double vehicle_timeout_s = 1.0;    // a VehicleState at least this often and no older than this, else FAULT
  double min_speed_mps = -15.0;      // plausible VehicleState; outside → FAULT (counted)
  double max_speed_mps = 70.0;
  double max_abs_accel_mps2 = 20.0;
  double max_future_stamp_s = 0.1;   // a stamp this far ahead of our clock is wrong (clocks not synchronised)
  double check_period_s = 0.02;      // timer period of the deadline checks
  double health_period_s = 1.0;
  bool print_decisions = true;       // one line per decision on stdout (the demo's output)
  // The deployment's sweep plan (from_deployment): its visible range until a map's own SweepInfo says otherwise.
  std::vector<double> plan_distances_m;
  // The `brake_monitor:` section; calls finish().
  static BrakeMonitorConfig from_yaml(YamlSection& section);
  // The `brake_monitor:` section, and the planes of the `sweep:` plan through the `optics:` (as acquisition reads
  // them) for the protected speed.
  static BrakeMonitorConfig from_deployment(YamlSection& deployment);
};

// What the core needs of a DepthMap sample (brake_monitor_inputs.hpp makes it from one).
struct DepthMapInput {
  std::uint32_t sweep_id = 0;
  std::uint64_t stamp_ns = 0;        // when the map was made (system clock)
  cv::Mat depth;                     // CV_32F metres; NaN unknown, +inf beyond the sweep
  cv::Mat confidence;                // CV_32F or empty
  bool metric = false;
  bool complete = false;
  std::uint32_t frames_used = 0;
  std::uint32_t frames_expected = 0;
  double coverage = 0;
  double latency_s = 0;              // first frame's stamp -> stamp_ns
  std::vector<std::uint32_t> missing_planes;
};

struct VehicleStateInput {
  std::uint64_t stamp_ns = 0;
  double speed_mps = 0;
  double accel_mps2 = 0;
};

// Both clocks at one moment.
struct Instant {
  DepthWatchdog::Clock::time_point steady{};
  std::uint64_t system_ns = 0;       // ns since the Unix epoch, as the samples' stamps
};

struct BrakeMonitorCounters {
  std::uint64_t faults = 0;            // FAULT verdicts
  std::uint64_t maps_stale = 0;        // maps refused: old capture, too few planes, inconsistent, not metric
  std::uint64_t vehicle_rejected = 0;  // VehicleState out of range, old or from the future
  std::uint64_t dds_events = 0;        // DepthMap deadline missed / liveliness lost
};

class BrakeMonitorCore {
 public:
  using Clock = DepthWatchdog::Clock;
  BrakeMonitorCore(BrakeMonitorConfig config, Instant start);

  // A usable state replaces the speed; an implausible or old one makes the speed unknown at once and returns FAULT.
  std::optional<BrakeVerdict> on_vehicle_state(const VehicleStateInput& state, Instant now);
  // A VehicleState sample that could not be read (brake_monitor_inputs.hpp): the same as an implausible one.
  std::optional<BrakeVerdict> on_vehicle_refused(const std::string& why, Instant now);
  // The planes of a sweep (its SweepInfo): the map of that sweep is judged by its own far plane.
  void on_sweep_info(std::uint32_t sweep_id, const std::vector<double>& distances_m);

  // The decision for this map. A map that cannot be judged (not metric, no frames, malformed, stale, too few planes,
  // inconsistent) gives FAULT and does not count as fresh depth; neither does a map while the vehicle state is
  // unknown or stale. A BRAKE is held (latched) through FAULTs and blind maps until free space is observed.
  BrakeVerdict on_depth_map(const DepthMapInput& map, Instant now);
  // A DepthMap sample that could not be read: FAULT, counted in maps_stale; the depth deadline is not re-armed.
  BrakeVerdict on_depth_map_refused(const std::string& why);

  // DDS told the DepthMap reader that its deadline passed, or how many writers are alive now: FAULT at once
  // (deadline; no writer alive), returned for publishing.
  std::optional<BrakeVerdict> on_depth_deadline_missed(Instant now);
  std::optional<BrakeVerdict> on_depth_writers_alive(int alive, Instant now);

  // FAULT when the depth deadline or the vehicle timeout has passed, blindness lasted blind_timeout_s, or a DDS event
  // stands: returned at the transition and then once per depth deadline period while it lasts, so a late subscriber
  // hears it too; nothing otherwise.
  std::optional<BrakeVerdict> on_timer(Instant now);

  BrakeState state() const { return last_.state; }
  const BrakeVerdict& last_verdict() const { return last_; }
  const BrakeMonitorConfig& config() const { return config_; }
  const BrakeMonitorCounters& counters() const { return counters_; }
  std::uint64_t faults() const { return counters_.faults; }
  bool brake_latched() const { return latched_; }
  // The largest speed the deployment's sweep plan protects (stopping distance within its visible range).
  double protected_speed_mps() const;

 private:
  BrakeVerdict record(BrakeVerdict v);
  BrakeVerdict raise(const std::string& why, Instant now);  // a FAULT the timer then repeats while it stands
  std::optional<std::string> map_unusable(const DepthMapInput& map, Instant now) const;
  std::optional<std::string> vehicle_unusable(Instant now) const;
  std::optional<std::string> timer_fault(Instant now) const;
  std::optional<BrakeVerdict> event_fault(const std::string& why, Instant now);
  double visible_range_m(std::uint32_t sweep_id) const;

  BrakeMonitorConfig config_;
  DepthWatchdog watchdog_;
  std::optional<VehicleStateInput> vehicle_;
  bool vehicle_ever_ = false;
  Clock::time_point vehicle_valid_until_{};  // steady: arrival + what was left of vehicle_timeout_s at arrival
  std::string vehicle_refused_;               // why the last VehicleState was refused (speed unknown since)
  std::map<std::uint32_t, double> sweep_ranges_;  // sweep_id → visible range, the newest few
  double plan_range_m_;
  BrakeVerdict last_;
  bool latched_ = false;
  std::optional<Clock::time_point> blind_since_;
  std::optional<std::string> dds_fault_;      // a DDS event, until the next usable map
  bool writers_alive_ = false;
  Clock::time_point next_fault_repeat_{};
  std::string timer_fault_;                   // the FAULT the timer last raised; empty when none stands
  BrakeMonitorCounters counters_;
};

// "sweep 12  frames 30/30  age 45.1 ms  coverage 62.0%  free 80%  nearest 4.23 m  ttc 1.05 s  BRAKE  (reason)"
std::string describe_decision(const DepthMapInput& map, const BrakeVerdict& v);

}  // namespace focusdepth
