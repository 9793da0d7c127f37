#pragma once
// The sweep-plan options of `render` (and the plan `eval` uses): --plan --frames --near --far --step.
// Default: the thesis's sweep, every 5 cm from 0.5 m to 10 m.
#include <cstdint>
#include <string>
#include <vector>

#include "program/command_line.hpp"
#include "optics/focal_sweep_plan.hpp"

namespace focusdepth {

inline constexpr double kSweepNearM = 0.5, kSweepFarM = 10.0, kSweepStepM = 0.05;

std::vector<OptionSpec> sweep_plan_option_specs();
extern const char* const kSweepPlanOptionsUsage;

// uniform_distance (step), uniform_diopters (--frames planes, default 40) or depth_of_field (1 px); --frames
// subsamples the other two plans.
FocalSweepPlan sweep_plan_from(const CommandLine& cl, const TwoLensOptics& optics);
std::string describe(const FocalSweepPlan& plan, const CommandLine& cl);  // "uniform_distance, 191 planes"

// The noise seed of one frame: distinct per (run seed, plane) so that frames' noise is independent.
std::uint64_t frame_seed(std::uint64_t seed, int plane);

}  // namespace focusdepth
