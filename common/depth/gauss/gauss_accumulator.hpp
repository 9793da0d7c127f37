#pragma once
// Depth method `gauss` (depth_method.hpp), the fast closed-form baseline for few-frame sweeps: a Gaussian fitted to
// each cell's focus curve over the whole sweep, as a weighted least-squares parabola through (x, ln FM) with x the
// plane's diopters and weights FM² (the weighting that makes the log fit approximate a least-squares Gaussian fit in FM
// itself, so the peak's samples dominate and the far tails, where ln FM is noise, hardly count). focus-stack fits its
// depth the same way.
//
// Streaming with running sums only: per cell Σw·xʲ (j = 0..4) and Σw·xʲ·ln FM (j = 0..2), w = FM², in double, x
// centred and scaled to [−1, 1] over the sweep (so x⁴ keeps its precision). finish() solves the 3×3 normal equations
// per cell: ln FM ≈ c0 + c1 x + c2 x², vertex x* = −c1/(2 c2) (a peak only if c2 < 0).
//
// Beside the sums a HeisenbergAccumulator validates the maps and gives σ² (eq. 3.13, normalised) for the threshold
// and the all-in-focus image, so thresholds mean the same for every method. A cell keeps its depth when the threshold
// accepts its σ², c2 < 0 and the vertex lies inside the sweep; confidence is Heisenberg's (1 − sqrt σ²).
#include <opencv2/core.hpp>

#include <vector>

#include "depth/depth_map.hpp"
#include "depth/depth_threshold.hpp"
#include "depth/heisenberg/heisenberg_accumulator.hpp"

namespace focusdepth {

class GaussAccumulator {
 public:
  // focus_distance_m: one per plane (required: the fit is in diopters); num_planes >= 3. Throws InputError otherwise
  // and as HeisenbergAccumulator does.
  GaussAccumulator(cv::Size fm_size, int num_planes, std::vector<double> focus_distance_m);

  void add(int plane, const cv::Mat& fm, const cv::Mat& frame = cv::Mat());
  int planes_received() const { return heisenberg_.planes_received(); }
  bool complete() const { return heisenberg_.complete(); }
  std::vector<int> missing_planes() const { return heisenberg_.missing_planes(); }

  // At least 3 planes received (else InputError). depth in metres; peak_index the vertex as a fractional plane index.
  DepthMap finish(const DepthThreshold& threshold) const;
  cv::Mat all_in_focus() const { return heisenberg_.all_in_focus(); }
  void reset();

 private:
  HeisenbergAccumulator heisenberg_;
  std::vector<double> dpt_;       // 1 / distance per plane
  double x_centre_, x_half_;      // x = (dpt − centre) / half
  std::vector<cv::Mat> sums_;     // 8 CV_64F maps: Σw, Σwx, Σwx², Σwx³, Σwx⁴, Σw·l, Σwx·l, Σwx²·l
};

}  // namespace focusdepth
