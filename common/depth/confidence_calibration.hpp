#pragma once
// What a depth pixel's confidence means (confidence.tiff, DepthMap::confidence, brake_monitor's min_confidence):
// the estimated PROBABILITY that its depth is within kConfidenceTolerance (5 %) of the truth, |d − d_true| <=
// 0.05 · d_true. Binned over many pixels, the confidence predicts the fraction of them that are that close
// (`focusdepth eval` prints that reliability table; docs/confidence.md).
//
// Heisenberg: from the sweep's own evidence for the cell, the two ratios the auto rule reads (depth_threshold.hpp) —
// how far the peak stands above the curve's floor and how compact the peak is on the diopter axis — both free of
// gain, exposure, optics, PSF and plane spacing. A score linear in ln(peak/floor) and the spread ratio (its weights
// fit by logistic regression) goes through a monotone table (isotonic regression of the outcome on the score), so
// the confidence never falls when the evidence improves, and stays in [0, 1]. Weights and table were fit on
// gaussian and pillbox PSFs × the default optics and optics "B", seed 1, and validated on pillbox_gaussian, seed 2
// (docs/confidence.md has the commands and the held-out table). A peak cut off by the sweep's end (the surface may
// lie beyond it) has confidence 0. Cells the auto rule would reject score below every cell it keeps (so the same
// confidence serves every threshold).
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <utility>
#include <vector>

namespace focusdepth {

inline constexpr double kConfidenceTolerance = 0.05;  // relative depth error the probability is about

// A monotone non-decreasing, piecewise-linear map from a score to a probability, constant beyond its end knots.
class MonotoneTable {
 public:
  MonotoneTable() = default;
  // knots: (score, probability), scores strictly ascending, probabilities non-decreasing in [0, 1]. Throws
  // std::invalid_argument otherwise.
  explicit MonotoneTable(std::vector<std::pair<double, double>> knots);
  double operator()(double score) const;
  const std::vector<std::pair<double, double>>& knots() const { return knots_; }

  // Isotonic regression (pool adjacent violators) of the outcomes on the scores, over at most `bins` equal-count
  // bins of the sorted scores (each knot: the bin's mean score, its pooled outcome rate). At least one sample.
  static MonotoneTable fit(std::vector<std::pair<double, bool>> samples, std::size_t bins = 24);

 private:
  std::vector<std::pair<double, double>> knots_;
};

// Logistic regression P(outcome) = 1 / (1 + exp(−(w0 + Σ w_i f_i))) by Newton's method, for choosing a score's
// weights offline. features[k]: sample k's features (all the same length). Returns w0, w1, ….
std::vector<double> fit_logistic(const std::vector<std::vector<double>>& features, const std::vector<bool>& outcome,
                                 int iterations = 25);

// A peak whose position is less than this many of its widths (PeakMoments::mass on the sweep's axis) from the sweep's
// first or last plane is cut off by the sweep: a surface beyond the far plane has a flat-topped curve over the last
// planes whose centroid sits half its width inside. Measured (training set below): 1 % of such cells within 5 %,
// 59–93 % from 0.75 widths on.
inline constexpr double kCutOffMargin = 0.75;

// True when a peak at `position` of width `width` (both on the sweep's axis, whose ends are `front` and `back`) may
// be cut off by the sweep's end.
inline bool peak_cut_off(double position, double width, double front, double back) {
  const double margin = std::min(std::abs(position - front), std::abs(position - back));
  return !(margin >= kCutOffMargin * width);  // NaN: cut off
}

// One Heisenberg cell's evidence.
struct PeakEvidence {
  double log_peak_to_floor = 0;  // ln(max / min) of the focus curve (+inf for a zero floor)
  double spread_ratio = 0;       // PeakMoments::spread_ratio(): ≈0.3–0.4 for one clean peak
  bool cut_off = false;          // the maximum on the sweep's first or last plane, or peak_cut_off()
  bool auto_accepts = false;     // DepthThreshold::accepts_peak() on the same curve
};

// The score (larger = more evidence; monotone increasing in log_peak_to_floor, decreasing in spread_ratio).
double heisenberg_evidence_score(const PeakEvidence& e);
// The calibrated confidence: P(|relative error| <= kConfidenceTolerance), in [0, 1].
double heisenberg_confidence(const PeakEvidence& e);

}  // namespace focusdepth
