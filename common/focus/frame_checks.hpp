#pragma once
// The checks every focus measure makes on its input frame, with one wording for all of them.
#include <opencv2/core.hpp>

namespace focusdepth::detail {

// Throws InputError unless frame is non-empty, single channel, CV_8U/16U/32F, and at least `window` on each side.
void check_focus_frame(const cv::Mat& frame, int window);
// A CV_32F frame with NaN or infinity gives a non-finite measure; throws InputError if fm has any such value.
void check_finite_measure(const cv::Mat& frame, const cv::Mat& fm);

}  // namespace focusdepth::detail
