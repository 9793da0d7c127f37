#pragma once
// The DDS samples brake_monitor reads, turned into what its core judges: structure checked here (sequence sizes
// against the map's size, numbers that must be finite), the rules (staleness, plausible ranges) in the core. The
// one path from CDR to the core, so the fuzz targets and the node run the same code.
#include <focusdepth.h>

#include "brake_monitor/brake_monitor_core.hpp"

namespace focusdepth {

// Throws InputError naming the sweep and the field when the sample cannot be a depth map: sequences that do not
// match width × height, a non-finite coverage or latency. The result's mats are views into `m`'s sequences: use
// them while `m` lives.
DepthMapInput to_depth_map_input(const msg::DepthMap& m);

// Throws InputError when speed or acceleration is not a finite number (the plausible ranges are the core's).
VehicleStateInput to_vehicle_state_input(const msg::VehicleState& m);

}  // namespace focusdepth
