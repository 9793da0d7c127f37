#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <numeric>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "../error_of.hpp"
#include "config/config_error.hpp"
#include "depth/heisenberg/heisenberg_accumulator.hpp"
#include "depth/plane_position.hpp"

using namespace focusdepth;

namespace {

// A focus stack: stack[p-1] is plane p's focus-measure map.
using Stack = std::vector<cv::Mat>;

float gaussian(double x, double mu, double width, double amplitude) {
  return static_cast<float>(amplitude * std::exp(-(x - mu) * (x - mu) / (2 * width * width)));
}

// Focus distances uneven in diopters (jittered around a uniform-diopter sweep), far to near.
std::vector<double> uneven_distances(int n, std::uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> jitter(-0.3, 0.3);
  std::vector<double> d;
  const double near_dpt = 2.0, far_dpt = 0.1, step = (near_dpt - far_dpt) / (n - 1);
  for (int i = 0; i < n; ++i) d.push_back(1.0 / (far_dpt + step * (i + jitter(rng))));
  return d;
}

// Cells with Gaussian focus curves of random peak, width and height, some flat, some noise, some all zero.
Stack mixed_stack(cv::Size size, int n, std::uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> mu(0.0, n + 1.0), width(0.8, 6.0), amp(0.5, 500.0), noise(0.0, 1.0);
  Stack stack(static_cast<std::size_t>(n));
  for (auto& m : stack) m.create(size, CV_32F);
  for (int y = 0; y < size.height; ++y) {
    for (int x = 0; x < size.width; ++x) {
      const int kind = (x + 3 * y) % 7;
      const double m = mu(rng), w = width(rng), a = amp(rng);
      for (int p = 1; p <= n; ++p) {
        float v = 0;
        if (kind == 5) v = static_cast<float>(a * noise(rng));  // noise
        else if (kind == 6) v = y == 0 ? 0.0f : 2.5f;            // all zero / flat
        else v = gaussian(p, m, w, a) + static_cast<float>(0.01 * noise(rng));
        stack[static_cast<std::size_t>(p - 1)].at<float>(y, x) = v;
      }
    }
  }
  return stack;
}

HeisenbergAccumulator accumulate(const Stack& stack, const std::vector<int>& order, std::vector<double> dist = {}) {
  HeisenbergAccumulator acc(stack[0].size(), static_cast<int>(stack.size()), std::move(dist));
  for (int p : order) acc.add(p, stack[static_cast<std::size_t>(p - 1)]);
  return acc;
}

std::vector<int> in_order(int n) {
  std::vector<int> o(static_cast<std::size_t>(n));
  std::iota(o.begin(), o.end(), 1);
  return o;
}

bool bit_identical(const cv::Mat& a, const cv::Mat& b) {
  if (a.size() != b.size() || a.type() != b.type()) return false;
  for (int y = 0; y < a.rows; ++y) {
    if (std::memcmp(a.ptr(y), b.ptr(y), a.cols * a.elemSize()) != 0) return false;
  }
  return true;
}

void expect_bit_identical(const DepthMap& a, const DepthMap& b) {
  EXPECT_TRUE(bit_identical(a.depth, b.depth));
  EXPECT_TRUE(bit_identical(a.confidence, b.confidence));
  EXPECT_TRUE(bit_identical(a.sigma2, b.sigma2));
  EXPECT_TRUE(bit_identical(a.peak_index, b.peak_index));
  EXPECT_EQ(a.coverage, b.coverage);
  EXPECT_EQ(a.metric, b.metric);
}

// The definition, computed the slow way over a stored stack, in double, sharing no code with the accumulator:
// argmax (first maximum), eq. 3.13 times n by direct summation, and the refined peak from a 3×3 linear solve of the
// parabola through (x, ln FM).
struct Reference {
  double depth, sigma2, peak;
};

std::optional<Reference> reference_cell(const Stack& stack, const std::vector<int>& planes, int x, int y,
                                        const std::vector<double>& dist, bool refine) {
  const int n_all = static_cast<int>(stack.size());
  auto fm = [&](int p) { return static_cast<double>(stack[static_cast<std::size_t>(p - 1)].at<float>(y, x)); };
  std::vector<bool> have(static_cast<std::size_t>(n_all) + 2, false);
  for (int p : planes) have[static_cast<std::size_t>(p)] = true;
  int k = -1;
  double best = -1;
  for (int p = 1; p <= n_all; ++p) {
    if (have[static_cast<std::size_t>(p)] && fm(p) > best) best = fm(p), k = p;
  }
  if (!(best > 0)) return std::nullopt;
  double num = 0, energy = 0, spread = 0;
  for (int p : planes) {
    num += (p - k) * (p - k) * fm(p) * fm(p);
    energy += fm(p) * fm(p);
    spread += (p - k) * (p - k);
  }
  Reference r;
  r.sigma2 = spread > 0 ? static_cast<double>(planes.size()) * num / (energy * spread) : 1.0;
  const bool metric = !dist.empty();
  auto abscissa = [&](int p) { return metric ? 1.0 / dist[static_cast<std::size_t>(p - 1)] : double(p); };
  r.depth = metric ? dist[static_cast<std::size_t>(k - 1)] : k;
  r.peak = k;
  // A peak several planes wide: the centroid of (FM / max)^8 on the axis, each plane weighted by half the gap to
  // each neighbour in the full sweep.
  auto weight = [&](int p) { return 0.5 * std::abs(abscissa(std::min(p + 1, n_all)) - abscissa(std::max(p - 1, 1))); };
  double mass = 0, first = 0;
  for (int p : planes) {
    const double q = std::pow(fm(p) / best, 8);
    mass += weight(p) * q;
    first += weight(p) * abscissa(p) * q;
  }
  if (refine && k > 1 && k < n_all && mass >= 3 * weight(k)) {
    const double u = first / mass;
    r.depth = metric ? 1.0 / u : u;
    for (int p = 1; p < n_all; ++p) {
      if ((u - abscissa(p)) * (u - abscissa(p + 1)) <= 0) {
        r.peak = p + (u - abscissa(p)) / (abscissa(p + 1) - abscissa(p));
        break;
      }
    }
    return r;
  }
  if (refine && k > 1 && k < n_all && have[static_cast<std::size_t>(k - 1)] && have[static_cast<std::size_t>(k + 1)] &&
      fm(k - 1) > 0 && fm(k + 1) > 0) {
    cv::Matx33d a;
    cv::Vec3d b;
    for (int j = 0; j < 3; ++j) {
      const double xs = abscissa(k - 1 + j);
      a(j, 0) = xs * xs, a(j, 1) = xs, a(j, 2) = 1;
      b[j] = std::log(fm(k - 1 + j));
    }
    const cv::Vec3d c = a.solve(b, cv::DECOMP_LU);
    if (c[0] < 0) {
      double v = -c[1] / (2 * c[0]);
      v = std::clamp(v, std::min(abscissa(k - 1), abscissa(k + 1)), std::max(abscissa(k - 1), abscissa(k + 1)));
      r.depth = metric ? 1.0 / v : v;
      const int side = (v - abscissa(k)) * (abscissa(k + 1) - abscissa(k)) > 0 ? 1 : -1;
      r.peak = k + side * (v - abscissa(k)) / (abscissa(k + side) - abscissa(k));
    }
  }
  return r;
}

void expect_matches_reference(const DepthMap& got, const Stack& stack, const std::vector<int>& planes,
                              const std::vector<double>& dist, bool refine, double fixed_threshold = INFINITY) {
  int checked = 0;
  for (int y = 0; y < got.depth.rows; ++y) {
    for (int x = 0; x < got.depth.cols; ++x) {
      const auto r = reference_cell(stack, planes, x, y, dist, refine);
      if (!r) {
        EXPECT_TRUE(std::isnan(got.depth.at<float>(y, x)));
        EXPECT_TRUE(std::isnan(got.sigma2.at<float>(y, x)));
        continue;
      }
      ++checked;
      EXPECT_NEAR(got.sigma2.at<float>(y, x), r->sigma2, 2e-5 + 2e-4 * r->sigma2) << x << "," << y;
      EXPECT_NEAR(got.peak_index.at<float>(y, x), r->peak, 1e-3) << x << "," << y;
      if (std::abs(r->sigma2 - fixed_threshold) < 1e-4) continue;  // too close to call in float
      if (r->sigma2 > fixed_threshold) {
        EXPECT_TRUE(std::isnan(got.depth.at<float>(y, x))) << x << "," << y;
        EXPECT_EQ(got.confidence.at<float>(y, x), 0.0f);
        continue;
      }
      EXPECT_NEAR(got.depth.at<float>(y, x), r->depth, 1e-4 * std::abs(r->depth)) << x << "," << y;
      // A probability (confidence_calibration.hpp; its own tests check the mapping).
      EXPECT_GE(got.confidence.at<float>(y, x), 0.0f) << x << "," << y;
      EXPECT_LE(got.confidence.at<float>(y, x), 1.0f) << x << "," << y;
    }
  }
  EXPECT_GT(checked, 0);
}

using test::error_of;

}  // namespace

