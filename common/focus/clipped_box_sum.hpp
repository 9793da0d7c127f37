#pragma once
// Sums over k x k windows clipped to the image: the window of sample (a, b) is rows a-(k-1)/2 .. a+k/2 and the same
// columns, cut at the borders, so a border sample averages only real samples (no invented mirror data). The sample
// count is separable, so a window mean is sum * inverse_row_count(a) * inverse_col_count(b).
#include <opencv2/core.hpp>

#include <vector>

namespace focusdepth {

class ClippedBoxSum {
 public:
  // Recomputes the counts only when size or k change.
  void configure(cv::Size size, int k);
  // dst (CV_32F, allocated once per size) = window sums of src (CV_32F of the configured size).
  // Column sums run down the image (add the entering row, drop the leaving one) and are re-summed directly every k
  // rows, so float rounding cannot drift further than k rows; row sums are direct (k adds, vectorised).
  void sum(const cv::Mat& src, cv::Mat& dst);
  const std::vector<float>& inverse_row_counts() const { return inv_rows_; }
  const std::vector<float>& inverse_col_counts() const { return inv_cols_; }
  int k() const { return k_; }

 private:
  cv::Size size_{0, 0};
  int k_ = 0, before_ = 0, after_ = 0;
  std::vector<float> inv_rows_, inv_cols_;
  std::vector<float> padded_;  // one row of column sums with `before_` zeros in front and `after_` behind
};

}  // namespace focusdepth
