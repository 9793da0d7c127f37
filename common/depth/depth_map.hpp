#pragma once
// The result of depth from focus for one sweep: one value per focus-measure cell.
#include <opencv2/core.hpp>

namespace focusdepth {

struct DepthMap {
  cv::Mat depth;        // CV_32F; metres when focus distances are known, else frame-index units; NaN = unknown
  cv::Mat confidence;   // CV_32F in [0,1]; 0 wherever depth is NaN (see HeisenbergAccumulator for the definition)
  cv::Mat sigma2;       // CV_32F, eq. 3.13 normalised so that a flat curve gives 1; NaN where the curve is all zero
  cv::Mat peak_index;   // CV_32F, refined (sub-frame) 1-based plane index of the peak; NaN where the curve is all zero
  double coverage = 0;  // fraction of pixels with a depth
  bool metric = false;  // true when depth is in metres
};

}  // namespace focusdepth