TEST(HeisenbergAccumulator, RefinedPeakRecoversNonIntegerPeaksInIndexUnits) {
  const int n = 40;
  const std::vector<double> truth = {7.0, 7.25, 7.5, 12.8, 20.37, 33.61};
  Stack stack(n, cv::Mat(1, static_cast<int>(truth.size()), CV_32F));
  for (auto& m : stack) m = cv::Mat(1, static_cast<int>(truth.size()), CV_32F);
  for (int p = 1; p <= n; ++p) {
    for (std::size_t c = 0; c < truth.size(); ++c) stack[p - 1].at<float>(0, int(c)) = gaussian(p, truth[c], 2.0, 80.0);
  }
  const auto acc = accumulate(stack, in_order(n));
  const DepthMap refined = acc.finish(DepthThreshold{});
  const DepthMap coarse = acc.finish(DepthThreshold{}, false);
  EXPECT_FALSE(refined.metric);
  double err_refined = 0, err_coarse = 0;
  for (std::size_t c = 0; c < truth.size(); ++c) {
    const double r = refined.depth.at<float>(0, int(c)), q = coarse.depth.at<float>(0, int(c));
    EXPECT_NEAR(r, truth[c], 1e-3) << c;
    EXPECT_NEAR(refined.peak_index.at<float>(0, int(c)), truth[c], 1e-3) << c;
    EXPECT_EQ(q, std::round(truth[c] - 1e-9)) << c;  // the sampled argmax (a tie at .5 goes to the lower plane)
    err_refined += std::abs(r - truth[c]);
    err_coarse += std::abs(q - truth[c]);
  }
  EXPECT_LT(err_refined, 0.01 * err_coarse);
}

TEST(HeisenbergAccumulator, RefinedDepthRecoversPeaksOnAnUnevenDiopterSweep) {
  const int n = 30;
  const auto dist = uneven_distances(n, 3);
  // True surfaces between planes; the focus curve is Gaussian in diopters (blur is symmetric there).
  const std::vector<double> truth_m = {0.62, 0.9, 1.37, 2.2, 3.3, 4.75};
  Stack stack(n);
  for (int p = 1; p <= n; ++p) {
    stack[p - 1] = cv::Mat(1, static_cast<int>(truth_m.size()), CV_32F);
    for (std::size_t c = 0; c < truth_m.size(); ++c) {
      stack[p - 1].at<float>(0, int(c)) = gaussian(1.0 / dist[p - 1], 1.0 / truth_m[c], 0.09, 40.0);
    }
  }
  const auto acc = accumulate(stack, in_order(n), dist);
  const DepthMap refined = acc.finish(DepthThreshold{});
  const DepthMap coarse = acc.finish(DepthThreshold{}, false);
  EXPECT_TRUE(refined.metric);
  for (std::size_t c = 0; c < truth_m.size(); ++c) {
    const double r = refined.depth.at<float>(0, int(c)), q = coarse.depth.at<float>(0, int(c));
    EXPECT_NEAR(r, truth_m[c], 1e-4 * truth_m[c]) << c;
    EXPECT_LT(std::abs(r - truth_m[c]), std::abs(q - truth_m[c])) << c;
    // The coarse depth is a plane's distance, the refined peak index lies within one plane of it.
    EXPECT_TRUE(std::any_of(dist.begin(), dist.end(), [&](double d) { return static_cast<float>(d) == q; }));
    EXPECT_NEAR(refined.peak_index.at<float>(0, int(c)), coarse.peak_index.at<float>(0, int(c)), 1.0);
  }
  expect_matches_reference(refined, stack, in_order(n), dist, true);
}

