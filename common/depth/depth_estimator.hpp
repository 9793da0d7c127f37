#pragma once
// One sweep's depth by the method chosen for it (depth_method.hpp): HeisenbergAccumulator, ModelFitAccumulator or
// LogParabolaAccumulator behind one streaming add / finish / all_in_focus, so `focusdepth depth` and the depth_fit
// service run the same estimators the same way.
#include <opencv2/core.hpp>

#include <optional>
#include <variant>
#include <vector>

#include "depth/depth_map.hpp"
#include "depth/depth_method.hpp"
#include "depth/depth_threshold.hpp"
#include "depth/focus_curve_fitter.hpp"
#include "depth/heisenberg_accumulator.hpp"
#include "depth/log_parabola_accumulator.hpp"
#include "depth/model_fit_accumulator.hpp"
#include "optics/optics_params.hpp"

namespace focusdepth {

class DepthEstimator {
 public:
  // Throws InputError when the method cannot run on this sweep (depth_method_unusable) or as the accumulator does.
  // reject_end_peaks: with a threshold, finish() also applies the end-peak rule (end_peaks.hpp), whatever the
  // method: cells peaking at the near end are unknown (NaN), localised ones peaking at the far end +inf (beyond the
  // sweep) when the planes have distances.
  DepthEstimator(DepthMethod method, cv::Size fm_size, int num_planes, const std::vector<double>& distances_m,
                 const std::optional<OpticsParams>& optics, const FocusCurveFitOptions& model, bool refine,
                 bool reject_end_peaks);

  // As HeisenbergAccumulator::add (the same checks and messages for every method).
  void add(int plane, const cv::Mat& fm, const cv::Mat& frame = cv::Mat());
  // The planes received so far (model needs at least 5, gauss 3, else InputError).
  DepthMap finish(const DepthThreshold& threshold) const;
  cv::Mat all_in_focus() const;
  DepthMethod method() const { return method_; }

 private:
  using Impl = std::variant<HeisenbergAccumulator, ModelFitAccumulator, LogParabolaAccumulator>;
  static Impl make(DepthMethod method, cv::Size fm_size, int n, const std::vector<double>& d,
                   const std::optional<OpticsParams>& optics, const FocusCurveFitOptions& model);
  DepthMethod method_;
  Impl impl_;
  int num_planes_;
  std::vector<double> distances_m_;
  bool refine_, reject_end_peaks_;
};

}  // namespace focusdepth
