// ModelFitAccumulator and GaussAccumulator: the streaming depth estimators for few-frame sweeps.
#include <gtest/gtest.h>

#include <opencv2/core/utility.hpp>

#include <atomic>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <random>
#include <stdexcept>

#include "config/config_error.hpp"
#include "depth/gauss/gauss_accumulator.hpp"
#include "depth/model/model_fit_accumulator.hpp"
#include "depth/parallel_rows.hpp"
#include "optics/focal_sweep_plan.hpp"

using namespace focusdepth;

namespace {

std::vector<double> ten_frames() {
  return FocalSweepPlan::depth_of_field_stepped(TwoLensOptics(), 0.5, 10.0).subsampled(10).distances_m();
}

// Focus maps of a scene whose left half is at near_m, right half at far_m, following the normal model with a
// response width of width_px.
std::vector<cv::Mat> two_surface_maps(const std::vector<double>& planes, double near_m, double far_m, unsigned seed,
                                      double width_px = 3.0) {
  const FocusCurveModel model(BlurProfile::from_optics(TwoLensOptics()), FocusCurveKernel::normal);
  std::mt19937 rng(seed);
  std::normal_distribution<double> noise(0.0, 0.01);
  std::vector<cv::Mat> maps;
  for (double plane : planes) {
    cv::Mat m(6, 8, CV_32F);
    for (int y = 0; y < m.rows; ++y) {
      for (int x = 0; x < m.cols; ++x) {
        const double o = x < m.cols / 2 ? near_m : far_m;
        m.at<float>(y, x) =
            static_cast<float>(std::max(0.0, model.evaluate(1.0 / plane, {1.0 / o, width_px, 5.0, 1.0}) + noise(rng)));
      }
    }
    maps.push_back(m);
  }
  return maps;
}

}  // namespace

TEST(ModelFitAccumulator, RecoversBothSurfacesInAnyPlaneOrder) {
  const auto planes = ten_frames();
  const auto maps = two_surface_maps(planes, 1.0, 2.7, 1);
  FocusCurveFitOptions o;
  o.kernel = FocusCurveKernel::normal;  // the maps follow the normal model
  ModelFitAccumulator forward(maps[0].size(), static_cast<int>(planes.size()), planes, TwoLensOptics(), o);
  ModelFitAccumulator backward(maps[0].size(), static_cast<int>(planes.size()), planes, TwoLensOptics(), o);
  for (std::size_t k = 0; k < maps.size(); ++k) forward.add(static_cast<int>(k + 1), maps[k]);
  for (std::size_t k = maps.size(); k-- > 0;) backward.add(static_cast<int>(k + 1), maps[k]);
  ASSERT_TRUE(forward.complete());
  const DepthMap a = forward.finish(DepthThreshold{});
  const DepthMap b = backward.finish(DepthThreshold{});
  EXPECT_TRUE(a.metric);
  EXPECT_DOUBLE_EQ(a.coverage, 1.0);
  for (int y = 0; y < a.depth.rows; ++y) {
    for (int x = 0; x < a.depth.cols; ++x) {
      const double truth = x < a.depth.cols / 2 ? 1.0 : 2.7;
      EXPECT_NEAR(a.depth.at<float>(y, x), truth, 0.01 * truth) << x << "," << y;
      EXPECT_FLOAT_EQ(a.depth.at<float>(y, x), b.depth.at<float>(y, x));
      EXPECT_GT(a.confidence.at<float>(y, x), 0.0f);
      // The fractional plane index lies between the two planes around the surface.
      const float p = a.peak_index.at<float>(y, x);
      const int k = static_cast<int>(p);
      ASSERT_GE(k, 1);
      ASSERT_LT(k, static_cast<int>(planes.size()));
      EXPECT_LE(planes[static_cast<std::size_t>(k - 1)], truth * 1.01);
      EXPECT_GE(planes[static_cast<std::size_t>(k)], truth * 0.99);
    }
  }
}

