#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "config/config_error.hpp"
#include "config/yaml_section.hpp"
#include "depth/model/focus_curve_fitter.hpp"
#include "optics/focal_sweep_plan.hpp"

using namespace focusdepth;

namespace {

// The 10-frame sweep of the thesis's §3.3.4: the depth-of-field-stepped plan subsampled 40 → 10.
std::vector<double> ten_frames() {
  return FocalSweepPlan::depth_of_field_stepped(TwoLensOptics(), 0.5, 10.0).subsampled(10).distances_m();
}

std::vector<double> synthetic_curve(const FocusCurveFitter& f, const FocusCurveParams& p, double noise,
                                    std::mt19937& rng) {
  std::normal_distribution<double> n(0.0, noise);
  std::vector<double> y;
  for (double x : f.plane_dpt()) y.push_back(std::max(0.0, f.model().evaluate(x, p) + n(rng)));
  return y;
}

}  // namespace

class FitterKernels : public ::testing::TestWithParam<FocusCurveKernel> {};

TEST_P(FitterKernels, RecoversTheDistanceOfModelCurvesBetweenPlanes) {
  FocusCurveFitOptions o;
  o.kernel = GetParam();
  const FocusCurveFitter fitter(TwoLensOptics(), ten_frames(), o);
  std::mt19937 rng(3);
  int accepted = 0, total = 0;
  // Surfaces anywhere inside the sweep, also half-way between two planes, with a kernel wide enough that three
  // planes see the curve (two samples leave u, w and a undetermined: at 6 m, between the last two planes at 3.4 m
  // and 10 m, the lognormal's fast tails give exactly that, and the fit may sit anywhere along that family).
  for (double o_m : {0.62, 0.8, 1.0, 1.5, 2.0, 2.6, 4.0, 5.0}) {
    const FocusCurveParams truth{1.0 / o_m, 3.0, 10.0, 2.0};
    const auto y = synthetic_curve(fitter, truth, 0.02, rng);
    const FocusCurveFit fit = fitter.fit(y);
    ++total;
    accepted += fit.accepted;
    EXPECT_NEAR(fit.params.inverse_distance_dpt, truth.inverse_distance_dpt, 0.01) << o_m;  // < 1/4 depth of field
    EXPECT_NEAR(fit.params.width_px, truth.width_px, 0.6) << o_m;
    EXPECT_GT(fit.snr, 50) << o_m;
    EXPECT_GT(fit.confidence, 0.5) << o_m;
  }
  EXPECT_EQ(accepted, total);
}

TEST_P(FitterKernels, RejectsNoiseCurves) {
  FocusCurveFitOptions o;
  o.kernel = GetParam();
  const FocusCurveFitter fitter(TwoLensOptics(), ten_frames(), o);
  std::mt19937 rng(11);
  std::normal_distribution<double> n(5.0, 0.2);
  int accepted = 0;
  for (int i = 0; i < 200; ++i) {
    std::vector<double> y(fitter.num_planes());
    for (auto& v : y) v = n(rng);
    const FocusCurveFit fit = fitter.fit(y);
    accepted += fit.accepted;
    if (!fit.accepted) {
      EXPECT_EQ(fit.confidence, 0.0);
    }
  }
  EXPECT_LE(accepted, 4);  // <= 2 % of flat noise curves pass
}

INSTANTIATE_TEST_SUITE_P(Kernels, FitterKernels,
                         ::testing::Values(FocusCurveKernel::normal, FocusCurveKernel::lognormal),
                         [](const auto& info) { return focus_curve_kernel_name(info.param); });

TEST(FocusCurveFitter, NeverLeavesTheSweepAndFlagsASurfaceBeyondIt) {
  const auto planes = ten_frames();
  const FocusCurveFitter fitter(TwoLensOptics(), planes, {});
  std::mt19937 rng(5);
  // A wall at 30 m: the curve rises toward the far end of the sweep and is cut off there.
  const auto y = synthetic_curve(fitter, {1.0 / 30.0, 3.0, 10.0, 2.0}, 0.01, rng);
  const FocusCurveFit fit = fitter.fit(y);
  EXPECT_GE(fit.params.inverse_distance_dpt, 1.0 / planes.back());
  EXPECT_LE(fit.params.inverse_distance_dpt, 1.0 / planes.front());
  EXPECT_TRUE(fit.at_bound);
  EXPECT_FALSE(fit.accepted);
}

