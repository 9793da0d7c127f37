#include "focusdepth/eval/eval_reliability.hpp"

#include <algorithm>
#include <cmath>

#include "depth/confidence_calibration.hpp"

namespace focusdepth {

void ReliabilityTable::add(const cv::Mat& depth, const cv::Mat& confidence, const cv::Mat& truth) {
  CV_Assert(depth.type() == CV_32F && confidence.type() == CV_32F && truth.type() == CV_32F);
  CV_Assert(depth.size() == confidence.size() && depth.size() == truth.size());
  std::array<Bin, kBins> local{};
  for (int y = 0; y < depth.rows; ++y) {
    const float* d = depth.ptr<float>(y);
    const float* c = confidence.ptr<float>(y);
    const float* t = truth.ptr<float>(y);
    for (int x = 0; x < depth.cols; ++x) {
      if (!std::isfinite(d[x]) || !std::isfinite(t[x]) || !(t[x] > 0)) continue;
      Bin& b = local[static_cast<std::size_t>(std::clamp(static_cast<int>(c[x] * kBins), 0, kBins - 1))];
      ++b.pixels;
      b.within += std::abs(d[x] - t[x]) <= kConfidenceTolerance * t[x];
      b.confidence_sum += c[x];
    }
  }
  const std::lock_guard<std::mutex> lock(mutex_);
  for (int i = 0; i < kBins; ++i) {
    bins_[i].pixels += local[i].pixels;
    bins_[i].within += local[i].within;
    bins_[i].confidence_sum += local[i].confidence_sum;
  }
}

std::array<ReliabilityTable::Bin, ReliabilityTable::kBins> ReliabilityTable::bins() const {
  const std::lock_guard<std::mutex> lock(mutex_);
  return bins_;
}

void ReliabilityTable::print(std::FILE* out, const std::string& title) const {
  const auto b = bins();
  std::size_t total = 0, within = 0;
  double predicted = 0;
  for (const Bin& bin : b) total += bin.pixels, within += bin.within, predicted += bin.confidence_sum;
  if (total == 0) return;
  std::fprintf(out,
               "\nReliability of the confidence, %s (P(depth within %.0f %% of the truth); all pixels with a depth)\n",
               title.c_str(), 100 * kConfidenceTolerance);
  std::fprintf(out, "confidence | pixels     | observed within | mean confidence\n");
  for (int i = 0; i < kBins; ++i) {
    if (b[i].pixels == 0) continue;
    std::fprintf(out, "%.1f-%.1f    | %10zu | %7.3f         | %7.3f\n", i / double(kBins), (i + 1) / double(kBins),
                 b[i].pixels, double(b[i].within) / b[i].pixels, b[i].confidence_sum / b[i].pixels);
  }
  std::fprintf(out, "all        | %10zu | %7.3f         | %7.3f\n", total, double(within) / total, predicted / total);
}

ReliabilityTable& eval_reliability_table(DepthMethod method) {
  static ReliabilityTable tables[3];
  return tables[static_cast<int>(method)];
}

void print_eval_reliability_tables(std::FILE* out) {
  for (const DepthMethod m : {DepthMethod::heisenberg, DepthMethod::model, DepthMethod::gauss})
    eval_reliability_table(m).print(out, depth_method_name(m));
}

}  // namespace focusdepth
