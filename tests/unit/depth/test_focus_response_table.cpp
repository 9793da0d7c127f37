// The measured focus response as a table: monotone between its nodes, through them, with the derivative the fit
// uses; malformed tables are refused; the model uses it as its kernel at its half width.
#include <gtest/gtest.h>

#include <cmath>

#include "config/config_error.hpp"
#include "depth/model/focus_curve_fitter.hpp"
#include "depth/model/focus_curve_model.hpp"
#include "depth/model/focus_response_table.hpp"

using namespace focusdepth;

namespace {

// A pillbox-like response: flat near focus, then a steep fall (what the lognormal cannot take).
FocusResponseTable flat_topped() {
  return FocusResponseTable({0, 0.5, 1, 1.5, 2, 3, 5, 8}, {1, 0.99, 0.9, 0.5, 0.2, 0.05, 0.01, 0});
}

}  // namespace

TEST(FocusResponseTable, PassesThroughItsNodesAndIsMonotoneBetweenThem) {
  const FocusResponseTable t = flat_topped();
  for (std::size_t i = 0; i < t.sigma_px().size(); ++i) EXPECT_NEAR(t.at(t.sigma_px()[i]), t.values()[i], 1e-12);
  double previous = 1.0;
  for (double s = 0; s <= 10.0; s += 0.001) {
    const double g = t.at(s);
    ASSERT_LE(g, previous + 1e-12) << "rises at " << s << " px";
    ASSERT_GE(g, 0.0);
    previous = g;
  }
  EXPECT_DOUBLE_EQ(t.at(20.0), 0.0);  // flat beyond the last node
}

TEST(FocusResponseTable, DerivativeInSigmaSquaredMatchesFiniteDifferences) {
  const FocusResponseTable t = flat_topped();
  for (double s2 : {0.1, 0.3, 0.9, 1.7, 2.4, 5.0, 12.0, 40.0}) {
    const double h = 1e-6;
    const double numeric = (t.at_squared(s2 + h).g - t.at_squared(s2 - h).g) / (2 * h);
    EXPECT_NEAR(t.at_squared(s2).dg_dsigma2, numeric, 1e-5) << "at sigma^2 " << s2;
  }
}

TEST(FocusResponseTable, HalfWidthIsWhereItCrossesOneHalf) {
  const FocusResponseTable t = flat_topped();
  EXPECT_NEAR(t.half_width_px(), 1.5, 1e-9);  // a node at exactly 0.5
  EXPECT_NEAR(t.at(t.half_width_px()), 0.5, 1e-9);
}

TEST(FocusResponseTable, MalformedTablesAreRefused) {
  EXPECT_THROW(FocusResponseTable({0, 1}, {1, 0}), InputError);              // too few nodes
  EXPECT_THROW(FocusResponseTable({0.1, 1, 2}, {1, 0.5, 0}), InputError);    // not from focus
  EXPECT_THROW(FocusResponseTable({0, 1, 1}, {1, 0.5, 0}), InputError);      // blur not increasing
  EXPECT_THROW(FocusResponseTable({0, 1, 2}, {1, 0.3, 0.4}), InputError);    // rises
  EXPECT_THROW(FocusResponseTable({0, 1, 2}, {0.9, 0.3, 0}), InputError);    // not 1 in focus
  EXPECT_THROW(FocusResponseTable({0, 1, 2}, {1, 0.8, 0.6}), InputError);    // never below 1/2
  EXPECT_THROW(FocusResponseTable({0, 1, 2}, {1, 0.5}), InputError);         // counts differ
  EXPECT_THROW(FocusResponseTable({0, 1, 2}, {1, -0.1, -0.2}), InputError);  // outside [0, 1]
}

TEST(FocusCurveModel, MeasuredKernelAtItsHalfWidthIsTheTable) {
  const auto table = std::make_shared<const FocusResponseTable>(flat_topped());
  const BlurProfile blur = BlurProfile::from_optics(TwoLensOptics{});
  const FocusCurveModel model(blur, table);
  const double u = 1.0 / 2.0;  // a surface at 2 m
  for (double plane : {0.3, 0.45, 0.49, 0.5, 0.52, 0.6, 0.9}) {
    const double sigma = std::sqrt(blur.squared_px(plane - u));
    const auto k = model.kernel(plane, u, table->half_width_px());
    EXPECT_NEAR(k.g, table->at(sigma), 1e-12) << "plane " << plane;
    // The derivatives the fit uses, against finite differences of g.
    const double h = 1e-7;
    const double du =
        (model.kernel(plane, u + h, table->half_width_px()).g - model.kernel(plane, u - h, table->half_width_px()).g) /
        (2 * h);
    EXPECT_NEAR(k.dg_du, du, 1e-4 * (1.0 + std::abs(du))) << "plane " << plane;
  }
  // Twice the width: the table stretched, g(σ) = G(σ/2).
  const double sigma = std::sqrt(blur.squared_px(0.55 - u));
  EXPECT_NEAR(model.kernel(0.55, u, 2 * table->half_width_px()).g, table->at(sigma / 2), 1e-12);
}

TEST(FocusCurveFitter, FitsWithTheMeasuredKernelWhenThereIsOne) {
  const auto table = std::make_shared<const FocusResponseTable>(flat_topped());
  const TwoLensOptics optics{};
  const BlurProfile blur = BlurProfile::from_optics(optics);
  std::vector<double> distances;
  for (int k = 0; k < 20; ++k) distances.push_back(1.0 / (2.0 - 0.05 * k));  // 2 .. 1.05 dpt, 0.05 dpt apart
  const double u_true = 1.37;                                                // a surface at 0.73 m
  std::vector<double> curve;
  for (double d : distances) curve.push_back(2.0 * table->at(std::sqrt(blur.squared_px(1.0 / d - u_true))) + 0.3);
  FocusCurveFitOptions measured;
  measured.response = table;
  measured.shared_width = false;  // the table's own width
  const FocusCurveFitter with_table(optics, distances, measured);
  EXPECT_EQ(with_table.model().response(), table.get());
  const FocusCurveFit f = with_table.fit(curve);
  ASSERT_TRUE(f.accepted);
  EXPECT_NEAR(f.params.width_px, table->half_width_px(), 1e-12);
  EXPECT_NEAR(f.params.inverse_distance_dpt, u_true, 1e-3);
  // The built-in lognormal at the same width does not fit that shape as well: the measured kernel is really used.
  FocusCurveFitOptions lognormal;
  lognormal.fixed_width_px = table->half_width_px();
  const FocusCurveFit g = FocusCurveFitter(optics, distances, lognormal).fit(curve);
  EXPECT_GT(g.rms_residual, 10 * f.rms_residual + 1e-6);
}
