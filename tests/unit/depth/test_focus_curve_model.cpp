#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <memory>

#include "config/config_error.hpp"
#include "depth/model/blur_profile.hpp"
#include "depth/model/focus_curve_model.hpp"

using namespace focusdepth;

TEST(BlurProfile, ReproducesEq325ForEveryObjectAndPlane) {
  OpticsParams other;
  other.lens_separation_mm = 125.0;
  other.aperture_radius_mm = 2.1;
  for (const OpticsParams& p : {OpticsParams{}, other}) {
    const TwoLensOptics optics(p);
    const BlurProfile blur = BlurProfile::from_optics(optics);
    for (double plane : {0.5, 0.9, 2.0, 6.0, 10.0}) {
      for (double object : {0.45, 0.7, 1.3, 3.0, 9.0, 40.0}) {
        const double delta = 1.0 / plane - 1.0 / object;
        const double expected = optics.blur_radius_px(object, plane);
        EXPECT_NEAR(std::sqrt(blur.squared_px(delta)), expected, 1e-9 * (1 + expected)) << plane << " " << object;
      }
    }
  }
}

TEST(BlurProfile, ConstantsFromTheOpticsEquationsAgreeWithTheSampledOnes) {
  const OpticsParams p;
  const TwoLensOptics optics(p);
  const BlurProfile sampled = BlurProfile::from_optics(optics);
  double s = 0, k = 0;
  BlurProfile::constants(optics.beta_dpt(), p.sensor_distance_mm * 1e-3, double{p.lens_separation_mm * 1e-3},
                         p.aperture_radius_mm * 1e-3 / (p.pixel_pitch_um * 1e-6), &s, &k);
  EXPECT_NEAR(s, sampled.scale_px_per_dpt, 1e-9 * s);
  EXPECT_NEAR(k, sampled.asymmetry_m, 1e-9);
  // Nearer than the plane blurs faster than farther by the same diopters (figs. 3-18, 3-19).
  EXPECT_GT(sampled.squared_px(-0.3), sampled.squared_px(0.3));
}

TEST(BlurProfile, DerivativeMatchesFiniteDifferences) {
  const BlurProfile blur = BlurProfile::from_optics(TwoLensOptics());
  for (double d : {-1.2, -0.3, -0.01, 0.0, 0.02, 0.4, 1.5}) {
    const double h = 1e-6;
    const double fd = (blur.squared_px(d + h) - blur.squared_px(d - h)) / (2 * h);
    EXPECT_NEAR(blur.squared_derivative(d), fd, 1e-4 * (1 + std::abs(fd))) << d;
  }
}

TEST(FocusCurveModel, KernelsPeakAtOneInFocusAndFallAway) {
  const BlurProfile blur = BlurProfile::from_optics(TwoLensOptics());
  for (auto k : {FocusCurveKernel::normal, FocusCurveKernel::lognormal}) {
    const FocusCurveModel m(blur, k);
    EXPECT_DOUBLE_EQ(m.kernel(0.5, 0.5, 1.2).g, 1.0);
    double previous = 1.0;
    for (double d = 0.01; d < 1.0; d += 0.05) {
      const double g = m.kernel(0.5 + d, 0.5, 1.2).g;
      EXPECT_LT(g, previous) << d;
      previous = g;
    }
    FocusCurveParams p{0.5, 1.2, 3.0, 0.25};
    EXPECT_DOUBLE_EQ(m.evaluate(0.5, p), 3.25);
  }
  // The two kernels differ: normal is 1/(1+q), lognormal exp(−ln²(1+q)/2); at q = 1 (σ = w) 0.5 against 0.787.
  const double w = std::sqrt(blur.squared_px(0.1));
  EXPECT_NEAR(FocusCurveModel(blur, FocusCurveKernel::normal).kernel(0.6, 0.5, w).g, 0.5, 1e-12);
  EXPECT_NEAR(FocusCurveModel(blur, FocusCurveKernel::lognormal).kernel(0.6, 0.5, w).g,
              std::exp(-0.5 * std::log(2.0) * std::log(2.0)), 1e-12);
}

TEST(FocusCurveModel, AnalyticPartialsMatchFiniteDifferences) {
  const BlurProfile blur = BlurProfile::from_optics(TwoLensOptics());
  for (auto k : {FocusCurveKernel::normal, FocusCurveKernel::lognormal}) {
    const FocusCurveModel m(blur, k);
    for (double x : {0.2, 0.48, 0.55, 1.1}) {
      const double u = 0.5, w = 1.7, h = 1e-7;
      const auto v = m.kernel(x, u, w);
      const double du = (m.kernel(x, u + h, w).g - m.kernel(x, u - h, w).g) / (2 * h);
      const double dw = (m.kernel(x, u, w + h).g - m.kernel(x, u, w - h).g) / (2 * h);
      EXPECT_NEAR(v.dg_du, du, 1e-5 * (1 + std::abs(du))) << focus_curve_kernel_name(k) << " " << x;
      EXPECT_NEAR(v.dg_dw, dw, 1e-5 * (1 + std::abs(dw))) << focus_curve_kernel_name(k) << " " << x;
    }
  }
}

TEST(FocusCurveModel, KernelNamesRoundTripAndUnknownNamesAreInputErrors) {
  for (auto k : {FocusCurveKernel::normal, FocusCurveKernel::lognormal}) {
    EXPECT_EQ(parse_focus_curve_kernel(focus_curve_kernel_name(k)), k);
  }
  try {
    parse_focus_curve_kernel("cauchy");
    FAIL() << "no exception";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("cauchy"), std::string::npos);
  }
}

// The solver's trial steps take value() for kernel().g: it must be the same number bit for bit (the fits' results
// do not depend on which of the two a step used), for every kernel, near and far from focus.
TEST(FocusCurveModel, ValueIsTheKernelsGBitForBit) {
  const BlurProfile blur = BlurProfile::from_optics(TwoLensOptics());
  const auto response = std::make_shared<const FocusResponseTable>(
      std::vector<double>{0, 0.5, 1, 1.5, 2, 3, 5, 8}, std::vector<double>{1, 0.99, 0.9, 0.5, 0.2, 0.05, 0.01, 0});
  const FocusCurveModel models[] = {FocusCurveModel(blur, FocusCurveKernel::normal),
                                    FocusCurveModel(blur, FocusCurveKernel::lognormal),
                                    FocusCurveModel(blur, response)};
  int compared = 0;
  for (const FocusCurveModel& m : models) {
    for (double plane : {0.1, 0.55, 1.0, 1.9}) {
      for (double u : {0.1, 0.5500001, 0.7, 1.2, 1.95}) {
        for (double w : {0.3, 0.8, 2.5, 30.0}) {
          const double g = m.kernel(plane, u, w).g, v = m.value(plane, u, w);
          EXPECT_EQ(std::memcmp(&g, &v, sizeof g), 0) << plane << " " << u << " " << w << ": " << g << " vs " << v;
          ++compared;
        }
      }
    }
  }
  EXPECT_EQ(compared, 3 * 4 * 5 * 4);
}
