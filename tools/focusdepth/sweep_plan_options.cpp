#include "focusdepth/sweep_plan_options.hpp"

#include <cstdio>

#include "focusdepth/command.hpp"

namespace focusdepth {
namespace {

// Why `plan` cannot give --frames N planes, and what would. The depth-of-field plan puts one plane per depth of
// field at a 1 px blur: optics with a deep one (a small aperture, README's optics B: 22 planes over 0.5-10 m) have
// few, and N planes equal in diopters are that plan at a finer blur step (few_frame_plan: what `eval --method
// model` runs on such optics).
std::string plan_too_short(const std::string& kind, const std::string& frames, const FocalSweepPlan& plan,
                           const TwoLensOptics& optics, double near_m, double far_m) {
  char text[512];
  const int planes = static_cast<int>(plan.size());
  if (kind == "depth_of_field") {
    std::snprintf(text, sizeof text,
                  "--frames %s: the depth_of_field plan (one plane per depth of field at 1 px blur) has only %d "
                  "planes from %g to %g m with these optics (D2 %g mm, R %g mm); give --frames %d or fewer, or "
                  "--plan uniform_diopters --frames %s (a finer depth-of-field step, as eval --method model uses)",
                  frames.c_str(), planes, near_m, far_m, optics.params().lens_separation_mm,
                  optics.params().aperture_radius_mm, planes, frames.c_str());
  } else {
    std::snprintf(text, sizeof text,
                  "--frames %s: the %s plan has only %d planes from %g to %g m; give --frames %d or fewer, or a "
                  "smaller --step",
                  frames.c_str(), kind.c_str(), planes, near_m, far_m, planes);
  }
  return text;
}

}  // namespace

std::vector<OptionSpec> sweep_plan_option_specs() {
  return {{"--plan", true}, {"--frames", true}, {"--near", true}, {"--far", true}, {"--step", true}};
}

const char* const kSweepPlanOptionsUsage =
    "  --plan uniform_distance|uniform_diopters|depth_of_field\n"
    "                                            focal planes (default uniform_distance: every 5 cm, thesis)\n"
    "  --frames N                                uniform_diopters: N planes (default 40); others: subsample to N\n"
    "  --near M, --far M                         sweep range in metres (default 0.5, 10)\n"
    "  --step M                                  uniform_distance step in metres (default 0.05)\n";

FocalSweepPlan sweep_plan_from(const CommandLine& cl, const TwoLensOptics& optics) {
  const std::string kind = cl.choice("--plan", {"uniform_distance", "uniform_diopters", "depth_of_field"},
                                     "uniform_distance");
  const double near_m = cl.double_value("--near", kSweepNearM, 0.05, 1000.0);
  const double far_m = cl.double_value("--far", kSweepFarM, 0.05, 1000.0);
  if (!(far_m > near_m)) throw UsageError("--far must be beyond --near");
  const auto frames = cl.value("--frames");
  const int count = cl.int_value("--frames", 40, 3, 10000);
  if (kind == "uniform_diopters") {
    if (cl.value("--step")) throw UsageError("--step applies to --plan uniform_distance only");
    return FocalSweepPlan::uniform_diopters(optics, near_m, far_m, count);
  }
  FocalSweepPlan plan;
  if (kind == "uniform_distance") {
    const double step = cl.double_value("--step", kSweepStepM, 1e-4, far_m - near_m);
    plan = FocalSweepPlan::uniform_distance(optics, near_m, far_m, step);
  } else {
    if (cl.value("--step")) throw UsageError("--step applies to --plan uniform_distance only");
    plan = FocalSweepPlan::depth_of_field_stepped(optics, near_m, far_m);
  }
  if (frames) {
    if (count > static_cast<int>(plan.size()))
      throw UsageError(plan_too_short(kind, *frames, plan, optics, near_m, far_m));
    plan = plan.subsampled(count);
  }
  if (plan.size() < 3) throw UsageError("the sweep plan has fewer than 3 planes; widen --near/--far or shrink --step");
  return plan;
}

std::string describe(const FocalSweepPlan& plan, const CommandLine& cl) {
  return cl.value_or("--plan", "uniform_distance") + ", " + std::to_string(plan.size()) + " planes";
}

std::uint64_t frame_seed(std::uint64_t seed, int plane) {
  // splitmix64 of the pair: well-spread seeds from small run seeds
  std::uint64_t z = seed * 0x9E3779B97F4A7C15ull + static_cast<std::uint64_t>(plane);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

FocalSweepPlan few_frame_plan(const TwoLensOptics& optics, int frames) {
  const FocalSweepPlan plan = FocalSweepPlan::depth_of_field_stepped(optics, kSweepNearM, kSweepFarM);
  if (plan.size() >= static_cast<std::size_t>(frames)) return plan.subsampled(frames);
  return FocalSweepPlan::uniform_diopters(optics, kSweepNearM, kSweepFarM, frames);
}

}  // namespace focusdepth
