#include "io/frame_io.hpp"

#include <filesystem>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "config/config_error.hpp"

namespace focusdepth {

cv::Mat load_frame_gray(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) throw InputError(path + ": frame file does not exist");
  cv::Mat raw;
  try {
    raw = cv::imread(path, cv::IMREAD_UNCHANGED);
  } catch (const cv::Exception& e) {
    throw InputError(path + ": cannot decode the frame (" + e.what() + ")");
  }
  if (raw.empty()) throw InputError(path + ": cannot decode the frame (not a readable PNG/TIFF image)");
  if (raw.depth() != CV_8U && raw.depth() != CV_16U)
    throw InputError(path + ": unsupported pixel depth (need 8- or 16-bit, got OpenCV depth " +
                     std::to_string(raw.depth()) + ")");
  switch (raw.channels()) {
    case 1: return raw;
    case 3: {
      cv::Mat gray;
      cv::cvtColor(raw, gray, cv::COLOR_BGR2GRAY);
      return gray;
    }
    case 4: {
      cv::Mat gray;
      cv::cvtColor(raw, gray, cv::COLOR_BGRA2GRAY);
      return gray;
    }
    default:
      throw InputError(path + ": unsupported channel count " + std::to_string(raw.channels()) +
                       " (need gray, BGR or BGRA)");
  }
}

std::string size_text(cv::Size s) { return std::to_string(s.width) + "×" + std::to_string(s.height); }

void FrameSizeCheck::check(const cv::Mat& frame, const std::string& frame_name) {
  if (!first_) {
    first_ = frame.size();
    first_name_ = frame_name;
    return;
  }
  if (frame.size() != *first_)
    throw InputError(frame_name + ": frame size " + size_text(frame.size()) + " differs from " + size_text(*first_) +
                     " of the first frame " + first_name_);
}

}  // namespace focusdepth
