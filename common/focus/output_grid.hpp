#pragma once
// Where an operator's own samples sit in the frame, and their bilinear resampling at the centres of the output cells.
// Output cell (r, c) of stride s covers pixels [r*s, (r+1)*s) and is centred at r*s + (s-1)/2; native sample i is
// centred at origin + step*i (VWC: step 2, origin 0.5 — the level-1 bands; the classic measures: step 1, origin 0).
#include <opencv2/core.hpp>

#include <vector>

namespace focusdepth {

struct NativeGrid {
  double step = 1.0;
  double origin = 0.0;
};

cv::Size strided_size(cv::Size frame, int stride);  // ceil(W/stride) x ceil(H/stride)

class GridResampler {
 public:
  // Recomputes the taps only when something changed.
  void configure(cv::Size native, NativeGrid grid, cv::Size out, int stride);
  // True when every output cell centre falls exactly on a native sample of the same index (a plain copy).
  bool identity() const { return identity_; }
  // out (CV_32F, allocated once per size) = native (CV_32F) interpolated; positions beyond the ends take the end value.
  void resample(const cv::Mat& native, cv::Mat& out);
  // Row r of that output alone, into out (out.width samples); it reads native rows up to needed_native_rows(r) - 1,
  // so a caller making native row by row can resample each output row as soon as its rows are there.
  void resample_row(const cv::Mat& native, int r, float* out);
  int needed_native_rows(int r) const { return row_taps_[r].i1 + 1; }

 private:
  struct Tap {
    int i0 = 0, i1 = 0;
    float w1 = 0;  // weight of i1; i0 gets 1 - w1
  };
  static std::vector<Tap> taps(int native, int out, NativeGrid grid, int stride);

  cv::Size native_{0, 0}, out_{0, 0};
  NativeGrid grid_;
  int stride_ = 0;
  bool identity_ = false;
  std::vector<Tap> row_taps_, col_taps_;
  std::vector<float> row_;  // one row interpolated down the columns
  int doubled_pairs_ = 0;   // output columns 1 .. 2*doubled_pairs_ follow the doubling pattern (resample's fast path)
};

}  // namespace focusdepth
