#include "depth/confidence_calibration.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <opencv2/core.hpp>

namespace focusdepth {
namespace {

// Fit by the procedure in docs/confidence.md (logistic regression, then isotonic regression on the score) on gaussian
// and pillbox × default and B optics, seed 1, board at 1, 2, 4, 6, 8 m and the three objects.
// ln(peak/floor) is capped: beyond it the floor is zero or noise-free, which says nothing more.
constexpr double kMaxLogPeakToFloor = 12.0;
constexpr double kMaxSpreadRatio = 5.0;  // beyond: noise spread over the sweep either way
// The score's weights: fit_logistic on the cells the auto rule keeps (w0 is in the table). The auto rule's verdict
// adds a step larger than the rest of the score's range, so every kept cell scores above every rejected one.
constexpr double kScoreLogPeakToFloor = 0.3221;
constexpr double kScoreSpreadRatio = -1.3020;
constexpr double kScoreAutoAccepts = 20.0;
// Refit when auto took lumpy peaks inside the sweep (spread ratio up to 1.0; the lowest a kept cell can score is
// 20 + 0.3221 ln 4 − 1.3020 = 19.14): the rejected cells' table, flat over the gap, then the kept cells' from their
// lowest block on (isotonic over each side separately, so no block pools rejected with kept cells).
const MonotoneTable& heisenberg_table() {
  static const MonotoneTable t({{-1.0400, 0.0480},
                                {kScoreAutoAccepts - 1, 0.0480},  // flat over the gap between rejected and kept
                                {kScoreAutoAccepts - 0.9, 0.7929},
                                {19.7260, 0.7929},
                                {20.7588, 0.8510},
                                {21.2699, 0.8797},
                                {21.3281, 0.8947},
                                {21.3871, 0.9119},
                                {21.4548, 0.9195},
                                {21.5260, 0.9418},
                                {21.5938, 0.9607},
                                {21.6608, 0.9721},
                                {21.7287, 0.9810},
                                {21.7947, 0.9915},
                                {21.8473, 0.9957},
                                {21.9010, 0.9971},
                                {21.9732, 0.9986},
                                {22.1119, 1.0000}});
  return t;
}

}  // namespace

MonotoneTable::MonotoneTable(std::vector<std::pair<double, double>> knots) : knots_(std::move(knots)) {
  if (knots_.empty()) throw std::invalid_argument("MonotoneTable: no knots");
  for (std::size_t i = 0; i < knots_.size(); ++i) {
    const auto [s, p] = knots_[i];
    if (!std::isfinite(s) || !(p >= 0 && p <= 1)) throw std::invalid_argument("MonotoneTable: knot out of range");
    if (i > 0 && (!(s > knots_[i - 1].first) || p < knots_[i - 1].second))
      throw std::invalid_argument("MonotoneTable: knots not ascending or probabilities falling");
  }
}

double MonotoneTable::operator()(double score) const {
  if (knots_.empty() || std::isnan(score)) return 0.0;
  if (score <= knots_.front().first) return knots_.front().second;
  if (score >= knots_.back().first) return knots_.back().second;
  const auto hi = std::upper_bound(knots_.begin(), knots_.end(), score,
                                   [](double s, const std::pair<double, double>& k) { return s < k.first; });
  const auto lo = hi - 1;
  const double t = (score - lo->first) / (hi->first - lo->first);
  return lo->second + t * (hi->second - lo->second);
}

MonotoneTable MonotoneTable::fit(std::vector<std::pair<double, bool>> samples, std::size_t bins) {
  if (samples.empty()) throw std::invalid_argument("MonotoneTable::fit: no samples");
  std::sort(samples.begin(), samples.end());
  bins = std::clamp<std::size_t>(bins, 1, samples.size());
  struct Block {
    double score_sum, hits, count;
  };
  std::vector<Block> blocks;
  for (std::size_t b = 0; b < bins; ++b) {  // equal-count bins of the sorted scores
    const std::size_t i0 = b * samples.size() / bins, i1 = (b + 1) * samples.size() / bins;
    Block blk{0, 0, 0};
    for (std::size_t i = i0; i < i1; ++i) blk.score_sum += samples[i].first, blk.hits += samples[i].second, ++blk.count;
    if (blk.count > 0) blocks.push_back(blk);
    // Pool adjacent violators: merge while the rate falls.
    while (blocks.size() > 1) {
      Block& last = blocks.back();
      Block& prev = blocks[blocks.size() - 2];
      if (prev.hits / prev.count <= last.hits / last.count) break;
      prev.score_sum += last.score_sum, prev.hits += last.hits, prev.count += last.count;
      blocks.pop_back();
    }
  }
  std::vector<std::pair<double, double>> knots;
  for (const Block& b : blocks) {
    const double s = b.score_sum / b.count;
    if (!knots.empty() && !(s > knots.back().first)) {  // equal mean scores (ties): keep the later, higher rate
      knots.back().second = std::max(knots.back().second, b.hits / b.count);
      continue;
    }
    knots.emplace_back(s, b.hits / b.count);
  }
  return MonotoneTable(std::move(knots));
}

std::vector<double> fit_logistic(const std::vector<std::vector<double>>& features, const std::vector<bool>& outcome,
                                 int iterations) {
  const std::size_t d = features.empty() ? 1 : features.front().size() + 1;
  cv::Mat w = cv::Mat::zeros(static_cast<int>(d), 1, CV_64F);
  for (int it = 0; it < iterations; ++it) {
    cv::Mat grad = cv::Mat::zeros(static_cast<int>(d), 1, CV_64F),
            hess = cv::Mat::eye(static_cast<int>(d), static_cast<int>(d), CV_64F) * 1e-9;
    for (std::size_t k = 0; k < features.size(); ++k) {
      std::vector<double> x(d, 1.0);
      std::copy(features[k].begin(), features[k].end(), x.begin() + 1);
      double z = 0;
      for (std::size_t i = 0; i < d; ++i) z += w.at<double>(static_cast<int>(i)) * x[i];
      const double p = 1.0 / (1.0 + std::exp(-z)), r = (outcome[k] ? 1.0 : 0.0) - p, v = p * (1 - p);
      for (std::size_t i = 0; i < d; ++i) {
        grad.at<double>(static_cast<int>(i)) += r * x[i];
        for (std::size_t j = 0; j < d; ++j)
          hess.at<double>(static_cast<int>(i), static_cast<int>(j)) += v * x[i] * x[j];
      }
    }
    cv::Mat step;
    cv::solve(hess, grad, step, cv::DECOMP_CHOLESKY);
    w += step;
    if (cv::norm(step) < 1e-10) break;
  }
  return std::vector<double>(w.begin<double>(), w.end<double>());
}

double heisenberg_evidence_score(const PeakEvidence& e) {
  const double log_ratio = std::clamp(e.log_peak_to_floor, 0.0, kMaxLogPeakToFloor);  // NaN: below
  return kScoreLogPeakToFloor * log_ratio + kScoreSpreadRatio * std::min(e.spread_ratio, kMaxSpreadRatio) +
         (e.auto_accepts ? kScoreAutoAccepts : 0.0);
}

double heisenberg_confidence(const PeakEvidence& e) {
  if (e.cut_off || std::isnan(e.spread_ratio) || std::isnan(e.log_peak_to_floor)) return 0.0;
  return std::clamp(heisenberg_table()(heisenberg_evidence_score(e)), 0.0, 1.0);
}

}  // namespace focusdepth
