#pragma once
// Depth from a sweep by fitting the focus-curve model per pixel (thesis §3.3.4), with the same streaming interface
// as HeisenbergAccumulator: maps in any order, each once; finish() fits.
//
// It keeps the sweep's focus maps (a model fit needs the whole curve; with the 10–40 planes the model is for that is
// 10–40 maps) and runs a HeisenbergAccumulator beside them, which validates every map, gives each cell's refined
// argmax (the fit's start), the normalised σ² of eq. 3.13 (DepthMap::sigma2, so a threshold means what it means for
// Heisenberg) and the all-in-focus image. finish(threshold) fits only the cells whose σ² the threshold accepts
// (noise curves cost no fit) and, with options.reject_end_peaks, whose sampled maximum is not an end plane; it keeps
// those whose fit FocusCurveFitter accepts.
#include <opencv2/core.hpp>

#include <vector>

#include "depth/depth_map.hpp"
#include "depth/depth_threshold.hpp"
#include "depth/model/focus_curve_fitter.hpp"
#include "depth/heisenberg/heisenberg_accumulator.hpp"

namespace focusdepth {

class ModelFitAccumulator {
 public:
  // focus_distance_m: one per plane, in plane order (required: the model is in metres). Throws InputError when it is
  // empty, when num_planes is below FocusCurveFitter::kParameters + 1, or as HeisenbergAccumulator does.
  ModelFitAccumulator(cv::Size fm_size, int num_planes, std::vector<double> focus_distance_m,
                      const TwoLensOptics& optics, FocusCurveFitOptions options = {});

  // As HeisenbergAccumulator::add (the same checks and messages). The map is copied: the caller may reuse it.
  void add(int plane, const cv::Mat& fm, const cv::Mat& frame = cv::Mat());
  // The same, keeping fm's buffer for the fit instead of a copy when nothing else refers to it (a service's received
  // map, handed over: one copy less per frame, and no buffer to allocate); else copied as above.
  void add(int plane, cv::Mat&& fm, const cv::Mat& frame = cv::Mat());

  int planes_received() const { return heisenberg_.planes_received(); }
  bool complete() const { return heisenberg_.complete(); }
  std::vector<int> missing_planes() const { return heisenberg_.missing_planes(); }

  // Fits the planes received (at least kParameters + 1, else InputError). depth in metres, NaN where rejected;
  // confidence from the fit; sigma2 from Heisenberg; peak_index the fitted depth as a fractional plane index
  // (linear in diopters between planes).
  DepthMap finish(const DepthThreshold& threshold) const;
  // The per-cell fit details of the last finish() (width, explained, stderr): for evaluation and tests.
  const FocusCurveFitMap& last_fits() const { return last_fits_; }

  cv::Mat all_in_focus() const { return heisenberg_.all_in_focus(); }
  void reset();
  // reset(), the kept maps' buffers moved to `spare` (appended) for the caller to fill with the next sweep's maps.
  void release_maps(std::vector<cv::Mat>& spare);

 private:
  HeisenbergAccumulator heisenberg_;
  std::vector<double> distance_m_;
  TwoLensOptics optics_;
  FocusCurveFitOptions options_;
  std::vector<cv::Mat> fm_;  // index plane − 1; empty until received
  mutable FocusCurveFitMap last_fits_;
};

}  // namespace focusdepth
