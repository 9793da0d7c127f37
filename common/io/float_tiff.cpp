#include "io/float_tiff.hpp"

#include <filesystem>
#include <opencv2/imgcodecs.hpp>

#include "config/config_error.hpp"
#include "io/atomic_output.hpp"

namespace focusdepth {

void write_float_tiff(const std::string& path, const cv::Mat& image) {
  if (image.type() != CV_32FC1)
    throw std::invalid_argument(path + ": write_float_tiff needs a single-channel CV_32F image");
  write_image_atomically(path, image);
}

cv::Mat read_float_tiff(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) throw InputError(path + ": file does not exist");
  cv::Mat m;
  try {
    m = cv::imread(path, cv::IMREAD_UNCHANGED);
  } catch (const cv::Exception& e) {
    throw InputError(path + ": cannot decode (" + e.what() + ")");
  }
  if (m.empty()) throw InputError(path + ": cannot decode (not a readable TIFF)");
  if (m.channels() != 1) throw InputError(path + ": expected one channel, got " + std::to_string(m.channels()));
  if (m.depth() == CV_64F) m.convertTo(m, CV_32F);
  if (m.depth() != CV_32F) throw InputError(path + ": expected a 32-bit float image");
  return m;
}

}  // namespace focusdepth
