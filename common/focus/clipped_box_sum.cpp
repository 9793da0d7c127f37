#include "focus/clipped_box_sum.hpp"

#include <algorithm>

#include "focus/box_sum_kernels.hpp"

namespace focusdepth {

void ClippedBoxSum::configure(cv::Size size, int k) {
  if (!win_.configure(size, k)) return;
  padded_.assign(static_cast<std::size_t>(kMaxSources) * (size.width + k), 0.0f);
  out_rows_.assign(static_cast<std::size_t>(kMaxSources) * size.width, 0.0f);
}

void ClippedBoxSum::advance(int a, const cv::Mat& src, int i) {
  const SimdPath path = active_simd_path();
  detail::step_column_sums(win_, detail::column_sum_kernels(path), a, padded(i) + win_.before,
                           [&](int r) { return src.ptr<float>(r); });
  detail::horizontal_sum_kernel(path)(padded(i), out_row(i), win_.size.width, win_.k);
}

void ClippedBoxSum::sum(const cv::Mat& src, cv::Mat& dst) {
  dst.create(win_.size, CV_32F);
  sum_rows({&src},
           [&](int a, const float* const* sums) { std::copy(sums[0], sums[0] + win_.size.width, dst.ptr<float>(a)); });
}

}  // namespace focusdepth
