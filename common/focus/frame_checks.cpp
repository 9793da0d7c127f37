#include "focus/frame_checks.hpp"

#include <cmath>
#include <string>

#include "config/config_error.hpp"

namespace focusdepth::detail {

void check_focus_frame(const cv::Mat& frame, int window) {
  if (frame.empty()) throw InputError("focus measure: empty frame");
  if (frame.channels() != 1)
    throw InputError("focus measure: frame has " + std::to_string(frame.channels()) +
                     " channels, expected a single (gray) channel");
  if (frame.depth() != CV_8U && frame.depth() != CV_16U && frame.depth() != CV_32F)
    throw InputError("focus measure: unsupported pixel depth " + cv::typeToString(frame.type()) +
                     " (expected CV_8U, CV_16U or CV_32F)");
  if (frame.cols < window || frame.rows < window)
    throw InputError("focus measure: frame " + std::to_string(frame.cols) + "x" + std::to_string(frame.rows) +
                     " is smaller than the focus window of " + std::to_string(window) + " pixels");
}

void check_finite_measure(const cv::Mat& frame, const cv::Mat& fm) {
  if (frame.depth() != CV_32F) return;  // integer pixels cannot be non-finite
  if (!std::isfinite(cv::sum(fm)[0]))
    throw InputError("focus measure: frame has non-finite (NaN or infinite) pixels");
}

}  // namespace focusdepth::detail