TEST(FocusCurveFitter, MapFitEqualsCurveFits) {
  const FocusCurveFitter fitter(TwoLensOptics(), ten_frames(), {});
  std::mt19937 rng(9);
  const cv::Size size(7, 5);
  std::vector<cv::Mat> maps(fitter.num_planes());
  for (auto& m : maps) m.create(size, CV_32F);
  cv::Mat init(size, CV_32F);
  std::vector<std::vector<double>> curves;
  for (int i = 0; i < size.area(); ++i) {
    const double o = 0.6 + 0.25 * i;
    auto y = synthetic_curve(fitter, {1.0 / o, 2.5, 4.0, 1.0}, 0.01, rng);
    for (std::size_t k = 0; k < y.size(); ++k) maps[k].at<float>(i / size.width, i % size.width) = static_cast<float>(y[k]);
    for (auto& v : y) v = static_cast<float>(v);
    init.at<float>(i / size.width, i % size.width) = static_cast<float>(fitter.initial_inverse_distance(y));
    curves.push_back(y);
  }
  init.at<float>(0, 0) = std::numeric_limits<float>::quiet_NaN();  // not fitted
  const FocusCurveFitMap map = fitter.fit_map(maps, init);
  EXPECT_TRUE(std::isnan(map.inverse_distance_dpt.at<float>(0, 0)));
  EXPECT_EQ(map.accepted.at<std::uint8_t>(0, 0), 0);
  for (int i = 1; i < size.area(); ++i) {
    const FocusCurveFit f = fitter.fit(curves[static_cast<std::size_t>(i)], init.at<float>(i / size.width, i % size.width));
    EXPECT_FLOAT_EQ(map.inverse_distance_dpt.at<float>(i / size.width, i % size.width),
                    static_cast<float>(f.params.inverse_distance_dpt));
    EXPECT_EQ(map.accepted.at<std::uint8_t>(i / size.width, i % size.width), f.accepted ? 1 : 0);
  }
}

// fit_map rejects most noise curves from counts, without the pre-screen's median and MAD: never one the pre-screen
// would pass. Noise curves, bumps from invisible to clear over noise (the pre-screen's threshold lies in between),
// curves of few distinct values (ties at the median), for 10 and 30 planes: every cell as fit() fits it.
TEST(FocusCurveFitter, MapFitRejectsEarlyOnlyWhatThePreScreenRejects) {
  for (int planes : {30, 40}) {  // not sparse: 10 planes are, and have no pre-screen

    const auto distances =
        FocalSweepPlan::depth_of_field_stepped(TwoLensOptics(), 0.5, 10.0).subsampled(planes).distances_m();
    FocusCurveFitOptions o;
    o.fixed_width_px = 1.5;  // the shared-width pass (projected), as most cells of a map are fitted
    const FocusCurveFitter fitter(TwoLensOptics(), distances, o);
    std::mt19937 rng(11);
    std::uniform_real_distribution<double> u(0.11, 1.9), uniform(0, 1), height(0, 1.5);
    std::uniform_int_distribution<int> level(0, 3);
    const cv::Size size(40, 30);
    std::vector<cv::Mat> maps(fitter.num_planes());
    for (auto& m : maps) m.create(size, CV_32F);
    cv::Mat init(size, CV_32F);
    int prescreened = 0;
    for (int i = 0; i < size.area(); ++i) {
      const int kind = i % 3;  // 0: uniform noise, 1: a bump of random height over noise, 2: four levels only
      const FocusCurveParams p{u(rng), 1.5, kind == 1 ? height(rng) : 0.0, 0.3};
      std::vector<double> y;
      for (double x : fitter.plane_dpt()) {
        const double noise = kind == 2 ? 0.1 * level(rng) : 0.2 * uniform(rng);
        y.push_back(static_cast<float>(fitter.model().evaluate(x, p) + noise));
      }
      for (std::size_t k = 0; k < y.size(); ++k)
        maps[k].at<float>(i / size.width, i % size.width) = static_cast<float>(y[k]);
      init.at<float>(i / size.width, i % size.width) = static_cast<float>(fitter.initial_inverse_distance(y));
    }
    const FocusCurveFitMap map = fitter.fit_map(maps, init);
    for (int i = 0; i < size.area(); ++i) {
      const int r = i / size.width, c = i % size.width;
      std::vector<double> y;
      for (const auto& m : maps) y.push_back(m.at<float>(r, c));
      const FocusCurveFit f = fitter.fit(y, init.at<float>(r, c));
      prescreened += std::isnan(f.params.inverse_distance_dpt) ? 1 : 0;
      const float want = static_cast<float>(f.params.inverse_distance_dpt);
      const float got = map.inverse_distance_dpt.at<float>(r, c);
      EXPECT_TRUE(std::isnan(want) ? std::isnan(got) : got == want) << planes << " planes, cell " << i;
      EXPECT_EQ(map.accepted.at<std::uint8_t>(r, c), f.accepted ? 1 : 0) << planes << " planes, cell " << i;
      EXPECT_EQ(map.explained.at<float>(r, c), static_cast<float>(f.explained)) << planes << " planes, cell " << i;
    }
    // Both kinds of cell occur: rejected without a fit, and fitted.
    EXPECT_GT(prescreened, size.area() / 3) << planes << " planes";
    EXPECT_LT(prescreened, size.area()) << planes << " planes";
  }
}