TEST(HeisenbergAccumulator, FlatAndNoiseCurvesGiveSigma2NearOneAndAreRejected) {
  const int n = 100;
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> noise(0.0, 1.0);
  const int cells = 60;  // 0..19 flat, 20..39 noise, 40..59 peaked
  Stack stack(n);
  for (int p = 1; p <= n; ++p) {
    stack[p - 1] = cv::Mat(1, cells, CV_32F);
    for (int c = 0; c < cells; ++c) {
      float v = 3.0f;
      if (c >= 20 && c < 40) v = static_cast<float>(10 * noise(rng));
      if (c >= 40) v = gaussian(p, 5.0 + 1.5 * (c - 40), 3.0, 10.0) + static_cast<float>(0.05 * noise(rng));
      stack[p - 1].at<float>(0, c) = v;
    }
  }
  const auto acc = accumulate(stack, in_order(n));
  const DepthMap none = acc.finish(DepthThreshold{});
  const DepthMap fixed = acc.finish(DepthThreshold::parse("fixed:0.2"));
  EXPECT_DOUBLE_EQ(none.coverage, 1.0);
  for (int c = 0; c < cells; ++c) {
    const float s2 = none.sigma2.at<float>(0, c);
    if (c < 20) {
      EXPECT_NEAR(s2, 1.0, 1e-5) << c;  // a flat curve is the normalisation's unit
      EXPECT_NEAR(none.confidence.at<float>(0, c), 0.0, 1e-2) << c;
    } else if (c < 40) {
      EXPECT_GT(s2, 0.6) << c;
      EXPECT_LT(s2, 1.6) << c;
    } else {
      EXPECT_LT(s2, 0.02) << c;
      EXPECT_GT(none.confidence.at<float>(0, c), 0.85) << c;
    }
    const bool kept = !std::isnan(fixed.depth.at<float>(0, c));
    EXPECT_EQ(kept, c >= 40) << c;
    if (kept) {
      EXPECT_EQ(fixed.depth.at<float>(0, c), none.depth.at<float>(0, c));
    } else {
      EXPECT_EQ(fixed.confidence.at<float>(0, c), 0.0f);
    }
  }
  EXPECT_NEAR(fixed.coverage, 20.0 / cells, 1e-12);
}

TEST(HeisenbergAccumulator, Sigma2DoesNotDependOnTheNumberOfPlanes) {
  // The same physical curve sampled by 50 and by 200 planes: the normalised σ² of a flat curve is 1 for both, and a
  // peak of the same relative width gives about the same value.
  auto sigma2_of = [](int n, bool flat) {
    Stack stack(n);
    for (int p = 1; p <= n; ++p) {
      stack[p - 1] = cv::Mat(1, 1, CV_32F);
      stack[p - 1].at<float>(0, 0) = flat ? 1.0f : gaussian(double(p) / n, 0.5, 0.05, 1.0);
    }
    return accumulate(stack, in_order(n)).finish(DepthThreshold{}).sigma2.at<float>(0, 0);
  };
  EXPECT_NEAR(sigma2_of(50, true), 1.0, 1e-6);
  EXPECT_NEAR(sigma2_of(200, true), 1.0, 1e-6);
  EXPECT_NEAR(sigma2_of(50, false), sigma2_of(200, false), 0.05 * sigma2_of(200, false));
}

TEST(HeisenbergAccumulator, VariableThresholdAllowsFartherSurfacesMoreSpread) {
  const int n = 100;
  Stack stack(n);
  for (int p = 1; p <= n; ++p) {
    stack[p - 1] = cv::Mat(1, 2, CV_32F);
    stack[p - 1].at<float>(0, 0) = gaussian(p, 20.0, 2.0, 10.0);  // near and sharp
    stack[p - 1].at<float>(0, 1) = gaussian(p, 80.0, 6.0, 10.0);  // far and wide (§3.2.3)
  }
  const auto acc = accumulate(stack, in_order(n));
  const DepthMap all = acc.finish(DepthThreshold{});
  const double near_s2 = all.sigma2.at<float>(0, 0), far_s2 = all.sigma2.at<float>(0, 1);
  ASSERT_LT(near_s2 * 4, far_s2);

  // A fixed bound between the two keeps only the near surface.
  DepthThreshold fixed;
  fixed.kind = DepthThreshold::Kind::fixed;
  fixed.value = 0.5 * (near_s2 + far_s2);
  const DepthMap f = acc.finish(fixed);
  EXPECT_FALSE(std::isnan(f.depth.at<float>(0, 0)));
  EXPECT_TRUE(std::isnan(f.depth.at<float>(0, 1)));

  // A bound rising with depth, below the far σ² at the near depth, keeps both.
  DepthThreshold variable;
  variable.kind = DepthThreshold::Kind::variable;
  variable.slope = 1.1 * far_s2 / 80.0;
  variable.shift = 0;
  const DepthMap v = acc.finish(variable);
  EXPECT_NEAR(v.depth.at<float>(0, 0), 20.0, 1e-3);
  EXPECT_NEAR(v.depth.at<float>(0, 1), 80.0, 1e-3);
  EXPECT_LT(variable.slope * 20.0, far_s2);  // the far curve placed at the near depth would have been rejected

  // A steeper bound with a negative shift: the near one falls out, the far one stays.
  variable.slope = 1.1 * far_s2 / 60.0;
  variable.shift = -variable.slope * 20.0 + 0.5 * near_s2;
  const DepthMap w = acc.finish(variable);
  EXPECT_TRUE(std::isnan(w.depth.at<float>(0, 0)));
  EXPECT_FALSE(std::isnan(w.depth.at<float>(0, 1)));
}

TEST(HeisenbergAccumulator, UnknownIsNanNeverZero) {
  const int n = 10;
  Stack stack(n);
  for (int p = 1; p <= n; ++p) {
    stack[p - 1] = cv::Mat(1, 3, CV_32F);
    stack[p - 1].at<float>(0, 0) = 0.0f;                      // no texture at all
    stack[p - 1].at<float>(0, 1) = 1.0f;                      // flat
    stack[p - 1].at<float>(0, 2) = gaussian(p, 4, 1.0, 5.0);  // a surface
  }
  const auto acc = accumulate(stack, in_order(n));
  const DepthMap none = acc.finish(DepthThreshold{});
  EXPECT_TRUE(std::isnan(none.depth.at<float>(0, 0)));  // no peak even without a threshold
  EXPECT_TRUE(std::isnan(none.sigma2.at<float>(0, 0)));
  EXPECT_TRUE(std::isnan(none.peak_index.at<float>(0, 0)));
  EXPECT_EQ(none.confidence.at<float>(0, 0), 0.0f);
  EXPECT_EQ(none.depth.at<float>(0, 1), 1.0f);  // flat: every plane ties, the first wins
  EXPECT_NEAR(none.coverage, 2.0 / 3.0, 1e-12);
  const DepthMap fixed = acc.finish(DepthThreshold::parse("fixed:0.5"));
  EXPECT_TRUE(std::isnan(fixed.depth.at<float>(0, 1)));
  EXPECT_NEAR(fixed.depth.at<float>(0, 2), 4.0, 1e-4);
  for (int c = 0; c < 3; ++c) {
    EXPECT_GE(fixed.confidence.at<float>(0, c), 0.0f);
    EXPECT_LE(fixed.confidence.at<float>(0, c), 1.0f);
  }
}

