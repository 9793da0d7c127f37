#include "acquisition/acquisition_inputs.hpp"

#include <focusdepth.h>

namespace focusdepth {

LensReply lens_reply_from_sample(const msg::LensState& s) {
  return {s.sweep_id(), s.plane_index(), s.status() == msg::LENS_OK, s.settled(), s.applied_power_dpt(),
          std::string(s.message().c_str())};
}

TriangleState triangle_state_from_sample(const msg::LensState& s) {
  return TriangleState{s.sweep_id(), s.status() == msg::LENS_OK, s.drive() == msg::LENS_DRIVE_TRIANGLE,
                       s.message().c_str(), s.wave_origin_ns(), s.low_dpt(), s.high_dpt(), s.period_s()};
}

}  // namespace focusdepth
