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
// subsamples the other two plans; more frames than the plan has is a UsageError saying what would work.
FocalSweepPlan sweep_plan_from(const CommandLine& cl, const TwoLensOptics& optics);
std::string describe(const FocalSweepPlan& plan, const CommandLine& cl);  // "uniform_distance, 191 planes"

// The thesis's few-frame sweep of `frames` planes over kSweepNearM-kSweepFarM (§3.3.4, fig. 3-26: `eval --method
// model`'s 40 and 10 frames): the depth-of-field-stepped plan (1 px), sub-sampled. Optics whose 1 px plan has fewer
// planes (optics B of the README: 22, so "40 frames" were 22 there) get the depth-of-field-stepped plan whose
// narrower depth of field tiles the range with exactly `frames` planes: its steps are equal in diopters (eq. 3.8),
// i.e. uniform_diopters. (Halving the step to 0.5 px and sub-sampling its 43 planes instead put a plane 0.16 px of
// blur from the 8 m board, which then read 9 % far: a surface on a plane is located by two flanks of near-flat
// response.)
FocalSweepPlan few_frame_plan(const TwoLensOptics& optics, int frames);

// The noise seed of one frame: distinct per (run seed, plane) so that frames' noise is independent.
std::uint64_t frame_seed(std::uint64_t seed, int plane);

}  // namespace focusdepth
