#pragma once
// Focus breathing correction: every frame's focus measure (and frame, for the all-in-focus image) resampled to the
// geometry of the sweep's first plane, so that one cell's focus curve follows one scene point.
//
// The active lens sits D2 in front of the ordinary lens, whose iris is the stop, so the chief ray through the stop's
// centre puts a point of height h at distance o at D1·h / |o·(1 − D2·P) + D2| on the sensor (two_lens_optics.hpp,
// magnification_at_power): the image scale changes with the lens power P. The scale between two powers depends on o,
// which is what the sweep is to find; the content that makes a frame's focus measure is the content in focus in it,
// at the frame's own plane i_k, so frame k is scaled for o = i_k:
//     g_k = m(i_k, P_k) / m(i_k, P_1)        (P_1: the first plane's power; g_1 = 1 exactly)
// and the output cell at x samples the frame at c + g_k·(x − c) about the optical centre c (bilinear, border
// replicated). For optics B (D2 100 mm) g spans 1 … 1.18 over a 0.5–10 m sweep; using o = i_k instead of the true
// distance is off by < 0.7 % of that scale for frames within a factor 4 of an object's distance (defocused frames,
// whose measure is small and smooth).
//
// The stop's distance is OpticsParams::stop_distance_mm when a calibration measured it, else D2.
// Active only when the optics say the camera breathes (OpticsParams::breathing) and the planes have distances;
// otherwise every call returns its input untouched. The centre is OpticsParams::optical_center_px, else the image
// centre ((W−1)/2, (H−1)/2); on the focus-measure grid of stride s (cell r covers pixels [r·s, (r+1)·s), centred at
// r·s + (s−1)/2) that is (c − (s−1)/2)/s. One thread at a time: the resampled maps are kept in reused buffers.
#include <opencv2/core.hpp>

#include <optional>
#include <vector>

#include "optics/optics_params.hpp"
#include "optics/two_lens_optics.hpp"

namespace focusdepth {

// The image scale of a point at object_m with the active lens at power_dpt over its scale at reference_power_dpt:
// the chief ray through a stop stop_m behind the active lens meets the stop at angle −h/(o·(1 − stop·P) + stop), and
// what follows the stop is the same at every power, so the scale is |o·(1 − stop·P_ref) + stop| / |o·(1 − stop·P) +
// stop| (two_lens_optics.hpp's magnification_at_power for a stop at the ordinary lens, stop = D2).
double chief_ray_scale(double stop_m, double object_m, double power_dpt, double reference_power_dpt);
// The stop distance the optics say: stop_distance_mm, else lens_separation_mm (metres).
double breathing_stop_m(const OpticsParams& optics);

// g of the header for a frame focused at plane_m, in a sweep whose first plane is at first_plane_m (the stop at
// breathing_stop_m of the optics).
double breathing_scale(const TwoLensOptics& optics, double plane_m, double first_plane_m);

class FocusBreathingCorrection {
 public:
  FocusBreathingCorrection() = default;  // inactive
  // distances_m: one per plane in plane order (empty: inactive); fm_size: the measure grid of `stride`; frame_size:
  // the full-resolution frame (empty: fm_size·stride, as the services know only the grid).
  FocusBreathingCorrection(const std::optional<OpticsParams>& optics, const std::vector<double>& distances_m,
                           cv::Size fm_size, int stride, cv::Size frame_size = {});

  bool active() const { return !scale_.empty(); }
  // g_k of plane 1..N (1 when inactive).
  double scale(int plane) const;
  cv::Point2d optical_center_px() const { return center_px_; }

  // The plane's focus measure in the first plane's geometry: fm itself when inactive, for plane 1, or for a map that
  // is not a CV_32FC1 of the grid's size (the estimator's own checks then report it); else a reused buffer.
  const cv::Mat& measure(int plane, const cv::Mat& fm);
  // The same for the plane's full-resolution frame (any single-channel 8U/16U/32F).
  const cv::Mat& frame(int plane, const cv::Mat& frame);

 private:
  const cv::Mat& warp(int plane, const cv::Mat& in, cv::Point2d center, cv::Mat& out) const;

  std::vector<double> scale_;  // per plane, empty when inactive
  cv::Size fm_size_;
  cv::Point2d center_px_, center_grid_;
  cv::Mat fm_out_, frame_out_;
};

}  // namespace focusdepth