// A 64×48 sweep, many row blocks: surfaces at random depths of the sweep with random widths, a third of the cells
// noise only, so that both passes, the pre-screen and rejected fits all occur.
std::vector<cv::Mat> mixed_maps(const std::vector<double>& planes) {
  const FocusCurveModel model(BlurProfile::from_optics(TwoLensOptics()), FocusCurveKernel::lognormal);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(0.11, 1.9), w(0.6, 3.0), pick(0, 1);
  std::normal_distribution<double> noise(0.0, 0.02);
  std::vector<cv::Mat> maps(planes.size());
  for (auto& m : maps) m.create(48, 64, CV_32F);
  for (int y = 0; y < 48; ++y) {
    for (int x = 0; x < 64; ++x) {
      const FocusCurveParams p{u(rng), w(rng), pick(rng) < 0.66 ? 1.0 : 0.0, 0.3};
      for (std::size_t k = 0; k < planes.size(); ++k)
        maps[k].at<float>(y, x) = static_cast<float>(std::max(0.0, model.evaluate(1.0 / planes[k], p) + noise(rng)));
    }
  }
  return maps;
}

bool same_bits(const cv::Mat& a, const cv::Mat& b) {
  return a.size() == b.size() && a.type() == b.type() && a.isContinuous() && b.isContinuous() &&
         std::memcmp(a.data, b.data, a.total() * a.elemSize()) == 0;
}

TEST(ModelFitAccumulator, ThreadedFinishGivesTheOneThreadMap) {
  const int opencv_threads = cv::getNumThreads();
  if (opencv_threads < 2) cv::setNumThreads(2);  // model.threads is capped by OpenCV's count: let 2 threads run
  for (const auto& planes :
       {ten_frames(),
        FocalSweepPlan::depth_of_field_stepped(TwoLensOptics(), 0.5, 10.0).subsampled(30).distances_m()}) {
    const auto maps = mixed_maps(planes);
    std::vector<DepthMap> results;
    std::vector<FocusCurveFitMap> fits;
    for (int threads : {1, 2, 3}) {
      FocusCurveFitOptions o;
      o.threads = threads;
      ModelFitAccumulator acc(maps[0].size(), static_cast<int>(planes.size()), planes, TwoLensOptics(), o);
      for (std::size_t k = 0; k < maps.size(); ++k) acc.add(static_cast<int>(k + 1), maps[k]);
      results.push_back(acc.finish(DepthThreshold{}));
      fits.push_back(acc.last_fits());
    }
    ASSERT_GT(results[0].coverage, 0.2);  // a map with something in it
    ASSERT_LT(results[0].coverage, 0.9);  // and cells rejected
    for (std::size_t t = 1; t < results.size(); ++t) {
      SCOPED_TRACE(std::to_string(planes.size()) + " planes, " + std::to_string(t + 1) + " threads");
      EXPECT_TRUE(same_bits(results[0].depth, results[t].depth));
      EXPECT_TRUE(same_bits(results[0].confidence, results[t].confidence));
      EXPECT_TRUE(same_bits(results[0].peak_index, results[t].peak_index));
      EXPECT_EQ(results[0].coverage, results[t].coverage);
      for (auto m : {&FocusCurveFitMap::inverse_distance_dpt, &FocusCurveFitMap::width_px, &FocusCurveFitMap::explained,
                     &FocusCurveFitMap::stderr_dpt, &FocusCurveFitMap::confidence, &FocusCurveFitMap::accepted,
                     &FocusCurveFitMap::bump_samples})
        EXPECT_TRUE(same_bits(fits[0].*m, fits[t].*m));
    }
  }
  cv::setNumThreads(opencv_threads);
}

TEST(ParallelRows, EveryRowOnceAndTheFirstFailureIsRethrown) {
  for (int threads : {1, 2, 5}) {
    std::vector<std::atomic<int>> visits(37);
    parallel_rows(37, threads, [&](int first, int end) {
      for (int r = first; r < end; ++r) ++visits[static_cast<std::size_t>(r)];
    });
    for (const auto& v : visits) EXPECT_EQ(v.load(), 1) << threads << " threads";
  }
  EXPECT_THROW(parallel_rows(400, 2,
                             [&](int first, int) {
                               if (first == 8) throw std::runtime_error("row 8");
                             }),
               std::runtime_error);
}

