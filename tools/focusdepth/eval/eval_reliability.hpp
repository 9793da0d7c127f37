#pragma once
// The reliability table of `focusdepth eval`: does a depth pixel's confidence predict how often it is right?
// Confidence is the estimated probability that the depth is within 5 % of the truth (depth/confidence_calibration.hpp),
// so over the pixels whose confidence falls in a bin, the observed fraction within 5 % should match the bin's mean
// confidence. One table per estimator over every simulated sweep the eval ran (all pixels with a depth and a truth).
#include <array>
#include <cstddef>
#include <cstdio>
#include <mutex>
#include <string>

#include <opencv2/core.hpp>

#include "depth/depth_method.hpp"

namespace focusdepth {

class ReliabilityTable {
 public:
  static constexpr int kBins = 10;  // confidence [0, 0.1), …, [0.9, 1]
  struct Bin {
    std::size_t pixels = 0, within = 0;  // pixels in the bin; of those, within kConfidenceTolerance of the truth
    double confidence_sum = 0;
  };
  // depth, confidence, truth: CV_32F of one size (depth NaN unknown; truth NaN or inf where no surface). Thread-safe.
  void add(const cv::Mat& depth, const cv::Mat& confidence, const cv::Mat& truth);
  std::array<Bin, kBins> bins() const;
  // Nothing printed when no pixel was added.
  void print(std::FILE* out, const std::string& title) const;

 private:
  mutable std::mutex mutex_;
  std::array<Bin, kBins> bins_{};
};

// The eval's tables, one per estimator, filled by run_simulated_sweep and printed at the end of the thesis part.
ReliabilityTable& eval_reliability_table(DepthMethod method);
void print_eval_reliability_tables(std::FILE* out);

}  // namespace focusdepth
