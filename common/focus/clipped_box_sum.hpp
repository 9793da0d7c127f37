#pragma once
// Sums over k x k windows clipped to the image: the window of sample (a, b) is rows a-(k-1)/2 .. a+k/2 and the same
// columns, cut at the borders, so a border sample averages only real samples (no invented mirror data). The sample
// count is separable, so a window mean is sum * inverse_row_count(a) * inverse_col_count(b).
#include <opencv2/core.hpp>

#include <algorithm>
#include <initializer_list>
#include <vector>

#include "focus/box_sum_kernels.hpp"

namespace focusdepth {

class ClippedBoxSum {
 public:
  // Recomputes the counts only when size or k change.
  void configure(cv::Size size, int k);
  // dst (CV_32F, allocated once per size) = window sums of src (CV_32F of the configured size).
  // Column sums run down the image (add the entering row, drop the leaving one) and are re-summed directly every k
  // rows, so float rounding cannot drift further than k rows; row sums are direct (k adds, vectorised).
  void sum(const cv::Mat& src, cv::Mat& dst);
  // The window sums of up to kMaxSources images of the configured size, one output row at a time, so a caller that
  // combines them reads them while they are still in cache: row_done(a, sums) gets row a of each source's sums in
  // source order (sums[i][c], valid during the call). (VWC sums its bands as they are made: DetailVarianceStream.)
  static constexpr int kMaxSources = 4;
  template <class RowFn>
  void sum_rows(std::initializer_list<const cv::Mat*> sources, RowFn&& row_done);
  const std::vector<float>& inverse_row_counts() const { return win_.inv_rows; }
  const std::vector<float>& inverse_col_counts() const { return win_.inv_cols; }
  int k() const { return win_.k; }

 private:
  detail::ClippedWindows win_;
  // Source i's column sums for output row a into its padded row, then their row sums into its output row.
  void advance(int a, const cv::Mat& src, int i);
  float* padded(int i) { return padded_.data() + static_cast<std::size_t>(i) * (win_.size.width + win_.k); }
  float* out_row(int i) { return out_rows_.data() + static_cast<std::size_t>(i) * win_.size.width; }

  // Per source: one row of column sums with `before` zeros in front and `after` behind, and one row of window sums.
  std::vector<float> padded_, out_rows_;
};

template <class RowFn>
void ClippedBoxSum::sum_rows(std::initializer_list<const cv::Mat*> sources, RowFn&& row_done) {
  CV_Assert(static_cast<int>(sources.size()) <= kMaxSources);
  for (const cv::Mat* s : sources) CV_Assert(s->type() == CV_32F && s->size() == win_.size);
  const float* sums[kMaxSources] = {};
  for (int a = 0; a < win_.size.height; ++a) {
    int i = 0;
    for (const cv::Mat* s : sources) {
      advance(a, *s, i);
      sums[i] = out_row(i);
      ++i;
    }
    row_done(a, static_cast<const float* const*>(sums));
  }
}

}  // namespace focusdepth
