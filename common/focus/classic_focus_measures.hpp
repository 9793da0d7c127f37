#pragma once
// The comparison measures of Pertuz et al. 2013 ("Analysis of focus measure operators for shape-from-focus"),
// each a per-pixel quantity averaged over the same clipped window as VWC uses, at full resolution, then resampled
// at the output cells' centres:
//   LAPM  |2I - I(x-1) - I(x+1)| + |2I - I(y-1) - I(y+1)|   (modified Laplacian, replicated borders)
//   TENG  Gx^2 + Gy^2 of the 3x3 Sobel operator             (Tenengrad, replicated borders)
//   GLVA  the window's gray-level variance E[I^2] - E[I]^2
#include <opencv2/core.hpp>

#include "focus/clipped_box_sum.hpp"
#include "focus/focus_measure.hpp"
#include "focus/output_grid.hpp"

namespace focusdepth {

class ClassicFocusMeasure final : public FocusMeasure {
 public:
  explicit ClassicFocusMeasure(const FocusMeasureParams& p);  // p.kind is lapm, teng or glva
  cv::Size output_size(cv::Size frame) const override;
  void compute(const cv::Mat& frame, cv::Mat& fm) override;

 private:
  void window_mean(const cv::Mat& src, cv::Mat& dst);  // dst = clipped-window mean of src

  FocusMeasureParams params_;
  ClippedBoxSum box_;
  GridResampler output_;
  cv::Mat gray_, response_, gx_, gy_, sums_, squares_, native_;
};

}  // namespace focusdepth
