#pragma once
// Reading the frames of a recorded sweep. Focus measures want one channel; a colour camera's frame becomes its
// luminance (cv::cvtColor's BT.601 weights), and 16-bit frames stay 16-bit so no dynamic range is thrown away.
#include <opencv2/core.hpp>

#include <cstdint>
#include <optional>
#include <span>
#include <string>

namespace focusdepth {

// The most pixels a frame or texture file may claim before it is decoded (its header is read first): 4096×4096, room
// for 4K frames; a decoded 16-bit colour image of that size is 128 MiB.
inline constexpr std::uint64_t kDefaultMaxFramePixels = 4096ull * 4096ull;

// 8- or 16-bit grayscale or colour PNG/TIFF (JPEG, BMP, PNM too; read unchanged) → one channel, CV_8U or CV_16U.
// Throws InputError naming the file when it is missing, unreadable, of another bit depth, or when its header claims
// more than max_pixels (checked before decoding, so a small file cannot make it allocate gigabytes).
cv::Mat load_frame_gray(const std::string& path, std::uint64_t max_pixels = kDefaultMaxFramePixels);
// The same from the file's bytes; `name` is the file named in messages.
cv::Mat decode_frame_gray(std::span<const std::uint8_t> bytes, const std::string& name,
                          std::uint64_t max_pixels = kDefaultMaxFramePixels);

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