TEST(ModelFitAccumulator, SharedWidthIsTheMedianOfTheFreeFits) {
  const auto planes = ten_frames();
  const auto maps = two_surface_maps(planes, 1.0, 2.7, 3);  // every cell has w = 3 px
  FocusCurveFitOptions o;
  o.kernel = FocusCurveKernel::normal;
  ModelFitAccumulator acc(maps[0].size(), static_cast<int>(planes.size()), planes, TwoLensOptics(), o);
  for (std::size_t k = 0; k < maps.size(); ++k) acc.add(static_cast<int>(k + 1), maps[k]);
  acc.finish(DepthThreshold{});
  const cv::Mat& w = acc.last_fits().width_px;
  double lo = 0, hi = 0;
  cv::minMaxLoc(w, &lo, &hi);
  EXPECT_EQ(lo, hi);  // one width for every cell in the second pass
  EXPECT_NEAR(lo, 3.0, 0.3);
  o.shared_width = false;
  ModelFitAccumulator free_width(maps[0].size(), static_cast<int>(planes.size()), planes, TwoLensOptics(), o);
  for (std::size_t k = 0; k < maps.size(); ++k) free_width.add(static_cast<int>(k + 1), maps[k]);
  free_width.finish(DepthThreshold{});
  cv::minMaxLoc(free_width.last_fits().width_px, &lo, &hi);
  EXPECT_LT(lo, hi);  // noise makes the free fits differ
}

// A response much narrower than the plane gap (0.5 px against ~8 px of blur between planes): every curve has one
// sample on its bump, which any kernel up to some width fits as well, so the free fits do not measure w and their
// median is only that bound. The shared width is then the blur floor at most (cap_unmeasured_width).
TEST(ModelFitAccumulator, UnmeasuredSharedWidthIsCappedAtTheBlurFloor) {
  const auto planes = ten_frames();
  const auto maps = two_surface_maps(planes, 1.0, 2.7, 5, 0.5);
  const double floor_px = TwoLensOptics().params().blur_floor_px;
  const auto shared_width = [&](bool cap) {
    FocusCurveFitOptions o;
    o.kernel = FocusCurveKernel::normal;
    o.cap_unmeasured_width = cap;
    ModelFitAccumulator acc(maps[0].size(), static_cast<int>(planes.size()), planes, TwoLensOptics(), o);
    for (std::size_t k = 0; k < maps.size(); ++k) acc.add(static_cast<int>(k + 1), maps[k]);
    acc.finish(DepthThreshold{});
    double lo = 0, hi = 0;  // over the fitted cells (the pre-screen rejects some without a fit)
    cv::minMaxLoc(acc.last_fits().width_px, &lo, &hi, nullptr, nullptr, acc.last_fits().accepted);
    EXPECT_EQ(lo, hi);
    EXPECT_GT(cv::countNonZero(acc.last_fits().accepted), 0);
    return lo;
  };
  const double uncapped = shared_width(false);
  std::printf("shared width: %.3f px free-fit median, %.3f px capped (truth 0.5, floor %.2f)\n", uncapped,
              shared_width(true), floor_px);
  EXPECT_GT(uncapped, floor_px);  // the bound the free fits stop at
  EXPECT_FLOAT_EQ(static_cast<float>(shared_width(true)), static_cast<float>(floor_px));  // stored as float
}

TEST(ModelFitAccumulator, SurfacesBeyondTheSweepHaveNoDepth) {
  const auto planes = ten_frames();                          // 0.5 .. 10 m
  const auto maps = two_surface_maps(planes, 2.0, 14.0, 4);  // right half: a wall beyond the far plane
  FocusCurveFitOptions o;
  o.kernel = FocusCurveKernel::normal;
  ModelFitAccumulator acc(maps[0].size(), static_cast<int>(planes.size()), planes, TwoLensOptics(), o);
  for (std::size_t k = 0; k < maps.size(); ++k) acc.add(static_cast<int>(k + 1), maps[k]);
  const DepthMap m = acc.finish(DepthThreshold{});
  for (int y = 0; y < m.depth.rows; ++y) {
    for (int x = 0; x < m.depth.cols; ++x) {
      if (x < m.depth.cols / 2) {
        EXPECT_NEAR(m.depth.at<float>(y, x), 2.0, 0.02);
      } else {
        EXPECT_TRUE(std::isnan(m.depth.at<float>(y, x))) << m.depth.at<float>(y, x);
      }
    }
  }
  EXPECT_DOUBLE_EQ(m.coverage, 0.5);
}

