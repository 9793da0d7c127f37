// brake_monitor's inputs, as a sequence (fuzz_support.hpp's records): kind 0 a DepthMap's CDR, 1 a VehicleState's,
// 2 a SweepInfo's, each through the service's own conversion (brake_monitor_inputs) into BrakeMonitorCore; 3 the
// clocks moving on by data[0] × 20 ms (deadlines, blindness), then the timer; 4 a DDS event on the DepthMap reader
// (deadline missed, or data[0] / 2 % 3 writers alive). The one thing checked beyond "no crash": the core never
// says CLEAR on an incomplete map, nor while its BRAKE latch holds.
#include <focusdepth.h>

#include "brake_monitor/brake_monitor_inputs.hpp"
#include "fuzz_support.hpp"

namespace {

constexpr std::uint64_t kStartNs = 1797142200000000000ull;  // the seeds' stamps

void check(const focusdepth::BrakeMonitorCore& core, const focusdepth::BrakeVerdict& v) {
  if (v.state == focusdepth::BrakeState::clear && core.brake_latched()) __builtin_trap();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace focusdepth;
  BrakeMonitorConfig config;
  config.brake.obstacle.min_pixels = 4;  // the seeds' maps are 8×6: obstacles must be reachable
  Instant now{BrakeMonitorCore::Clock::time_point{}, kStartNs};
  BrakeMonitorCore core(config, now);
  fuzz::Records records(data, size);
  fuzz::Record r;
  while (records.next(r)) {
    switch (r.kind % 5) {
      case 0: {
        msg::DepthMap m;
        if (!fuzz::deserialize_sample(r.data, r.size, m)) break;
        BrakeVerdict v;
        bool complete = false;
        try {
          const DepthMapInput in = to_depth_map_input(m);
          complete = in.complete;
          v = core.on_depth_map(in, now);
        } catch (const InputError& e) {
          v = core.on_depth_map_refused(e.what());
        }
        if (v.state == BrakeState::clear && !complete) __builtin_trap();
        check(core, v);
        break;
      }
      case 1: {
        msg::VehicleState s;
        if (!fuzz::deserialize_sample(r.data, r.size, s)) break;
        std::optional<BrakeVerdict> v;
        try {
          v = core.on_vehicle_state(to_vehicle_state_input(s), now);
        } catch (const InputError& e) {
          v = core.on_vehicle_refused(e.what(), now);
        }
        if (v) check(core, *v);
        break;
      }
      case 2: {
        msg::SweepInfo s;
        if (!fuzz::deserialize_sample(r.data, r.size, s)) break;
        core.on_sweep_info(s.sweep_id(), std::vector<double>(s.distance_m().begin(), s.distance_m().end()));
        break;
      }
      case 3: {
        const auto step = std::chrono::milliseconds(20) * (r.size > 0 ? r.data[0] : 1);
        now.steady += step;
        now.system_ns += static_cast<std::uint64_t>(std::chrono::nanoseconds(step).count());
        if (const auto v = core.on_timer(now)) check(core, *v);
        break;
      }
      default: {
        const int byte = r.size > 0 ? r.data[0] : 0;
        const auto v = (byte & 1) ? core.on_depth_deadline_missed(now) : core.on_depth_writers_alive(byte / 2 % 3, now);
        if (v) check(core, *v);
      }
    }
  }
  return 0;
}
