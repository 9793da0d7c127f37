#include "depth_fit/depth_fit_inputs.hpp"

#include <algorithm>
#include <limits>

#include <focusdepth.h>

#include "config/config_error.hpp"

namespace focusdepth {
namespace {

// A count beyond int is as wrong as any other out of the plan's range: keep it out of range, not wrapped.
int saturated(std::uint32_t v) {
  return static_cast<int>(std::min<std::uint32_t>(v, static_cast<std::uint32_t>(std::numeric_limits<int>::max())));
}

}  // namespace

SweepPlanInfo sweep_plan_from_sample(const msg::SweepInfo& info) {
  return SweepPlanInfo{info.sweep_id(), saturated(info.plane_count()), info.distance_m()};
}

PlaneMeasure plane_measure_from_sample(const msg::FocusMeasure& m) {
  PlaneMeasure pm;
  plane_measure_from_sample(m, pm);
  return pm;
}

void plane_measure_from_sample(const msg::FocusMeasure& m, PlaneMeasure& pm) {
  if (static_cast<std::uint64_t>(m.width()) * m.height() != m.values().size() || m.values().empty()) {
    throw InputError("sweep " + std::to_string(m.sweep_id()) + " plane " + std::to_string(m.plane_index()) +
                     ": FocusMeasure of " + std::to_string(m.width()) + "x" + std::to_string(m.height()) +
                     " carries " + std::to_string(m.values().size()) + " values");
  }
  pm.sweep_id = m.sweep_id();
  pm.plane_index = saturated(m.plane_index());
  cv::Mat(static_cast<int>(m.height()), static_cast<int>(m.width()), CV_32F, const_cast<float*>(m.values().data()))
      .copyTo(pm.fm);
  pm.frame_stamp_ns = m.frame_stamp_ns();
  pm.stride = std::max(1, saturated(m.stride()));  // 0 (unset) reads as 1: only the breathing centre uses it
}

}  // namespace focusdepth
