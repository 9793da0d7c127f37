#pragma once
// Calibration sweeps from the simulator: a scene's target layer moved to each distance, rendered through a list of
// lens powers (what a lens would be driven to) and scored by the focus measure. What a checkerboard on a rail gives
// on real hardware (§3.4.1), with known ground truth optics.
#include <optional>
#include <vector>

#include "calibration/target_breathing.hpp"
#include "calibration/target_sweep.hpp"
#include "focus/focus_measure.hpp"
#include "sim/scene.hpp"

namespace focusdepth {

// The target mask is where the ground-truth depth is the target (sampled at each focus cell's first pixel).
// `optics` are the TRUE optics the frames are rendered with (their `breathing` too). With `correction`, each frame is
// brought to the target's in-focus geometry with that law before its focus measure (target_breathing.hpp).
// Throws as Scene::set_layer_distance and the renderer.
std::vector<TargetSweep> render_target_sweeps(const Scene& scene, std::size_t target_layer,
                                              const std::vector<double>& distances_m,
                                              const std::vector<double>& lens_power_dpt, const OpticsParams& optics,
                                              const FocusMeasureParams& focus, std::uint64_t seed);

// The same frames scored by each of several focus measures: one list of sweeps per measure (rendered once).
std::vector<std::vector<TargetSweep>> render_target_sweeps(
    const Scene& scene, std::size_t target_layer, const std::vector<double>& distances_m,
    const std::vector<double>& lens_power_dpt, const OpticsParams& optics, const std::vector<FocusMeasureParams>& focus,
    std::uint64_t seed, const std::optional<BreathingLaw>& correction = {});

// The target at distance_m rendered through `lens_power_dpt` (the powers near its focus) and registered for the
// breathing measurement (register_target_frames, inside the target's ground-truth pixels), as sweep `sweep`.
std::vector<BreathingFrame> register_rendered_target(const Scene& scene, std::size_t target_layer, double distance_m,
                                                     const std::vector<double>& lens_power_dpt,
                                                     const OpticsParams& optics, std::uint64_t seed, std::size_t sweep);

}  // namespace focusdepth
