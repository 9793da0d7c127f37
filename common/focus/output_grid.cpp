#include "focus/output_grid.hpp"

#include <algorithm>
#include <cmath>

namespace focusdepth {

cv::Size strided_size(cv::Size frame, int stride) {
  return {(frame.width + stride - 1) / stride, (frame.height + stride - 1) / stride};
}

std::vector<GridResampler::Tap> GridResampler::taps(int native, int out, NativeGrid grid, int stride) {
  std::vector<Tap> t(out);
  for (int r = 0; r < out; ++r) {
    const double centre = r * stride + (stride - 1) / 2.0;
    const double u = std::clamp((centre - grid.origin) / grid.step, 0.0, static_cast<double>(native - 1));
    t[r].i0 = static_cast<int>(std::floor(u));
    t[r].i1 = std::min(t[r].i0 + 1, native - 1);
    t[r].w1 = static_cast<float>(u - t[r].i0);
  }
  return t;
}

void GridResampler::configure(cv::Size native, NativeGrid grid, cv::Size out, int stride) {
  if (native == native_ && out == out_ && stride == stride_ && grid.step == grid_.step && grid.origin == grid_.origin)
    return;
  native_ = native;
  out_ = out;
  grid_ = grid;
  stride_ = stride;
  row_taps_ = taps(native.height, out.height, grid, stride);
  col_taps_ = taps(native.width, out.width, grid, stride);
  identity_ = native == out;
  for (int r = 0; identity_ && r < out.height; ++r) identity_ = row_taps_[r].i0 == r && row_taps_[r].w1 == 0.0f;
  for (int c = 0; identity_ && c < out.width; ++c) identity_ = col_taps_[c].i0 == c && col_taps_[c].w1 == 0.0f;
  row_.resize(native.width);
}

void GridResampler::resample(const cv::Mat& native, cv::Mat& out) {
  CV_Assert(native.type() == CV_32F && native.size() == native_);
  out.create(out_, CV_32F);
  if (identity_) {
    native.copyTo(out);
    return;
  }
  for (int r = 0; r < out_.height; ++r) {
    const Tap& tr = row_taps_[r];
    const float* a = native.ptr<float>(tr.i0);
    const float* b = native.ptr<float>(tr.i1);
    const float w = tr.w1;
    for (int c = 0; c < native_.width; ++c) row_[c] = a[c] + w * (b[c] - a[c]);
    float* o = out.ptr<float>(r);
    for (int c = 0; c < out_.width; ++c) {
      const Tap& tc = col_taps_[c];
      o[c] = row_[tc.i0] + tc.w1 * (row_[tc.i1] - row_[tc.i0]);
    }
  }
}

}  // namespace focusdepth