// The pre-screen's robust peak over the median, in 1.4826·MAD units (what it compares with min_snr / 2).
double prescreen_snr(std::vector<double> y) {
  const double peak = *std::max_element(y.begin(), y.end());
  for (double& v : y) v /= peak;
  std::vector<double> s = y;
  std::nth_element(s.begin(), s.begin() + s.size() / 2, s.end());
  const double median = s[s.size() / 2];
  for (double& v : s) v = std::abs(v - median);
  std::nth_element(s.begin(), s.begin() + s.size() / 2, s.end());
  return (1.0 - median) / (1.4826 * s[s.size() / 2]);
}

// On a sparse sweep the focus measure starts at wavelet level 3, whose response spans ~4x the blur: half a curve's
// samples stand on its flanks, its median and MAD are the bump's, and the pre-screen would call a clean surface
// noise. Such sweeps fit every curve. The curve: the 2 m object's centre cell (probe 320,240) on optics B's 10
// frames (pillbox PSF, levels 3-4), read off `focusdepth depth --probe`'s plot, planes near to far.
TEST(FocusCurveFitter, SparseSweepsFitCurvesThePreScreenWouldReject) {
  OpticsParams b;
  b.lens_separation_mm = 100;
  b.aperture_radius_mm = 2.5;
  b.blur_floor_px = 0.6;
  const TwoLensOptics optics_b(b);
  const auto planes = FocalSweepPlan::depth_of_field_stepped(optics_b, 0.5, 10.0).subsampled(10).distances_m();
  const std::vector<double> curve = {30, 80, 150, 250, 350, 1100, 3250, 6600, 3000, 900};
  ASSERT_LT(prescreen_snr(curve), 0.5 * FocusCurveFitOptions{}.min_snr);  // what the pre-screen would reject
  FocusCurveFitOptions o;
  o.fixed_width_px = 4.0;
  const FocusCurveFit fit = FocusCurveFitter(optics_b, planes, o).fit(curve);
  EXPECT_TRUE(fit.accepted) << "snr " << fit.snr << ", explained " << fit.explained;
  EXPECT_NEAR(1.0 / fit.params.inverse_distance_dpt, 2.0, 0.1);
}

TEST(FocusCurveFitter, BadSweepsAreInputErrors) {
  const TwoLensOptics optics;
  const auto expect_error = [&](std::vector<double> d, const std::string& needle) {
    try {
      FocusCurveFitter(optics, d, {});
      FAIL() << "no exception for " << needle;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    }
  };
  expect_error({}, "no focus distances");
  expect_error({0.5, 1, 2, 4}, "at least 5 planes");  // fewer planes than the model's 4 parameters + 1
  expect_error({0.5, 1, 2, 1.5, 4}, "not strictly monotonic");
  expect_error({0.5, 1, -2, 3, 4}, "plane 3");
  const FocusCurveFitter ok(optics, {0.5, 1, 2, 3, 4}, {});
  EXPECT_THROW(ok.fit(std::vector<double>{1, 2, 3}), InputError);
}

TEST(FocusCurveFitter, OptionsFromYaml) {
  auto y = YamlSection::from_string("kernel: lognormal\nmin_snr: 6\nmax_width_px: 8\nthreads: 1\nprescreen: false\n",
                                    "model.yaml");
  const auto o = FocusCurveFitOptions::from_yaml(y);
  EXPECT_EQ(o.kernel, FocusCurveKernel::lognormal);
  EXPECT_EQ(o.min_snr, 6.0);
  EXPECT_EQ(o.max_width_px, 8.0);
  EXPECT_EQ(o.threads, 1);
  EXPECT_FALSE(o.prescreen);
  EXPECT_TRUE(FocusCurveFitOptions{}.prescreen);
  EXPECT_EQ(FocusCurveFitOptions{}.threads, 2);
  auto no_threads = YamlSection::from_string("threads: 0\n", "model.yaml");
  EXPECT_THROW(FocusCurveFitOptions::from_yaml(no_threads), ConfigError);
  auto bad = YamlSection::from_string("kernel: cauchy\n", "model.yaml");
  EXPECT_THROW(FocusCurveFitOptions::from_yaml(bad), ConfigError);
  auto unknown = YamlSection::from_string("kernal: normal\n", "model.yaml");
  EXPECT_THROW(FocusCurveFitOptions::from_yaml(unknown), ConfigError);
}