TEST(HeisenbergAccumulator, AnyArrivalOrderIsBitIdenticalAndEqualsTheBatchDefinition) {
  const int n = 37;
  const cv::Size size(23, 9);  // 23 = 5 vector blocks of 4 + a scalar tail of 3
  const Stack stack = mixed_stack(size, n, 5);
  const auto dist = uneven_distances(n, 9);
  for (const bool metric : {false, true}) {
    const std::vector<double> d = metric ? dist : std::vector<double>{};
    const auto reference_acc = accumulate(stack, in_order(n), d);
    const DepthMap reference = reference_acc.finish(DepthThreshold::parse("fixed:0.3"));
    const DepthMap reference_coarse = reference_acc.finish(DepthThreshold{}, false);
    expect_matches_reference(reference, stack, in_order(n), d, true, 0.3);
    expect_matches_reference(reference_coarse, stack, in_order(n), d, false);

    std::mt19937 rng(metric ? 21 : 22);
    std::vector<std::vector<int>> orders;
    auto reversed = in_order(n);
    std::reverse(reversed.begin(), reversed.end());
    orders.push_back(reversed);
    for (int t = 0; t < 6; ++t) {
      auto o = in_order(n);
      std::shuffle(o.begin(), o.end(), rng);
      orders.push_back(o);
    }
    for (const auto& order : orders) {
      const auto acc = accumulate(stack, order, d);
      expect_bit_identical(acc.finish(DepthThreshold::parse("fixed:0.3")), reference);
      expect_bit_identical(acc.finish(DepthThreshold{}, false), reference_coarse);
    }
  }
}

TEST(HeisenbergAccumulator, InOrderArrivalHoldsLessThanABatchReverseHoldsAll) {
  const int n = 12;
  const Stack stack = mixed_stack(cv::Size(5, 4), n, 1);
  HeisenbergAccumulator fwd(stack[0].size(), n);
  constexpr auto batch = HeisenbergAccumulator::kFoldBatch;
  for (int p = 1; p <= n; ++p) {
    fwd.add(p, stack[p - 1]);
    EXPECT_EQ(fwd.held_planes(), p == n ? 0u : static_cast<std::size_t>(p) % batch) << p;
  }
  HeisenbergAccumulator rev(stack[0].size(), n);
  for (int p = n; p >= 1; --p) {
    rev.add(p, stack[p - 1]);
    EXPECT_EQ(rev.held_planes(), p == 1 ? 0u : static_cast<std::size_t>(n - p + 1));
  }
  expect_bit_identical(fwd.finish(DepthThreshold{}), rev.finish(DepthThreshold{}));
}

TEST(HeisenbergAccumulator, KeepsItsOwnCopyOfEarlyMaps) {
  // The focus operator reuses its output buffer: a map held for later must not change with it.
  const int n = 6;
  const Stack stack = mixed_stack(cv::Size(8, 3), n, 4);
  HeisenbergAccumulator acc(stack[0].size(), n);
  cv::Mat buffer;
  for (int p : {2, 4, 6, 1, 3, 5}) {
    stack[p - 1].copyTo(buffer);
    acc.add(p, buffer);
    buffer.setTo(12345.0f);
  }
  expect_bit_identical(acc.finish(DepthThreshold{}), accumulate(stack, in_order(n)).finish(DepthThreshold{}));
}

TEST(HeisenbergAccumulator, IncompleteSweepUsesThePlanesReceived) {
  const int n = 20;
  const Stack stack = mixed_stack(cv::Size(14, 6), n, 8);
  std::vector<int> got;
  for (int p = 1; p <= n; ++p) {
    if (p != 3 && p != 11 && p != 12) got.push_back(p);
  }
  std::vector<int> shuffled = got;
  std::shuffle(shuffled.begin(), shuffled.end(), std::mt19937(2));
  auto acc = accumulate(stack, shuffled);
  EXPECT_FALSE(acc.complete());
  EXPECT_EQ(acc.planes_received(), n - 3);
  EXPECT_EQ(acc.missing_planes(), (std::vector<int>{3, 11, 12}));
  const DepthMap partial = acc.finish(DepthThreshold{});
  expect_matches_reference(partial, stack, got, {}, true);
  expect_bit_identical(partial, accumulate(stack, got).finish(DepthThreshold{}));  // order still does not matter
  EXPECT_EQ(acc.planes_received(), n - 3);  // finish() changed nothing

  // A flat curve over the planes received is still exactly the unit.
  HeisenbergAccumulator flat(cv::Size(1, 1), n);
  for (int p : got) flat.add(p, cv::Mat(1, 1, CV_32F, cv::Scalar(2.0)));
  EXPECT_NEAR(flat.finish(DepthThreshold{}).sigma2.at<float>(0, 0), 1.0, 1e-6);

  // The late planes complete it, and the result is that of the whole sweep.
  for (int p : {12, 3, 11}) acc.add(p, stack[p - 1]);
  EXPECT_TRUE(acc.complete());
  EXPECT_TRUE(acc.missing_planes().empty());
  expect_bit_identical(acc.finish(DepthThreshold{}), accumulate(stack, in_order(n)).finish(DepthThreshold{}));
}

TEST(HeisenbergAccumulator, NoRefinementNextToAMissingPlaneOrAtTheEnds) {
  const int n = 10;
  Stack stack(n);
  for (int p = 1; p <= n; ++p) {
    stack[p - 1] = cv::Mat(1, 3, CV_32F);
    stack[p - 1].at<float>(0, 0) = gaussian(p, 5.3, 1.5, 9.0);   // neighbour 6 will be missing
    stack[p - 1].at<float>(0, 1) = gaussian(p, 1.2, 1.5, 9.0);   // peak at the first plane
    stack[p - 1].at<float>(0, 2) = gaussian(p, 9.8, 1.5, 9.0);   // peak at the last plane
  }
  std::vector<int> got = {1, 2, 3, 4, 5, 7, 8, 9, 10};
  const DepthMap d = accumulate(stack, got).finish(DepthThreshold{});
  EXPECT_EQ(d.depth.at<float>(0, 0), 5.0f);
  EXPECT_EQ(d.depth.at<float>(0, 1), 1.0f);
  EXPECT_EQ(d.depth.at<float>(0, 2), 10.0f);
  EXPECT_EQ(d.peak_index.at<float>(0, 2), 10.0f);
}

