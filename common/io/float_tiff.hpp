#pragma once
// Depth, confidence and ground truth as 32-bit float TIFF (NaN = unknown and +inf = beyond the sweep survive, unlike any 8/16-bit format).
#include <opencv2/core.hpp>

#include <string>

namespace focusdepth {

// Writes a single-channel CV_32F image as a float TIFF, atomically (temporary name, then rename).
void write_float_tiff(const std::string& path, const cv::Mat& image);

// Reads a single-channel float TIFF (CV_32F; CV_64F is converted). Throws InputError naming the file otherwise.
cv::Mat read_float_tiff(const std::string& path);

}  // namespace focusdepth
