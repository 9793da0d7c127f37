#include "sim/scratch_buffer.hpp"

#include <algorithm>

namespace focusdepth {

cv::Mat scratch_view(cv::Mat& pool, cv::Size size, int type) {
  if (pool.type() != type || pool.cols < size.width || pool.rows < size.height)
    pool.create(std::max(pool.rows, size.height), std::max(pool.cols, size.width), type);
  return pool(cv::Rect(0, 0, size.width, size.height));
}

}  // namespace focusdepth
