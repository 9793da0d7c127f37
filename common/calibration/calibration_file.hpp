#pragma once
// The file `focusdepth calibrate` writes and `depth --calibration`, `eval --calibration` and depth_fit's
// `calibration_file:` read: the calibrated `optics:` block and, beside it, `focus_response:` — a list of measured
// responses (FocusResponse), one per focus-measure setting it was measured with (the few-frame sweeps' settings
// differ with their plane spacing, sweep_focus_level.hpp), each
//     - focus: {measure, levels, first_level, window, stride, wavelet, level2_weight}
//       cells: N, samples: N, rms_residual: R, half_width_px: W
//       sigma_px: [0, ...]   response: [1, ..., 0]   uncertainty: [0, ...]
// A file without focus_response: is an optics file (the built-in kernel then).
#include <optional>
#include <string>
#include <vector>

#include "calibration/focus_response.hpp"
#include "optics/optics_params.hpp"

namespace focusdepth {

struct CalibrationFile {
  std::string path;
  OpticsParams optics;
  // What optics: says of focus breathing; empty when it has no `breathing:` key (calibrate writes it only when on,
  // copied from its initial optics: the fit measures the lens constants, not whether the frames breathe).
  std::optional<bool> breathing;
  std::vector<FocusResponse> responses;

  // Throws ConfigError "FILE:LINE: key: message" for a missing optics: block, a bad key or value, or a response
  // table that is not a response (FocusResponseTable's rules, named by its key), InputError for an unreadable file.
  static CalibrationFile load(const std::string& path);

  // The response measured with `focus` (every setting but the stride equal), nullptr when there is none.
  const FocusResponse* response_for(const FocusMeasureParams& focus) const;
  // The first response measured with this first wavelet level (depth_fit: the level the sweep's spacing gives,
  // as the focus workers' `first_level: auto` chooses it), nullptr when there is none.
  const FocusResponse* response_for_level(int first_level) const;
  // The optics to estimate a sweep with that was taken with `recorded` (named by `recorded_where` in messages;
  // empty: unknown): the calibrated lens constants, and the breathing of the camera the sweep was taken with —
  // the file's when it says, else the recording's, and the recording's optical_center_px unless the file has one.
  // Breathing is not something a calibration replaces silently: the two saying different things is an InputError
  // naming both.
  OpticsParams optics_for(const std::optional<OpticsParams>& recorded, const std::string& recorded_where) const;
  // The settings of the responses, for messages: "first_level 1 window 24 level2_weight 16; ...".
  std::string response_settings() const;
};

// The focal planes of a sweep recorded with `recorded` optics, with the calibrated ones: each distance back to the
// lens power it was computed from, then forward with the calibrated β (eq. 3.11) — the lens was driven to those
// powers; where they focus is what the calibration says.
std::vector<double> calibrated_distances(const std::vector<double>& distances_m, const OpticsParams& recorded,
                                         const OpticsParams& calibrated);

// The file's text: `optics:` and, when there are responses, `focus_response:`.
std::string calibration_yaml(const OpticsParams& optics, const std::vector<FocusResponse>& responses);

// "vwc levels 2 first_level 1 window 24 db3 level2_weight 16": a focus setting in one line.
std::string focus_settings_text(const FocusMeasureParams& focus);

}  // namespace focusdepth
