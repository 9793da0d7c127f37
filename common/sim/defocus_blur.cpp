#include "sim/defocus_blur.hpp"

#include <algorithm>
#include <cmath>
#include <vector>
#include <opencv2/imgproc.hpp>

#include "sim/scratch_buffer.hpp"

namespace focusdepth {
namespace {

// Largest sigma blurred directly; beyond it the kernel (6 sigma + 1 taps) costs more than the pyramid detour.
constexpr double kDirectSigmaMax = 2.5;

int kernel_size(double sigma) { return 2 * static_cast<int>(std::ceil(3.0 * sigma)) + 1; }

}  // namespace

int defocus_margin_px(double sigma_px) { return static_cast<int>(std::ceil(3.0 * std::max(0.0, sigma_px))) + 1; }

void defocus_blur(const cv::Mat& src, cv::Mat& dst, double sigma_px, cv::Rect want) {
  CV_Assert(src.depth() == CV_32F);
  CV_Assert((want & cv::Rect(0, 0, src.cols, src.rows)) == want && !want.empty());
  thread_local cv::Mat padded_pool, blurred_pool, enlarged_pool, direct_pool;

  if (sigma_px < 0.2) {
    src(want).copyTo(dst);
    return;
  }
  if (sigma_px <= kDirectSigmaMax) {
    const int k = kernel_size(sigma_px);
    cv::Mat out = scratch_view(direct_pool, src.size(), src.type());
    cv::GaussianBlur(src, out, cv::Size(k, k), sigma_px, sigma_px, cv::BORDER_CONSTANT | cv::BORDER_ISOLATED);
    out(want).copyTo(dst);
    return;
  }
  // n pyramid levels with sigma/2^n in (1.25, 2.5]. Each cv::pyrDown and cv::pyrUp filters with the binomial
  // [1 4 6 4 1]/16 (variance 1 px² at the finer of its two levels) and keeps every point's centroid where it was,
  // so down and up through level l add 2·4^l full-resolution px²; the Gaussian on the smallest level adds the rest.
  int n = 0;
  while (sigma_px / (1 << n) > kDirectSigmaMax) ++n;
  const int f = 1 << n;
  const double added = 2.0 * (static_cast<double>(f) * f - 1.0) / 3.0;  // Σ_{l<n} 2·4^l
  const double small_sigma = std::sqrt(sigma_px * sigma_px - added) / f;

  // Zero padding of 4 small pixels, a multiple of f, makes content beyond src zero at every level (the pyramid
  // functions can only reflect at their borders) and keeps level coordinates aligned: small j ↔ padded f·j.
  const int pad = 4 * f;
  const cv::Size padded_size(((src.cols + 2 * pad + f - 1) / f) * f, ((src.rows + 2 * pad + f - 1) / f) * f);
  thread_local std::vector<cv::Mat> level_pools(16);
  cv::Mat level = scratch_view(padded_pool, padded_size, src.type());
  cv::copyMakeBorder(src, level, pad, padded_size.height - src.rows - pad, pad, padded_size.width - src.cols - pad,
                     cv::BORDER_CONSTANT | cv::BORDER_ISOLATED, cv::Scalar::all(0));
  for (int l = 1; l <= n; ++l) {
    const cv::Size half((level.cols + 1) / 2, (level.rows + 1) / 2);
    cv::Mat next = scratch_view(level_pools[static_cast<std::size_t>(l)], half, src.type());
    cv::pyrDown(level, next, half);
    level = next;
  }
  cv::Mat blurred = scratch_view(blurred_pool, level.size(), src.type());
  const int k = kernel_size(small_sigma);
  cv::GaussianBlur(level, blurred, cv::Size(k, k), small_sigma, small_sigma,
                   cv::BORDER_CONSTANT | cv::BORDER_ISOLATED);

  // Enlarge only the small pixels that `want` needs, plus 3 each side so pyrUp's reflected borders stay outside.
  const cv::Rect want_padded = want + cv::Point(pad, pad);
  const int x0 = std::max(0, want_padded.x / f - 3), y0 = std::max(0, want_padded.y / f - 3);
  const int x1 = std::min(blurred.cols, (want_padded.x + want_padded.width + f - 1) / f + 3);
  const int y1 = std::min(blurred.rows, (want_padded.y + want_padded.height + f - 1) / f + 3);
  cv::Mat up = blurred(cv::Rect(x0, y0, x1 - x0, y1 - y0));
  for (int l = n - 1; l >= 0; --l) {
    const cv::Size twice(up.cols * 2, up.rows * 2);
    cv::Mat next = scratch_view(l == 0 ? enlarged_pool : level_pools[static_cast<std::size_t>(l) + 8], twice,
                                src.type());
    cv::pyrUp(up, next, twice);
    up = next;
  }
  up(want_padded - cv::Point(x0 * f, y0 * f)).copyTo(dst);
}

}  // namespace focusdepth