TEST(HeisenbergAccumulator, OnePlaneIsNotLocalised) {
  HeisenbergAccumulator acc(cv::Size(2, 1), 1, {2.5});
  cv::Mat fm(1, 2, CV_32F);
  fm.at<float>(0, 0) = 4.0f;
  fm.at<float>(0, 1) = 0.0f;
  acc.add(1, fm);
  const DepthMap d = acc.finish(DepthThreshold{});
  EXPECT_EQ(d.sigma2.at<float>(0, 0), 1.0f);
  EXPECT_EQ(d.depth.at<float>(0, 0), 2.5f);
  EXPECT_TRUE(std::isnan(d.depth.at<float>(0, 1)));
  EXPECT_TRUE(std::isnan(acc.finish(DepthThreshold::parse("fixed:0.9")).depth.at<float>(0, 0)));
}

TEST(HeisenbergAccumulator, RejectsBadPlanesNamingThemAndStaysUnchanged) {
  const int n = 5;
  const cv::Size size(4, 3);
  const Stack stack = mixed_stack(size, n, 3);
  HeisenbergAccumulator acc(size, n);
  acc.add(2, stack[1]);
  const DepthMap before = acc.finish(DepthThreshold{});

  cv::Mat negative = stack[0].clone();
  negative.at<float>(2, 1) = -0.5f;
  cv::Mat not_finite = stack[0].clone();
  not_finite.at<float>(1, 3) = NAN;
  cv::Mat infinite = stack[0].clone();
  infinite.at<float>(0, 0) = INFINITY;
  cv::Mat huge = stack[0].clone();
  huge.at<float>(1, 2) = 2 * acc.max_focus_value();
  struct Case {
    int plane;
    cv::Mat fm;
    std::string expect;
  };
  const std::vector<Case> cases = {
      {0, stack[0], "plane 0: outside 1..5"},
      {6, stack[0], "plane 6: outside 1..5"},
      {-3, stack[0], "plane -3: outside"},
      {2, stack[1], "plane 2: added twice"},
      {1, cv::Mat(3, 5, CV_32F, cv::Scalar(1)), "plane 1: focus-measure map is 5x3 CV_32FC1, expected 4x3 CV_32FC1"},
      {1, cv::Mat(3, 4, CV_64F, cv::Scalar(1)), "plane 1: focus-measure map is 4x3 CV_64FC1"},
      {1, cv::Mat(3, 4, CV_32FC2, cv::Scalar(1)), "plane 1: focus-measure map is 4x3 CV_32FC2"},
      {1, cv::Mat(), "plane 1: focus-measure map is 0x0"},
      {1, negative, "plane 1: focus-measure value -0.5"},
      {1, not_finite, "at (3,1) is negative or not finite"},
      {1, infinite, "at (0,0) is above"},
      {1, huge, "at (2,1) is above"},
  };
  for (const auto& c : cases) {
    const std::string msg = error_of([&] { acc.add(c.plane, c.fm); });
    EXPECT_NE(msg.find(c.expect), std::string::npos) << "got: '" << msg << "' expected: " << c.expect;
  }
  EXPECT_EQ(acc.planes_received(), 1);
  expect_bit_identical(acc.finish(DepthThreshold{}), before);
  EXPECT_GT(acc.max_focus_value(), 1e16f);  // 5 planes: far above any real focus measure
  // Still usable: the rest of the sweep goes in.
  for (int p : {1, 3, 4, 5}) acc.add(p, stack[p - 1]);
  expect_bit_identical(acc.finish(DepthThreshold{}), accumulate(stack, in_order(n)).finish(DepthThreshold{}));
}

TEST(HeisenbergAccumulator, RejectsBadConstruction) {
  EXPECT_NE(error_of([] { HeisenbergAccumulator(cv::Size(0, 3), 4); }).find("size 0x3 is empty"), std::string::npos);
  EXPECT_NE(error_of([] { HeisenbergAccumulator(cv::Size(2, 2), 0); }).find("planes 0 is outside"), std::string::npos);
  EXPECT_NE(error_of([] { HeisenbergAccumulator(cv::Size(2, 2), 3, {1.0, 2.0}); }).find("2 focus distances for 3"),
            std::string::npos);
  EXPECT_NE(error_of([] { HeisenbergAccumulator(cv::Size(2, 2), 3, {1.0, 0.0, 3.0}); })
                .find("plane 2: focus distance"), std::string::npos);
  EXPECT_NE(error_of([] { HeisenbergAccumulator(cv::Size(2, 2), 3, {1.0, NAN, 3.0}); }).find("plane 2"),
            std::string::npos);
  EXPECT_NE(error_of([] { HeisenbergAccumulator(cv::Size(2, 2), 3, {1.0, 2.0, 2.0}); })
                .find("plane 3: focus distances are not strictly monotonic"), std::string::npos);
  EXPECT_TRUE(error_of([] { HeisenbergAccumulator(cv::Size(2, 2), 3, {3.0, 2.0, 1.0}); }).empty());
  EXPECT_NE(error_of([] { HeisenbergAccumulator(cv::Size(2, 2), 3).finish(DepthThreshold{}); })
                .find("before any plane"), std::string::npos);
}

TEST(HeisenbergAccumulator, AllInFocusTakesEachCellFromItsSharpestFrame) {
  const int n = 6;
  const cv::Size fm_size(5, 4);
  // The sharpest plane of cell (x, y) is 1 + (x + 2y) % n.
  Stack stack(n);
  for (int p = 1; p <= n; ++p) {
    stack[p - 1] = cv::Mat(fm_size, CV_32F);
    for (int y = 0; y < fm_size.height; ++y) {
      for (int x = 0; x < fm_size.width; ++x) {
        stack[p - 1].at<float>(y, x) = gaussian(p, 1 + (x + 2 * y) % n, 0.7, 3.0);
      }
    }
  }
  // Frames at stride 2 whose pixels say which plane they came from; full size exact, cut short and overhanging.
  for (const cv::Size frame_size : {cv::Size(10, 8), cv::Size(9, 7), cv::Size(11, 9)}) {
    for (const int type : {CV_8U, CV_16U, CV_32F}) {
      std::vector<cv::Mat> frames;
      for (int p = 1; p <= n; ++p) frames.emplace_back(frame_size, type, cv::Scalar(10 * p));
      for (const auto& order : {std::vector<int>{1, 2, 3, 4, 5, 6}, std::vector<int>{5, 2, 6, 1, 4, 3}}) {
        HeisenbergAccumulator acc(fm_size, n);
        for (int p : order) acc.add(p, stack[p - 1], frames[p - 1]);
        const cv::Mat aif = acc.all_in_focus();
        ASSERT_EQ(aif.size(), frame_size);
        ASSERT_EQ(aif.type(), type);
        cv::Mat aif64;
        aif.convertTo(aif64, CV_64F);
        for (int y = 0; y < frame_size.height; ++y) {
          for (int x = 0; x < frame_size.width; ++x) {
            const int cx = std::min(x / 2, fm_size.width - 1), cy = std::min(y / 2, fm_size.height - 1);
            EXPECT_EQ(aif64.at<double>(y, x), 10.0 * (1 + (cx + 2 * cy) % n))
                << x << "," << y << " frame " << frame_size << " type " << type;
          }
        }
      }
    }
  }
  // No frames: no all-in-focus image.
  HeisenbergAccumulator bare(fm_size, n);
  bare.add(1, stack[0]);
  EXPECT_TRUE(bare.all_in_focus().empty());
}

