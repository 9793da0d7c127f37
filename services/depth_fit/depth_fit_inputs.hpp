#pragma once
// depth_fit's network samples as its core takes them: a SweepInfo or FocusMeasure received over DDS, checked and
// reduced to the core's plain types. Apart from the node so that the fuzz targets (tests/fuzz) and the unit tests
// feed received samples through exactly the checks the service applies.
#include "depth_fit/depth_fit_core.hpp"

namespace focusdepth {
namespace msg {
class SweepInfo;
class FocusMeasure;
}  // namespace msg

SweepPlanInfo sweep_plan_from_sample(const msg::SweepInfo& info);

// Throws InputError naming the sweep and plane when width × height is not the number of values (or there are none).
// The map is a copy: the reader reuses the sample's buffer once its callback returns.
PlaneMeasure plane_measure_from_sample(const msg::FocusMeasure& m);
// The same into `out`, whose map buffer is reused when it has the sample's size (no allocation, whose page faults
// cost more than the copy): a node recycles the maps its core is done with.
void plane_measure_from_sample(const msg::FocusMeasure& m, PlaneMeasure& out);

}  // namespace focusdepth
