#pragma once
// Accuracy figures of `focusdepth eval`, in the thesis's terms (coverage, average distance, standard deviation,
// error over a region of interest: Table 3.1, Appendix B) and in shape-from-focus benchmark terms (correlation, RMSE,
// RMSE after an affine fit, against a ground-truth map).
#include <opencv2/core.hpp>

#include <cstddef>
#include <limits>

namespace focusdepth {

inline constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

struct RoiStats {
  std::size_t pixels = 0;  // in the region
  std::size_t known = 0;   // of those, with a finite depth
  double coverage = 0;     // known / pixels
  double mean = kNaN, stddev = kNaN;  // over the known pixels (population standard deviation)
  double error = kNaN;     // |mean − truth| / truth
};

// depth: CV_32F (NaN unknown); mask: CV_8U, non-zero = in the region, same size.
RoiStats roi_stats(const cv::Mat& depth, const cv::Mat& mask, double truth);

// CV_8U mask of the pixels where |gt − value| <= tolerance (NaN never matches).
cv::Mat mask_where_equal(const cv::Mat& gt, double value, double tolerance);

struct Agreement {
  std::size_t compared = 0;  // pixels finite in both maps
  double coverage = 0;       // compared / pixels finite in the truth
  double correlation = kNaN; // Pearson
  double rmse = kNaN;        // sqrt(mean((estimate − truth)²))
  double affine_rmse = kNaN; // the same after the least-squares fit truth ≈ a·estimate + b
};

// estimate, truth: CV_32F of the same size; only pixels finite in both are compared.
Agreement agreement(const cv::Mat& estimate, const cv::Mat& truth);

}  // namespace focusdepth