TEST(HeisenbergAccumulator, RejectsBadFrames) {
  const cv::Size fm_size(5, 4);
  const cv::Mat fm(fm_size, CV_32F, cv::Scalar(1));
  HeisenbergAccumulator acc(fm_size, 4);
  EXPECT_NE(error_of([&] { acc.add(1, fm, cv::Mat(8, 10, CV_8UC3)); }).find("plane 1: frame type CV_8UC3"),
            std::string::npos);
  EXPECT_NE(error_of([&] { acc.add(1, fm, cv::Mat(8, 10, CV_64F)); }).find("plane 1: frame type CV_64FC1"),
            std::string::npos);
  EXPECT_NE(error_of([&] { acc.add(1, fm, cv::Mat(8, 13, CV_8U)); }).find("not the focus-measure grid 5x4"),
            std::string::npos);
  EXPECT_EQ(acc.planes_received(), 0);
  acc.add(1, fm, cv::Mat(8, 10, CV_8U, cv::Scalar(1)));
  EXPECT_NE(error_of([&] { acc.add(2, fm); }).find("plane 2: no frame, but earlier planes came with one"),
            std::string::npos);
  EXPECT_NE(error_of([&] { acc.add(2, fm, cv::Mat(8, 10, CV_16U)); }).find("earlier frames 10x8 CV_8UC1"),
            std::string::npos);
  EXPECT_NE(error_of([&] { acc.add(2, fm, cv::Mat(9, 10, CV_8U)); }).find("plane 2: frame is 10x9"),
            std::string::npos);
  HeisenbergAccumulator bare(fm_size, 4);
  bare.add(1, fm);
  EXPECT_NE(error_of([&] { bare.add(2, fm, cv::Mat(8, 10, CV_8U)); }).find("earlier planes came without one"),
            std::string::npos);
}

TEST(HeisenbergAccumulator, ResetStartsTheNextSweep) {
  const int n = 8;
  const Stack a = mixed_stack(cv::Size(6, 5), n, 30), b = mixed_stack(cv::Size(6, 5), n, 31);
  HeisenbergAccumulator acc(a[0].size(), n);
  for (int p : {3, 1, 2}) acc.add(p, a[p - 1]);
  acc.reset();
  EXPECT_EQ(acc.planes_received(), 0);
  EXPECT_EQ(acc.held_planes(), 0u);
  EXPECT_EQ(acc.missing_planes().size(), static_cast<std::size_t>(n));
  for (int p = 1; p <= n; ++p) acc.add(p, b[p - 1]);
  expect_bit_identical(acc.finish(DepthThreshold{}), accumulate(b, in_order(n)).finish(DepthThreshold{}));
}

TEST(HeisenbergAccumulator, FinishIntoAKeptDepthMapOverwritesEverything) {
  const int n = 15;
  const Stack a = mixed_stack(cv::Size(9, 7), n, 40), b = mixed_stack(cv::Size(9, 7), n, 41);
  const auto dist = uneven_distances(n, 2);
  const auto acc_a = accumulate(a, in_order(n), dist);
  const auto acc_b = accumulate(b, in_order(n));
  DepthMap kept;
  acc_a.finish(DepthThreshold{}, true, kept);
  const float* buffer = kept.depth.ptr<float>();
  expect_bit_identical(kept, acc_a.finish(DepthThreshold{}));
  // Another sweep, another threshold, no refinement, index units: nothing of the first result survives.
  acc_b.finish(DepthThreshold::parse("fixed:0.2"), false, kept);
  EXPECT_EQ(kept.depth.ptr<float>(), buffer);  // the same memory, reused
  expect_bit_identical(kept, acc_b.finish(DepthThreshold::parse("fixed:0.2"), false));
}

TEST(HeisenbergAccumulator, TheLargestAcceptedFocusValueStillGivesFiniteResults) {
  const int n = 200;
  HeisenbergAccumulator acc(cv::Size(2, 1), n);
  const float top = acc.max_focus_value();
  for (int p = 1; p <= n; ++p) {
    cv::Mat fm(1, 2, CV_32F);
    fm.at<float>(0, 0) = top;                                    // flat at the limit
    fm.at<float>(0, 1) = p == 1 ? top : gaussian(p, 1.0, 3.0, top);  // peaked at the first plane, where c² is largest
    acc.add(p, fm);
  }
  const DepthMap d = acc.finish(DepthThreshold{});
  EXPECT_NEAR(d.sigma2.at<float>(0, 0), 1.0, 1e-5);
  EXPECT_TRUE(std::isfinite(d.sigma2.at<float>(0, 1)));
  EXPECT_LT(d.sigma2.at<float>(0, 1), 0.01);
  EXPECT_EQ(d.depth.at<float>(0, 1), 1.0f);
}

namespace {

// The eval's sweep: every 5 cm from 0.5 to 10 m, so 8 m is sampled forty times as densely in diopters as 1 m.
std::vector<double> five_cm_sweep() {
  std::vector<double> d;
  for (int i = 0; i <= 190; ++i) d.push_back(0.5 + 0.05 * i);
  return d;
}

// A pillbox-like focus response in diopters: flat within `half_top` of the focus u0, then falling as a Gaussian.
double flat_top(double u, double u0, double half_top, double shoulder) {
  const double e = std::max(0.0, std::abs(u - u0) - half_top);
  return std::exp(-e * e / (2 * shoulder * shoulder));
}

// One row of `cells` curves per entry of truth_m (truth_m.size() rows), value = gain · (response + floor · noise).
Stack curves_on_sweep(const std::vector<double>& dist, const std::vector<double>& truth_m, int cells, double gain,
                      double floor, std::uint32_t seed, double half_top = 0.02, double shoulder = 0.01) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> noise(0.0, 1.0);
  Stack stack(dist.size());
  for (auto& m : stack) m.create(static_cast<int>(truth_m.size()), cells, CV_32F);
  for (std::size_t r = 0; r < truth_m.size(); ++r) {
    for (int c = 0; c < cells; ++c) {
      for (std::size_t p = 0; p < dist.size(); ++p) {
        const double v = flat_top(1.0 / dist[p], 1.0 / truth_m[r], half_top, shoulder) * (1 + 0.03 * noise(rng)) +
                         floor * noise(rng);
        stack[p].at<float>(static_cast<int>(r), c) = static_cast<float>(gain * v);
      }
    }
  }
  return stack;
}

