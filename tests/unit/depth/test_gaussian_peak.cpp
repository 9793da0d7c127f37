#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "depth/gaussian_peak.hpp"

using namespace focusdepth;

namespace {
double gauss(double x, double mu, double w) { return 3.0 * std::exp(-(x - mu) * (x - mu) / (2 * w * w)); }
}  // namespace

TEST(GaussianPeak, RecoversTheVertexOfEvenlySpacedSamples) {
  for (double mu : {4.6, 5.0, 5.3, 5.49}) {
    const auto v = gaussian_peak(4, gauss(4, mu, 1.2), 5, gauss(5, mu, 1.2), 6, gauss(6, mu, 1.2));
    ASSERT_TRUE(v.has_value()) << mu;
    EXPECT_NEAR(*v, mu, 1e-12) << mu;
  }
}

TEST(GaussianPeak, RecoversTheVertexOfUnevenlySpacedSamplesInEitherDirection) {
  const double mu = 1.37, w = 0.2;
  const double x0 = 1.1, x1 = 1.3, x2 = 1.75;  // spacing 0.2 then 0.45
  auto v = gaussian_peak(x0, gauss(x0, mu, w), x1, gauss(x1, mu, w), x2, gauss(x2, mu, w));
  ASSERT_TRUE(v.has_value());
  EXPECT_NEAR(*v, mu, 1e-12);
  v = gaussian_peak(x2, gauss(x2, mu, w), x1, gauss(x1, mu, w), x0, gauss(x0, mu, w));  // descending abscissae
  ASSERT_TRUE(v.has_value());
  EXPECT_NEAR(*v, mu, 1e-12);
  // The evenly spaced shortcut x1 + h (l0 − l2) / (2 (l0 − 2 l1 + l2)) would be wrong here: check we are not it.
  const double l0 = std::log(gauss(x0, mu, w)), l1 = std::log(gauss(x1, mu, w)), l2 = std::log(gauss(x2, mu, w));
  const double shortcut = x1 + 0.2 * (l0 - l2) / (2 * (l0 - 2 * l1 + l2));
  EXPECT_GT(std::abs(shortcut - mu), 0.01);
}

TEST(GaussianPeak, VertexStaysBetweenTheChordMidpoints) {
  // With the centre sample the largest, a concave parabola peaks between the midpoints of its two chords, however
  // uneven the spacing: the refined depth never leaves the sampled peak's neighbourhood.
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> gap(0.01, 2.0), fall(0.0, 1.0);
  int refined = 0;
  for (int t = 0; t < 2000; ++t) {
    const double x0 = 0, x1 = gap(rng), x2 = x1 + gap(rng);
    const double y1 = 1.0, y0 = fall(rng), y2 = fall(rng);
    const auto v = gaussian_peak(x0, y0, x1, y1, x2, y2);
    if (!v) continue;
    ++refined;
    EXPECT_GE(*v, 0.5 * (x0 + x1) - 1e-12);
    EXPECT_LE(*v, 0.5 * (x1 + x2) + 1e-12);
  }
  EXPECT_GT(refined, 1900);
}

TEST(GaussianPeak, RefusesWhatHasNoPeak) {
  EXPECT_FALSE(gaussian_peak(0, 0.0, 1, 1.0, 2, 0.5).has_value());   // zero neighbour: log undefined
  EXPECT_FALSE(gaussian_peak(0, -1.0, 1, 1.0, 2, 0.5).has_value());  // missing neighbour marker
  EXPECT_FALSE(gaussian_peak(0, 1.0, 1, 1.0, 2, 1.0).has_value());   // flat: no curvature
  EXPECT_FALSE(gaussian_peak(0, 0.5, 2, 1.0, 1, 0.5).has_value());   // centre not between its neighbours
  EXPECT_FALSE(gaussian_peak(0, 0.5, 1, NAN, 2, 0.5).has_value());
}
