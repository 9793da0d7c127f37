// depth_fit's inputs, as a sequence (fuzz_support.hpp's records): kind 0 a SweepInfo's CDR, 1 a FocusMeasure's CDR,
// each through the service's own conversion (depth_fit_inputs) into DepthFitCore; 2 the clock moving on by
// data[0] × 50 ms (timeouts). Then a flush, as at shutdown. The core keeps its sweeps across records, so
// out-of-order planes, repeats, late measures and evictions are all reached.
#include <focusdepth.h>

#include "depth_fit/depth_fit_inputs.hpp"
#include "fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace focusdepth;
  DepthFitConfig config;
  config.optics = OpticsParams{};
  config.max_sweeps_in_flight = 3;
  config.max_pending_measures = 16;
  // Budgets of a few of the seeds' 8×6 maps, so that refusals are reached and their bookkeeping checked.
  config.max_sweep_bytes = 4 * 48 * sizeof(float);
  config.max_held_bytes = 6 * 48 * sizeof(float);
  DepthFitCore core(config);
  auto now = DepthFitCore::Clock::time_point{};
  fuzz::Records records(data, size);
  fuzz::Record r;
  while (records.next(r)) {
    switch (r.kind % 3) {
      case 0: {
        msg::SweepInfo info;
        if (!fuzz::deserialize_sample(r.data, r.size, info)) break;
        fuzz::refuse_or_accept([&] { core.on_sweep_info(sweep_plan_from_sample(info), now); });
        break;
      }
      case 1: {
        msg::FocusMeasure m;
        if (!fuzz::deserialize_sample(r.data, r.size, m)) break;
        fuzz::refuse_or_accept([&] { core.on_measure(plane_measure_from_sample(m), now); });
        break;
      }
      default:
        now += std::chrono::milliseconds(50) * (r.size > 0 ? r.data[0] : 1);
        core.on_timer(now);
    }
  }
  core.flush();
  // Everything finished: the budgets' count must be back to nothing, or it leaks and refuses forever.
  if (core.held_bytes() != 0) __builtin_trap();
  return 0;
}
