#pragma once
// Focus breathing of calibration target sweeps. The target's image scale follows the active lens's power
// (depth/focus_breathing.hpp), so without a correction a target cell's focus curve mixes the squares' edges that
// move through it, which the optics fit and the focus response would take for blur.
//
// Correction (BreathingLaw): the target's distance o is known, so each frame k is resampled exactly to the
// target's in-focus geometry (power β + 1/o, the geometry of the rendered ground truth): the output at x samples
// the frame at c + s_k·(x − c), s_k = chief_ray_scale(stop, o, P_k, β + 1/o), before the focus measure — as the
// depth pipeline resamples frames, not measures (sweep_depth.cpp: the windowed measure must see the same scene).
//
// Measurement (measure_breathing): when the optics are uncertain, the law is measured from the target's image. The
// frames near focus of each sweep are registered to its sharpest one (ECC, affine, inside the target): frame k is
// x_k = ρ_k·x_r + t_k. A scale about the centre c gives t_k = (1 − ρ_k)·c, and the chief ray gives
//     ρ_k = M(P_r) / M(P_k),  M(P) = o·(1 − D_s·P) + D_s   ⇔   ρ_k − 1 = D_s·(ρ_k·P_k − P_r + (1 − ρ_k)/o),
// linear in the stop distance D_s: both are linear least squares over all frames of all sweeps. Defocus by a
// symmetric PSF moves no edge, so the registration of differently blurred frames is unbiased (both are smoothed
// first so that ECC compares like with like).
#include <opencv2/core.hpp>

#include <optional>
#include <vector>

#include "optics/optics_params.hpp"

namespace focusdepth {

// The frames the breathing is registered on: eq. 3.25 blur at most this (by the optics the powers came with), where
// registration against the sharpest frame is reliable (a recorded 0.8–3 m sweep registered on every frame down to
// 5 % of the sharpest's sharpness measured the stop at 59 mm instead of 110.5).
constexpr double kBreathingRegisterBlurPx = 6;

struct BreathingLaw {
  cv::Point2d center_px;  // the optical axis (x right, y down, pixel centres at integers)
  double stop_m = 0;      // active lens to the aperture stop
  double beta_dpt = 0;    // eq. 3.11, for the target's in-focus power β + 1/o

  // The optics' law: optical_center_px (else the centre of frame_size), breathing_stop_m, β.
  static BreathingLaw from_optics(const OpticsParams& optics, cv::Size frame_size);
  // s_k of the header: the target's scale at power_dpt over its in-focus scale.
  double scale(double object_m, double power_dpt) const;
  // The frame (single channel, any depth) in the target's in-focus geometry (bilinear, border replicated).
  cv::Mat to_focus_geometry(const cv::Mat& frame, double object_m, double power_dpt) const;
};

// One frame registered to its sweep's reference frame r.
struct BreathingFrame {
  std::size_t sweep = 0;
  double object_m = 0, power_dpt = 0, reference_power_dpt = 0;
  double scale = 1;      // ρ
  cv::Point2d shift_px;  // t
};

struct BreathingMeasurement {
  cv::Point2d center_px, center_stderr_px;
  double stop_m = 0, stop_stderr_m = 0;
  std::size_t frames = 0;  // registered frames (references excluded)
  double scale_rms = 0;    // of ρ against the fitted law
  double scale_span = 0;   // the largest |ρ − 1| registered: how much the target breathed
};

// The frames of one target sweep (object at object_m, one power each, all the same size) registered to the sharpest
// one inside `mask` (CV_8U of the frames' size, non-zero on the target): frames whose sharpness (mean squared
// Laplacian in the mask) is at least `min_sharpness` of the sharpest, and whose registration converged.
std::vector<BreathingFrame> register_target_frames(const std::vector<cv::Mat>& frames,
                                                   const std::vector<double>& power_dpt, double object_m,
                                                   const cv::Mat& mask, std::size_t sweep, double min_sharpness = 0.05);

// The stop distance and centre of the frames' law. Throws InputError when fewer than 4 frames breathe measurably
// or the frames do not constrain the law (all ρ ≈ 1: the targets do not breathe, or no frame registered).
BreathingMeasurement fit_breathing(const std::vector<BreathingFrame>& frames);

}  // namespace focusdepth
