#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <stdexcept>
#include <vector>

#include "depth/confidence_calibration.hpp"

using namespace focusdepth;

namespace {

PeakEvidence evidence(double ratio, double spread, bool auto_ok) {
  PeakEvidence e;
  e.log_peak_to_floor = std::log(ratio);
  e.spread_ratio = spread;
  e.auto_accepts = auto_ok;
  return e;
}

}  // namespace

// More evidence never lowers the confidence: a higher peak over its floor, a more compact peak, the auto rule's
// acceptance; and it is a probability.
TEST(ConfidenceCalibration, MonotoneInTheEvidenceAndWithinZeroAndOne) {
  for (const bool auto_ok : {false, true}) {
    for (double spread = 0.0; spread <= 6.0; spread += 0.05) {
      double last = -1;
      for (double ratio = 1.0; ratio < 1e7; ratio *= 1.3) {
        const double c = heisenberg_confidence(evidence(ratio, spread, auto_ok));
        EXPECT_GE(c, 0.0);
        EXPECT_LE(c, 1.0);
        EXPECT_GE(c, last) << ratio << " " << spread;
        last = c;
        EXPECT_LE(heisenberg_confidence(evidence(ratio, spread + 0.05, auto_ok)), c + 1e-12);
        if (!auto_ok) {
          EXPECT_LE(c, heisenberg_confidence(evidence(ratio, spread, true)));
        }
      }
    }
  }
  EXPECT_EQ(heisenberg_confidence(evidence(INFINITY, 0.3, true)), heisenberg_confidence(evidence(1e12, 0.3, true)));
}

TEST(ConfidenceCalibration, KeptCellsAreMoreConfidentThanRejectedOnesAndCutOffPeaksHaveNone) {
  EXPECT_GT(heisenberg_confidence(evidence(20, 0.35, true)), 0.8);
  EXPECT_LT(heisenberg_confidence(evidence(1.5, 2.0, false)), 0.1);
  PeakEvidence cut = evidence(1e3, 0.3, true);
  cut.cut_off = true;
  EXPECT_EQ(heisenberg_confidence(cut), 0.0);
  EXPECT_EQ(heisenberg_confidence(evidence(20, NAN, true)), 0.0);
}

TEST(ConfidenceCalibration, CutOffWhenThePeakIsWithinThreeQuartersOfItsWidthOfAnEnd) {
  // Axis 0.1 .. 2.0 diopters; a peak 0.2 wide.
  EXPECT_TRUE(peak_cut_off(0.2, 0.2, 0.1, 2.0));   // half a width from the far end: a flat top cut by it
  EXPECT_FALSE(peak_cut_off(0.3, 0.2, 0.1, 2.0));  // a width inside
  EXPECT_TRUE(peak_cut_off(1.9, 0.2, 2.0, 0.1));   // either end, either order
  EXPECT_FALSE(peak_cut_off(1.0, 0.2, 0.1, 2.0));
  EXPECT_TRUE(peak_cut_off(NAN, 0.2, 0.1, 2.0));
}

TEST(MonotoneTable, InterpolatesBetweenKnotsAndIsFlatBeyond) {
  const MonotoneTable t({{0.0, 0.1}, {1.0, 0.5}, {3.0, 0.9}});
  EXPECT_DOUBLE_EQ(t(-5), 0.1);
  EXPECT_DOUBLE_EQ(t(0.5), 0.3);
  EXPECT_DOUBLE_EQ(t(2.0), 0.7);
  EXPECT_DOUBLE_EQ(t(9), 0.9);
  EXPECT_EQ(t(NAN), 0.0);
  EXPECT_THROW(MonotoneTable({{0.0, 0.5}, {1.0, 0.4}}), std::invalid_argument);  // falling
  EXPECT_THROW(MonotoneTable({{1.0, 0.1}, {1.0, 0.4}}), std::invalid_argument);  // not ascending
  EXPECT_THROW(MonotoneTable({{0.0, 1.5}}), std::invalid_argument);
  EXPECT_THROW(MonotoneTable(std::vector<std::pair<double, double>>{}), std::invalid_argument);
}

// On a synthetic set whose true probability is a known monotone function of the score, the isotonic fit is monotone
// and its binned prediction matches the observed rate on a fresh sample of the same law (a reliability table).
TEST(MonotoneTable, FitIsMonotoneAndReliableOnASyntheticSet) {
  std::mt19937 rng(5);
  std::normal_distribution<double> score(0.0, 2.0);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const auto truth = [](double s) { return 1.0 / (1.0 + std::exp(-1.5 * (s - 0.5))); };
  auto sample = [&](int n) {
    std::vector<std::pair<double, bool>> out;
    for (int i = 0; i < n; ++i) {
      const double s = score(rng);
      out.emplace_back(s, u(rng) < truth(s));
    }
    return out;
  };
  const MonotoneTable t = MonotoneTable::fit(sample(40000), 24);
  for (std::size_t i = 1; i < t.knots().size(); ++i) EXPECT_GE(t.knots()[i].second, t.knots()[i - 1].second);
  const auto fresh = sample(40000);
  double hits[10] = {}, predicted[10] = {}, count[10] = {};
  for (const auto& [s, y] : fresh) {
    const double p = t(s);
    const int b = std::min(9, static_cast<int>(p * 10));
    hits[b] += y, predicted[b] += p, ++count[b];
  }
  for (int b = 0; b < 10; ++b) {
    if (count[b] < 500) continue;
    EXPECT_NEAR(hits[b] / count[b], predicted[b] / count[b], 0.04) << "bin " << b;
  }
  // And a shuffled (falling) law is pooled into a monotone table, never followed.
  std::vector<std::pair<double, bool>> falling;
  for (int i = 0; i < 1000; ++i) falling.emplace_back(i, i < 500);
  const MonotoneTable flat = MonotoneTable::fit(falling, 10);
  EXPECT_NEAR(flat(0), 0.5, 1e-12);
  EXPECT_NEAR(flat(999), 0.5, 1e-12);
}

TEST(FitLogistic, RecoversTheWeightsOfALogisticLaw) {
  std::mt19937 rng(7);
  std::normal_distribution<double> f(0.0, 1.0);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<std::vector<double>> x;
  std::vector<bool> y;
  for (int i = 0; i < 20000; ++i) {
    const double a = f(rng), b = f(rng);
    x.push_back({a, b});
    y.push_back(u(rng) < 1.0 / (1.0 + std::exp(-(0.5 + 2.0 * a - 1.0 * b))));
  }
  const auto w = fit_logistic(x, y);
  ASSERT_EQ(w.size(), 3u);
  EXPECT_NEAR(w[0], 0.5, 0.1);
  EXPECT_NEAR(w[1], 2.0, 0.1);
  EXPECT_NEAR(w[2], -1.0, 0.1);
}
