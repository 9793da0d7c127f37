#include "focus/classic_focus_measures.hpp"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>

#include "config/config_error.hpp"
#include "focus/frame_checks.hpp"

namespace focusdepth {
namespace {

// |2I - I(x-1) - I(x+1)| + |2I - I(y-1) - I(y+1)| with replicated borders.
void modified_laplacian(const cv::Mat& gray, cv::Mat& out) {
  const int rows = gray.rows, cols = gray.cols;
  out.create(gray.size(), CV_32F);
  for (int r = 0; r < rows; ++r) {
    const float* up = gray.ptr<float>(std::max(r - 1, 0));
    const float* mid = gray.ptr<float>(r);
    const float* down = gray.ptr<float>(std::min(r + 1, rows - 1));
    float* o = out.ptr<float>(r);
    for (int c = 0; c < cols; ++c) {
      const float left = mid[std::max(c - 1, 0)];
      const float right = mid[std::min(c + 1, cols - 1)];
      o[c] = std::abs(2 * mid[c] - left - right) + std::abs(2 * mid[c] - up[c] - down[c]);
    }
  }
}

}  // namespace

ClassicFocusMeasure::ClassicFocusMeasure(const FocusMeasureParams& p) : params_(p) {
  params_.validate();
  if (p.kind == FocusMeasureKind::vwc)
    throw ConfigError("ClassicFocusMeasure: vwc is VarianceOfWaveletCoefficients, not a classic measure");
}

cv::Size ClassicFocusMeasure::output_size(cv::Size frame) const { return strided_size(frame, params_.stride); }

void ClassicFocusMeasure::window_mean(const cv::Mat& src, cv::Mat& dst) {
  box_.sum(src, dst);
  const std::vector<float>& inv_r = box_.inverse_row_counts();
  const std::vector<float>& inv_c = box_.inverse_col_counts();
  for (int r = 0; r < dst.rows; ++r) {
    float* d = dst.ptr<float>(r);
    for (int c = 0; c < dst.cols; ++c) d[c] *= inv_r[r] * inv_c[c];
  }
}

void ClassicFocusMeasure::compute(const cv::Mat& frame, cv::Mat& fm) {
  detail::check_focus_frame(frame, params_.window);
  frame.convertTo(gray_, CV_32F);
  box_.configure(frame.size(), params_.window);
  output_.configure(frame.size(), NativeGrid{1.0, 0.0}, output_size(frame.size()), params_.stride);
  cv::Mat& native = output_.identity() ? fm : native_;
  switch (params_.kind) {
    case FocusMeasureKind::lapm:
      modified_laplacian(gray_, response_);
      window_mean(response_, native);
      break;
    case FocusMeasureKind::teng:
      cv::Sobel(gray_, gx_, CV_32F, 1, 0, 3, 1.0, 0.0, cv::BORDER_REPLICATE);
      cv::Sobel(gray_, gy_, CV_32F, 0, 1, 3, 1.0, 0.0, cv::BORDER_REPLICATE);
      response_.create(gray_.size(), CV_32F);
      for (int r = 0; r < gray_.rows; ++r) {
        const float* x = gx_.ptr<float>(r);
        const float* y = gy_.ptr<float>(r);
        float* o = response_.ptr<float>(r);
        for (int c = 0; c < gray_.cols; ++c) o[c] = x[c] * x[c] + y[c] * y[c];
      }
      window_mean(response_, native);
      break;
    default: {  // glva
      cv::multiply(gray_, gray_, squares_);
      window_mean(squares_, native);
      window_mean(gray_, sums_);
      for (int r = 0; r < native.rows; ++r) {
        float* o = native.ptr<float>(r);
        const float* m = sums_.ptr<float>(r);
        for (int c = 0; c < native.cols; ++c) {
          const float v = o[c] - m[c] * m[c];
          o[c] = v < 0.0f ? 0.0f : v;  // rounding can leave a flat window a hair below zero; NaN passes through
        }
      }
      break;
    }
  }
  if (!output_.identity()) output_.resample(native_, fm);
  detail::check_finite_measure(frame, fm);
}

}  // namespace focusdepth
