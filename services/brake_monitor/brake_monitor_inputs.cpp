#include "brake_monitor/brake_monitor_inputs.hpp"

#include <cmath>
#include <string>

#include "config/config_error.hpp"

namespace focusdepth {
namespace {

void require_finite(double v, const std::string& where, const char* field) {
  if (!std::isfinite(v)) throw InputError(where + field + " is " + std::to_string(v) + ", not a finite number");
}

}  // namespace

DepthMapInput to_depth_map_input(const msg::DepthMap& m) {
  const std::string where = "sweep " + std::to_string(m.sweep_id()) + ": DepthMap ";
  const std::uint64_t cells = static_cast<std::uint64_t>(m.width()) * m.height();
  if (m.depth().size() != cells || (!m.confidence().empty() && m.confidence().size() != cells)) {
    throw InputError(where + "of " + std::to_string(m.width()) + "x" + std::to_string(m.height()) + " carries " +
                     std::to_string(m.depth().size()) + " depths and " + std::to_string(m.confidence().size()) +
                     " confidences");
  }
  require_finite(m.coverage(), where, "coverage");
  require_finite(m.latency_s(), where, "latency_s");
  DepthMapInput in;
  in.sweep_id = m.sweep_id();
  if (cells > 0) {
    // Views into the sample: the core reads them before the callback returns.
    in.depth = cv::Mat(static_cast<int>(m.height()), static_cast<int>(m.width()), CV_32F,
                       const_cast<float*>(m.depth().data()));
    if (!m.confidence().empty()) {
      in.confidence = cv::Mat(static_cast<int>(m.height()), static_cast<int>(m.width()), CV_32F,
                              const_cast<float*>(m.confidence().data()));
    }
  }
  in.stamp_ns = m.stamp_ns();
  in.metric = m.metric();
  in.complete = m.complete();
  in.frames_used = m.frames_used();
  in.frames_expected = m.frames_expected();
  in.coverage = m.coverage();
  in.latency_s = m.latency_s();
  in.missing_planes.assign(m.missing_planes().begin(), m.missing_planes().end());
  return in;
}

VehicleStateInput to_vehicle_state_input(const msg::VehicleState& m) {
  require_finite(m.speed_mps(), "VehicleState ", "speed_mps");
  require_finite(m.accel_mps2(), "VehicleState ", "accel_mps2");
  return {m.stamp_ns(), m.speed_mps(), m.accel_mps2()};
}

}  // namespace focusdepth
