#pragma once
// The defocus PSF as a Gaussian of a given sigma (the thesis models it so, section 3.3.2), fast for any sigma: a
// direct separable Gaussian up to a few pixels, and for the tens of pixels of a far-out-of-focus layer a blur on a
// 2^n-times smaller image, reached and left through Gaussian pyramid levels whose own smoothing is counted in the
// sigma (variances add).
#include <opencv2/core.hpp>

namespace focusdepth {

// Writes into dst (resized to want.size() unless it already has that size and src's type, in which case it is
// filled in place) the region `want` of src blurred by a Gaussian of `sigma_px`. src is CV_32F with any number of
// channels, each blurred alike. Content beyond src counts as zero, so give src a margin of defocus_margin_px(sigma)
// around `want`. sigma_px < 0.2 copies. The large-sigma path matches a true Gaussian's variance and centroid and is
// near-Gaussian in shape. Scratch memory is per thread, so concurrent calls are safe.
void defocus_blur(const cv::Mat& src, cv::Mat& dst, double sigma_px, cv::Rect want);
inline void defocus_blur(const cv::Mat& src, cv::Mat& dst, double sigma_px) {
  defocus_blur(src, dst, sigma_px, cv::Rect(0, 0, src.cols, src.rows));
}

// Pixels a blur of sigma_px spreads a surface by (3 sigma, rounded up, plus one).
int defocus_margin_px(double sigma_px);

}  // namespace focusdepth