double mean_of_row(const cv::Mat& m, int row) {
  double sum = 0;
  int n = 0;
  for (int c = 0; c < m.cols; ++c) {
    if (std::isfinite(m.at<float>(row, c))) sum += m.at<float>(row, c), ++n;
  }
  return n ? sum / n : NAN;
}

}  // namespace

// A flat-topped curve (the pillbox's) on the 5 cm sweep: its argmax falls anywhere on the top, which spans many more
// planes on the far side of the focus than on the near side, so the argmax and the three-point vertex average far.
// The spacing-weighted centroid of the peak is the focus.
TEST(HeisenbergAccumulator, FlatTopOnANonUniformDiopterSweepGivesTheFocusUnbiased) {
  const auto dist = five_cm_sweep();
  const std::vector<double> truth_m = {1.0, 2.0, 4.0, 6.0, 8.0};
  const Stack stack = curves_on_sweep(dist, truth_m, 256, 1.0, 0.01, 5);
  const auto acc = accumulate(stack, in_order(static_cast<int>(dist.size())), dist);
  const DepthMap refined = acc.finish(DepthThreshold{});
  const DepthMap argmax = acc.finish(DepthThreshold{}, false);
  for (std::size_t r = 0; r < truth_m.size(); ++r) {
    const int row = static_cast<int>(r);
    const double got = mean_of_row(refined.depth, row), coarse = mean_of_row(argmax.depth, row);
    EXPECT_NEAR(got, truth_m[r], 0.005 * truth_m[r]) << truth_m[r] << " m";
    // At 8 m the top spans 6.9-9.5 m: the argmax's mean is 8.2 m (the centroid's tolerance is half a percent).
    if (truth_m[r] == 8.0) {
      EXPECT_GT(coarse - truth_m[r], 0.01 * truth_m[r]);
    }
    for (int c = 0; c < refined.depth.cols; ++c) {  // and each cell, not only the mean, is near the focus
      EXPECT_NEAR(refined.depth.at<float>(row, c), truth_m[r], 0.02 * truth_m[r]) << truth_m[r] << " m, " << c;
    }
  }
}

// auto derives its acceptance from the curve itself (peak over floor, compactness of the peak on the diopter axis):
// one setting keeps clear peaks and rejects noise, whatever the gain, the noise level and the response's width.
TEST(HeisenbergAccumulator, AutoKeepsClearPeaksAndRejectsNoiseAtAnyGainAndNoiseLevel) {
  const auto dist = five_cm_sweep();
  const int n = static_cast<int>(dist.size());
  const auto automatic = DepthThreshold::parse("auto");
  // (A peak cut by the sweep's end pulls the centroid inward: these responses end inside the sweep at 6 m.)
  const std::vector<double> truth_m = {1.0, 3.0, 6.0};
  for (const double gain : {1e-3, 1.0, 1e4}) {
    for (const double floor : {0.0, 0.02, 0.1}) {
      for (const double half_top : {0.0, 0.03}) {  // a Gaussian-like and a flat-topped response
        const Stack peaks = curves_on_sweep(dist, truth_m, 16, gain, floor, 7, half_top, 0.02);
        const DepthMap m = accumulate(peaks, in_order(n), dist).finish(automatic);
        // Noise of a tenth of the peak riding on it makes a few peaks look less compact: rejection grows with the
        // noise, the depths kept stay right.
        EXPECT_GE(m.coverage, floor < 0.1 ? 1.0 : 0.9) << "gain " << gain << " floor " << floor << " top " << half_top;
        for (std::size_t r = 0; r < truth_m.size(); ++r) {
          EXPECT_NEAR(mean_of_row(m.depth, static_cast<int>(r)), truth_m[r], 0.01 * truth_m[r]);
        }
      }
    }
    // Pure noise (uniform, and squared Gaussian like a variance measure of a flat region) and a flat curve.
    std::mt19937 rng(9);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    std::normal_distribution<double> g(0.0, 1.0);
    Stack noise(dist.size());
    for (auto& p : noise) {
      p.create(3, 64, CV_32F);
      for (int c = 0; c < 64; ++c) {
        p.at<float>(0, c) = static_cast<float>(gain * u(rng));
        const double z = g(rng);
        p.at<float>(1, c) = static_cast<float>(gain * (1 + 0.1 * z * z));
        p.at<float>(2, c) = static_cast<float>(gain);
      }
    }
    const DepthMap none = accumulate(noise, in_order(n), dist).finish(automatic);
    EXPECT_EQ(none.coverage, 0.0) << "gain " << gain;
  }
}

// The defocus spread of an edge into a flat region: the curve is low at focus and has a bump on each side of it.
// Its argmax is one bump, far from the surface; auto rejects it as not one compact peak.
TEST(HeisenbergAccumulator, AutoRejectsTwoSeparatePeaks) {
  const auto dist = five_cm_sweep();
  Stack stack(dist.size());
  for (std::size_t p = 0; p < dist.size(); ++p) {
    stack[p].create(1, 1, CV_32F);
    const double u = 1.0 / dist[p];
    stack[p].at<float>(0, 0) =
        static_cast<float>(0.01 + flat_top(u, 1.0 - 0.4, 0.0, 0.05) + 0.8 * flat_top(u, 1.0 + 0.4, 0.0, 0.05));
  }
  const auto acc = accumulate(stack, in_order(static_cast<int>(dist.size())), dist);
  EXPECT_TRUE(std::isfinite(acc.finish(DepthThreshold{}).depth.at<float>(0, 0)));
  EXPECT_TRUE(std::isnan(acc.finish(DepthThreshold::parse("auto")).depth.at<float>(0, 0)));
}

TEST(PlanePosition, TheWalkFromANearPlaneAgreesWithTheScan) {
  std::mt19937 rng(13);
  for (const bool reverse : {false, true}) {
    std::vector<double> dpt;
    for (double d : uneven_distances(40, 2)) dpt.push_back(1.0 / d);
    if (reverse) std::reverse(dpt.begin(), dpt.end());
    const double lo = std::min(dpt.front(), dpt.back()), hi = std::max(dpt.front(), dpt.back());
    std::uniform_real_distribution<double> u(lo - 0.1, hi + 0.1);
    std::uniform_int_distribution<int> near(1, 40);
    for (int i = 0; i < 2000; ++i) {
      const double x = u(rng);
      EXPECT_NEAR(fractional_plane_index_near(dpt, x, near(rng)), fractional_plane_index(dpt, x), 1e-12) << x;
    }
    EXPECT_DOUBLE_EQ(fractional_plane_index_near(dpt, dpt[7], 30), 8.0);
  }
}

