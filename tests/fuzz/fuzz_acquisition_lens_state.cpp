// acquisition's input LensState, as a sequence (fuzz_support.hpp's records): kind 0 a LensState's CDR, converted as
// the node does (acquisition_inputs) and given to both the stepped core (a 3-plane sweep in progress) and the
// continuous link (a triangle requested); 1 the clock moving on by data[0] × 20 ms (timeouts, resends); 2 lens
// health (data[0] odd: ok).
#include <focusdepth.h>

#include "acquisition/acquisition_inputs.hpp"
#include "fuzz_support.hpp"
#include "optics/two_lens_optics.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace focusdepth;
  static const FocalSweepPlan plan = FocalSweepPlan::uniform_diopters(TwoLensOptics(OpticsParams{}), 0.5, 5.0, 3);
  AcquisitionParams params;
  params.min_workers = 0;
  AcquisitionCore core(params, plan);
  ContinuousLink link(100, 1);
  auto now = AcquisitionCore::Clock::time_point{} + std::chrono::hours(1);
  core.start(now);
  link.start(now);
  fuzz::Records records(data, size);
  fuzz::Record r;
  while (records.next(r)) {
    switch (r.kind % 3) {
      case 0: {
        msg::LensState s;
        if (!fuzz::deserialize_sample(r.data, r.size, s)) break;
        core.on_lens_state(lens_reply_from_sample(s), now);
        link.on_lens_state(triangle_state_from_sample(s), now);
        break;
      }
      case 1:
        now += std::chrono::milliseconds(20) * (r.size > 0 ? r.data[0] : 1);
        core.tick(now);
        link.tick(now);
        break;
      default: {
        const bool ok = r.size > 0 && (r.data[0] & 1);
        core.on_lens_health(ok, ok ? "" : "lens lost", now);
        link.on_lens_health(ok, ok ? "" : "lens lost", now);
      }
    }
    if (link.wave()) (void)link.wave()->power_at(1.0);
  }
  core.stop(now);
  return 0;
}