TEST(ModelFitAccumulator, EndPeakRuleRejectsCurvesWhoseMaximumIsTheLastPlane) {
  const auto planes = ten_frames();                         // the last two planes: 3.4 m and 10 m
  const auto maps = two_surface_maps(planes, 2.0, 9.0, 5);  // 9 m samples highest at the 10 m plane
  FocusCurveFitOptions o;
  o.kernel = FocusCurveKernel::normal;
  for (bool rule : {true, false}) {
    o.reject_end_peaks = rule;
    ModelFitAccumulator acc(maps[0].size(), static_cast<int>(planes.size()), planes, TwoLensOptics(), o);
    for (std::size_t k = 0; k < maps.size(); ++k) acc.add(static_cast<int>(k + 1), maps[k]);
    const DepthMap m = acc.finish(DepthThreshold{});
    const float far = m.depth.at<float>(0, m.depth.cols - 1);
    if (rule) {
      EXPECT_TRUE(std::isnan(far)) << far;
    } else {
      EXPECT_NEAR(far, 9.0, 0.5);  // without the rule the fit finds it
    }
  }
}

TEST(ModelFitAccumulator, ThresholdOnSigma2SkipsCellsAndBadSweepsAreInputErrors) {
  const auto planes = ten_frames();
  const auto maps = two_surface_maps(planes, 1.0, 2.7, 2);
  ModelFitAccumulator acc(maps[0].size(), static_cast<int>(planes.size()), planes, TwoLensOptics());
  EXPECT_THROW(acc.finish(DepthThreshold{}), InputError);  // nothing received
  for (std::size_t k = 0; k < 4; ++k) acc.add(static_cast<int>(k + 1), maps[k]);
  EXPECT_THROW(acc.finish(DepthThreshold{}), InputError);  // 4 planes < 5
  for (std::size_t k = 4; k < maps.size(); ++k) acc.add(static_cast<int>(k + 1), maps[k]);
  EXPECT_THROW(acc.add(3, maps[2]), InputError);  // twice
  const DepthMap none = acc.finish(DepthThreshold::parse("fixed:0"));  // σ² <= 0 never holds for these curves
  EXPECT_EQ(none.coverage, 0.0);
  EXPECT_EQ(cv::countNonZero(acc.last_fits().accepted), 0);

  EXPECT_THROW(ModelFitAccumulator(cv::Size(8, 6), 10, {}, TwoLensOptics()), InputError);  // no distances
  EXPECT_THROW(ModelFitAccumulator(cv::Size(8, 6), 4, {0.5, 1, 2, 4}, TwoLensOptics()), InputError);
}

TEST(GaussAccumulator, ExactForGaussianCurvesInDiopters) {
  const auto planes = ten_frames();
  const cv::Size size(4, 3);
  GaussAccumulator acc(size, static_cast<int>(planes.size()), planes);
  const double mu[2] = {1.0 / 1.3, 1.0 / 4.5};  // diopters
  for (std::size_t k = planes.size(); k-- > 0;) {  // any order
    cv::Mat m(size, CV_32F);
    for (int y = 0; y < size.height; ++y) {
      for (int x = 0; x < size.width; ++x) {
        const double d = 1.0 / planes[k] - mu[x % 2];
        m.at<float>(y, x) = static_cast<float>(7.0 * std::exp(-d * d / (2 * 0.3 * 0.3)));
      }
    }
    acc.add(static_cast<int>(k + 1), m);
  }
  const DepthMap map = acc.finish(DepthThreshold{});
  EXPECT_DOUBLE_EQ(map.coverage, 1.0);
  for (int y = 0; y < size.height; ++y) {
    for (int x = 0; x < size.width; ++x) {
      EXPECT_NEAR(1.0 / map.depth.at<float>(y, x), mu[x % 2], 1e-4) << x;
    }
  }
}

TEST(GaussAccumulator, FlatOrDippingCurvesHaveNoDepthAndBadSweepsAreInputErrors) {
  const std::vector<double> planes = {0.5, 1, 2, 4, 8};
  GaussAccumulator acc(cv::Size(2, 1), 5, planes);
  for (int k = 1; k <= 5; ++k) {
    cv::Mat m(1, 2, CV_32F);
    m.at<float>(0, 0) = 3.0f;                                         // flat: c2 = 0
    m.at<float>(0, 1) = static_cast<float>(1.0 + (k - 3) * (k - 3));  // a dip, not a peak
    acc.add(k, m);
  }
  const DepthMap map = acc.finish(DepthThreshold{});
  EXPECT_TRUE(std::isnan(map.depth.at<float>(0, 0)));
  EXPECT_TRUE(std::isnan(map.depth.at<float>(0, 1)));
  EXPECT_EQ(map.coverage, 0.0);
  EXPECT_THROW(GaussAccumulator(cv::Size(2, 1), 5, {}), InputError);
  EXPECT_THROW(GaussAccumulator(cv::Size(2, 1), 2, {1, 2}), InputError);
}