// The batched, division-free fold against the definition computed plane by plane in double: the auto rule's
// decision (max over floor, the peak moments of (FM / max)^8 on the diopter axis) and the depth, on random curves
// whose heights span eight decades (so the maximum's exponent, by which the moments are scaled, changes inside and
// across batches), on widths that take every lane path (pairs of four, one four, the scalar tail) and plane counts
// that end on a partial batch, in order and shuffled.
TEST(HeisenbergAccumulator, BatchedFoldMatchesAPlaneByPlaneReferenceOnRandomCurves) {
  std::mt19937 rng(21);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const auto automatic = DepthThreshold::parse("auto");
  int decided = 0, kept = 0;
  for (const int n : {5, 8, 9, 23, 41}) {
    for (const int width : {1, 3, 4, 7, 8, 13, 20}) {
      std::vector<double> dist;  // uneven in diopters, far to near
      for (int i = 0; i < n; ++i) dist.push_back(1.0 / (0.2 + 1.8 * (i + 0.6 * (u(rng) - 0.5)) / (n - 1)));
      const cv::Size size(width, 3);
      Stack stack(static_cast<std::size_t>(n));
      for (auto& m : stack) m.create(size, CV_32F);
      for (int y = 0; y < size.height; ++y) {
        for (int x = 0; x < width; ++x) {
          const double amp = std::pow(10.0, -3 + 8 * u(rng)), mu = 1 + (n - 1) * u(rng), w = 0.5 + 4 * u(rng);
          const double floor = u(rng) < 0.5 ? 0.3 * u(rng) : 0.02 * u(rng), ramp = u(rng) < 0.2 ? 1e3 : 0;
          for (int p = 1; p <= n; ++p) {  // a peak over a floor, or (ramp) a curve rising by decades over the sweep
            const double v = ramp > 0 ? amp * std::pow(ramp, double(p) / n) * (1 + 0.3 * u(rng))
                                      : gaussian(p, mu, w, amp) + amp * floor * (0.5 + u(rng));
            stack[static_cast<std::size_t>(p - 1)].at<float>(y, x) = static_cast<float>(v);
          }
        }
      }
      std::vector<int> shuffled = in_order(n);
      std::shuffle(shuffled.begin(), shuffled.end(), rng);
      const auto acc = accumulate(stack, in_order(n), dist);
      const DepthMap got = acc.finish(automatic), all = acc.finish(DepthThreshold{});
      expect_bit_identical(accumulate(stack, shuffled, dist).finish(automatic), got);
      expect_matches_reference(all, stack, in_order(n), dist, true);
      auto abscissa = [&](int p) { return 1.0 / dist[static_cast<std::size_t>(p - 1)]; };
      auto weight = [&](int p) { return 0.5 * std::abs(abscissa(std::min(p + 1, n)) - abscissa(std::max(p - 1, 1))); };
      for (int y = 0; y < size.height; ++y) {
        for (int x = 0; x < width; ++x) {
          auto fm = [&](int p) { return double(stack[static_cast<std::size_t>(p - 1)].at<float>(y, x)); };
          double top = 0, floor = INFINITY;
          for (int p = 1; p <= n; ++p) top = std::max(top, fm(p)), floor = std::min(floor, fm(p));
          PeakMoments ref;
          for (int p = 1; p <= n; ++p) {
            const double q = std::pow(fm(p) / top, 8), xs = abscissa(p) - 0.5 * (abscissa(1) + abscissa(n));
            ref.mass += weight(p) * q, ref.first += weight(p) * xs * q, ref.second += weight(p) * xs * xs * q;
          }
          // Too close to a bound to call in float.
          const double half_span = 0.5 * std::abs(abscissa(n) - abscissa(1));
          if (std::abs(ref.spread_ratio() - kAutoMaxSpreadRatio) < 1e-4 ||
              std::abs(ref.spread_ratio() - kAutoMaxSpreadRatioInside) < 1e-4 ||
              std::abs(ref.widths_from_end(half_span) - kAutoInsideWidths) < 1e-3 ||
              std::abs(top / floor - kAutoMinPeakToFloor) < 1e-4)
            continue;
          const bool keep = DepthThreshold::accepts_peak(top, floor, ref, half_span);
          ++decided, kept += keep;
          EXPECT_EQ(std::isfinite(got.depth.at<float>(y, x)), keep) << n << " planes, " << x << "," << y;
          if (keep) {
            EXPECT_EQ(got.depth.at<float>(y, x), all.depth.at<float>(y, x));
          }
        }
      }
    }
  }
  EXPECT_GT(kept, decided / 10);  // both outcomes are exercised
  EXPECT_LT(kept, decided - decided / 10);
}

// finish() and the last fold on several threads (set_threads) give the single-threaded map bit for bit: complete
// and incomplete sweeps (held maps folded inside finish()), every threshold kind, with and without distances.
TEST(HeisenbergAccumulator, ThreadsDoNotChangeTheMap) {
  const int opencv_threads = cv::getNumThreads();
  cv::setNumThreads(4);  // set_threads is capped by OpenCV's count: let 3 through on any machine
  const int n = 30;
  const cv::Size size(23, 41);  // rows past several of parallel_rows' blocks, a scalar tail in every row
  const Stack stack = mixed_stack(size, n, 17);
  const auto dist = uneven_distances(n, 19);
  std::vector<int> holes = in_order(n);
  holes.erase(holes.begin() + 10);  // plane 11 missing: planes 12..30 held until finish()
  for (const bool metric : {false, true}) {
    const std::vector<double> d = metric ? dist : std::vector<double>{};
    for (const auto& order : {in_order(n), holes}) {
      for (const char* threshold : {"auto", "none", "fixed:0.3", "variable:0.002,0.01"}) {
        SCOPED_TRACE(std::string(threshold) + (metric ? " metric" : " index") +
                     (order.size() == static_cast<std::size_t>(n) ? " complete" : " incomplete"));
        std::vector<DepthMap> maps;
        for (const int threads : {1, 2, 3}) {
          HeisenbergAccumulator acc(size, n, d);
          acc.set_threads(threads);
          for (int p : order) acc.add(p, stack[static_cast<std::size_t>(p - 1)]);
          maps.push_back(acc.finish(DepthThreshold::parse(threshold)));
        }
        EXPECT_GT(maps[0].coverage, 0.0);
        expect_bit_identical(maps[1], maps[0]);
        expect_bit_identical(maps[2], maps[0]);
      }
    }
  }
  cv::setNumThreads(opencv_threads);
}
