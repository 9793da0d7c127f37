#pragma once
// A calibration sweep from disk (thesis §3.4.1 on real hardware): the frames a camera took of a checkerboard at a
// distance measured on the rail, recorded as a SweepManifest. The lens power of each frame is recovered from its
// recorded focus distance through the optics the recording converted powers with (eq. 3.11 inverted: exact when
// those are the optics the recording used, whatever the true β is), so a manifest needs focus_distance_m on every
// frame.
#include <opencv2/core.hpp>

#include <optional>

#include "calibration/target_breathing.hpp"
#include "calibration/target_sweep.hpp"
#include "focus/focus_measure.hpp"
#include "io/sweep_manifest.hpp"
#include "optics/optics_params.hpp"

namespace focusdepth {

// Scores every frame of `manifest` with the focus measure. The target is the pixel rectangle `target_roi` (the
// whole frame when absent): a focus cell counts when its first pixel lies inside it. Throws InputError naming the
// manifest (and the frame) for a sweep without focus distances, unreadable or differently sized frames, or a
// rectangle that is empty or not inside the frame.
// With `correction`, each frame is brought to the target's in-focus geometry before its measure (target_breathing.hpp).
TargetSweep load_target_sweep(const SweepManifest& manifest, double target_distance_m,
                              const OpticsParams& recording_optics, const FocusMeasureParams& focus,
                              const std::optional<cv::Rect>& target_roi = std::nullopt,
                              const std::optional<BreathingLaw>& correction = std::nullopt);

// The sweep's frames registered for the breathing measurement (register_target_frames inside the target rectangle,
// a few pixels in), as sweep `sweep`. Throws as load_target_sweep.
std::vector<BreathingFrame> register_recorded_target(const SweepManifest& manifest, double target_distance_m,
                                                     const OpticsParams& recording_optics,
                                                     const std::optional<cv::Rect>& target_roi, std::size_t sweep);

}  // namespace focusdepth
