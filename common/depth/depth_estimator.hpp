#pragma once
// One sweep's depth by the method chosen for it (depth_method.hpp): HeisenbergAccumulator, ModelFitAccumulator or
// GaussAccumulator behind one streaming add / finish / all_in_focus, so `focusdepth depth` and the depth_fit
// service run the same estimators the same way.
#include <opencv2/core.hpp>

#include <optional>
#include <variant>
#include <vector>

#include "depth/depth_map.hpp"
#include "depth/depth_method.hpp"
#include "depth/depth_threshold.hpp"
#include "depth/focus_breathing.hpp"
#include "depth/model/focus_curve_fitter.hpp"
#include "depth/heisenberg/heisenberg_accumulator.hpp"
#include "depth/gauss/gauss_accumulator.hpp"
#include "depth/model/model_fit_accumulator.hpp"
#include "optics/optics_params.hpp"

namespace focusdepth {

class DepthEstimator {
 public:
  // Throws InputError when the method cannot run on this sweep (depth_method_unusable) or as the accumulator does.
  // reject_end_peaks: with a threshold, finish() also applies the end-peak rule (end_peaks.hpp), whatever the
  // method: cells peaking at the near end are unknown (NaN), localised ones peaking at the far end +inf (beyond the
  // sweep) when the planes have distances.
  // Focus breathing (focus_breathing.hpp): when the optics say the camera breathes and the planes have distances,
  // every map (and frame) is first resampled to plane 1's geometry, so the outputs are in plane 1's geometry.
  // stride and frame_size place the optical centre on the grid (frame_size empty: fm_size·stride).
  DepthEstimator(DepthMethod method, cv::Size fm_size, int num_planes, const std::vector<double>& distances_m,
                 const std::optional<OpticsParams>& optics, const FocusCurveFitOptions& model, bool refine,
                 bool reject_end_peaks, int stride = 1, cv::Size frame_size = {});

  // As HeisenbergAccumulator::add (the same checks and messages for every method), after the breathing correction.
  void add(int plane, const cv::Mat& fm, const cv::Mat& frame = cv::Mat());
  // The same, handing fm's buffer over to an estimator that keeps every map (model: ModelFitAccumulator::add) when
  // nothing else refers to it and no breathing correction replaces it; the others copy or fold it as above.
  void add(int plane, cv::Mat&& fm, const cv::Mat& frame = cv::Mat());
  // The maps' buffers the estimator kept (model), moved to `spare` (appended) once its sweep is finished; the
  // estimator is then empty (no finish() after it).
  void release_maps(std::vector<cv::Mat>& spare);
  // The planes received so far (model needs at least 5, gauss 3, else InputError).
  DepthMap finish(const DepthThreshold& threshold) const;
  cv::Mat all_in_focus() const;
  // The model method's per-cell fits of the last finish() (ModelFitAccumulator::last_fits); nullptr for the others.
  const FocusCurveFitMap* model_fits() const;
  // Threads Heisenberg's finish (and the fold that completes a sweep) runs on (HeisenbergAccumulator::set_threads);
  // the model's are FocusCurveFitOptions::threads, gauss runs on one.
  void set_threads(int threads);
  DepthMethod method() const { return method_; }
  const FocusBreathingCorrection& breathing() const { return breathing_; }

 private:
  using Impl = std::variant<HeisenbergAccumulator, ModelFitAccumulator, GaussAccumulator>;
  static Impl make(DepthMethod method, cv::Size fm_size, int n, const std::vector<double>& d,
                   const std::optional<OpticsParams>& optics, const FocusCurveFitOptions& model);
  DepthMethod method_;
  Impl impl_;
  int num_planes_;
  std::vector<double> distances_m_;
  bool refine_, reject_end_peaks_;
  FocusBreathingCorrection breathing_;
};

}  // namespace focusdepth
