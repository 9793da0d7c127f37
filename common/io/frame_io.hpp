#pragma once
// Reading the frames of a recorded sweep. Focus measures want one channel; a colour camera's frame becomes its
// luminance (cv::cvtColor's BT.601 weights), and 16-bit frames stay 16-bit so no dynamic range is thrown away.
#include <opencv2/core.hpp>

#include <optional>
#include <string>

namespace focusdepth {

// 8- or 16-bit grayscale or colour PNG/TIFF (read unchanged) → one channel, CV_8U or CV_16U.
// Throws InputError naming the file when it is missing, unreadable, or of another bit depth.
cv::Mat load_frame_gray(const std::string& path);

// Every frame of a sweep must have the first frame's size. check() remembers the first frame it sees and throws
// InputError naming the first frame that differs, with both sizes.
class FrameSizeCheck {
 public:
  void check(const cv::Mat& frame, const std::string& frame_name);
  std::optional<cv::Size> size() const { return first_; }

 private:
  std::optional<cv::Size> first_;
  std::string first_name_;
};

std::string size_text(cv::Size s);  // "640×480"

}  // namespace focusdepth
