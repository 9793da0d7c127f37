#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "optics/two_lens_optics.hpp"

using namespace focusdepth;

// Hand-worked with the defaults (f1 = 25.2 mm, D1 = 49 mm, D2 = 110 mm, R = 3.2 mm, d = 4.8 µm):
//   D1·f1/(D1−f1) = 1234.8/23.8 = 51.882353 mm, so β = 1/(110 − 51.882353) mm⁻¹ = 23.8/1383.2 mm⁻¹ = 17.2064777 dpt.
//   Focus at i = 1 m, object at o = 2 m: Δ = 1 − 0.5 = 0.5 dpt; the active lens images the object at
//   b = 1/(Δ+β) = 1/17.7064777 dpt = 56.476506 mm, an object at u = 110 − 56.476506 = 53.523494 mm for lens 1,
//   whose image lies at a = 1/(1/25.2 − 1/53.523494) = 47.620963 mm; r = R·|D1/a − 1| = 3.2·0.0289587 mm
//   = 0.0926676 mm, i.e. σ = r/d = 19.3057444 px.
TEST(TwoLensOptics, HandWorkedBetaAndBlur) {
  const TwoLensOptics optics;
  EXPECT_NEAR(optics.beta_dpt(), 23.8 / 1383.2 * 1000.0, 1e-9);
  EXPECT_NEAR(optics.beta_dpt(), 17.2064777, 1e-6);
  EXPECT_NEAR(optics.blur_radius_px(2.0, 1.0), 19.3057444, 1e-6);
  EXPECT_NEAR(optics.total_blur_px(2.0, 1.0), std::hypot(19.3057444, 0.8), 1e-6);
}

TEST(TwoLensOptics, FocalPowerSpansTheLiquidLensRange) {
  const TwoLensOptics optics;
  EXPECT_NEAR(optics.focal_power_dpt(10.0), 17.3064777, 1e-6);
  EXPECT_NEAR(optics.focal_power_dpt(0.5), 19.2064777, 1e-6);
}

TEST(TwoLensOptics, FocalPowerAndPlaneRoundTrip) {
  const TwoLensOptics optics;
  for (double plane : {0.3, 0.5, 1.0, 2.37, 5.0, 10.0, 40.0}) {
    EXPECT_NEAR(optics.plane_for_focal_power_m(optics.focal_power_dpt(plane)), plane, 1e-9 * plane * plane);
  }
  EXPECT_TRUE(std::isinf(optics.plane_for_focal_power_m(optics.beta_dpt())));
  EXPECT_THROW(optics.plane_for_focal_power_m(optics.beta_dpt() - 0.1), std::domain_error);
}

TEST(TwoLensOptics, BlurIsZeroAtFocusAndGrowsOnBothSides) {
  const TwoLensOptics optics;
  for (double plane : {0.5, 1.0, 2.0, 4.0, 10.0}) {
    EXPECT_NEAR(optics.blur_radius_px(plane, plane), 0.0, 1e-9) << plane;
    EXPECT_NEAR(optics.total_blur_px(plane, plane), optics.params().blur_floor_px, 1e-9);
    double previous = 0.0;
    for (double o = plane * 1.02; o < 100.0; o *= 1.1) {  // farther side
      const double s = optics.blur_radius_px(o, plane);
      EXPECT_GT(s, previous) << "object " << o << " plane " << plane;
      previous = s;
    }
    EXPECT_GT(optics.blur_radius_px(std::numeric_limits<double>::infinity(), plane), previous);
    previous = 0.0;
    for (double o = plane / 1.02; o > 0.2; o /= 1.1) {  // nearer side
      const double s = optics.blur_radius_px(o, plane);
      EXPECT_GT(s, previous) << "object " << o << " plane " << plane;
      previous = s;
    }
  }
}

TEST(TwoLensOptics, DepthOfFieldEdgesHaveTheThresholdBlur) {
  const TwoLensOptics optics;
  for (double threshold : {0.5, 1.0, 3.0}) {
    const DepthOfField dof = optics.depth_of_field(2.0, threshold);
    EXPECT_LT(dof.near_m, 2.0);
    EXPECT_GT(dof.far_m, 2.0);
    EXPECT_NEAR(optics.blur_radius_px(dof.near_m, 2.0), threshold, 1e-6);
    EXPECT_NEAR(optics.blur_radius_px(dof.far_m, 2.0), threshold, 1e-6);
  }
}

TEST(TwoLensOptics, DepthOfFieldGrowsAsDistanceSquared) {
  const TwoLensOptics optics;
  const auto width = [&](double plane) {
    const DepthOfField dof = optics.depth_of_field(plane);
    return dof.far_m - dof.near_m;
  };
  // Constant in diopters (eq. 3.8) ⇒ width ≈ i²·(Δfar − Δnear); doubling the distance quadruples it (to a few %,
  // the second-order terms of 1/(1/i − Δ)).
  EXPECT_NEAR(width(2.0) / width(1.0), 4.0, 0.05);
  EXPECT_NEAR(width(4.0) / width(2.0), 4.0, 0.1);
  EXPECT_NEAR(width(1.0), 1.0 * (optics.depth_of_field_far_dpt() - optics.depth_of_field_near_dpt()), 1e-3);
}

TEST(TwoLensOptics, DepthOfFieldFarEdgeIsInfiniteBeyondHyperfocal) {
  const TwoLensOptics optics;
  const double hyperfocal = 1.0 / optics.depth_of_field_far_dpt(1.0);  // ≈ 41 m
  EXPECT_TRUE(std::isinf(optics.depth_of_field(hyperfocal * 1.01).far_m));
  EXPECT_TRUE(std::isfinite(optics.depth_of_field(hyperfocal * 0.99).far_m));
}

TEST(TwoLensOptics, MagnificationFromRayTransferMatrices) {
  const TwoLensOptics optics;
  // Hand-worked in-focus magnification for o = 1 m, lens by lens: the active lens (1/f2 = 1 + β) images the object at
  // b = 1/(1/f2 − 1/o) = 1/β = 58.117647 mm (m2 = −b/o = −0.0581176), lens 1 sees it at u = 110 − b = 51.882353 mm
  // and images it onto the sensor at 49 mm (m1 = −49/51.882353 = −0.944444): m = m2·m1 = 0.0548889, which is
  // D1/(o·(D2·β − 1)) = 49/(1000·0.892713).
  const double p2 = optics.focal_power_dpt(1.0);
  const double b = 1.0 / (p2 - 1.0 / 1.0);
  const double u = 0.110 - b;
  const double image_of_lens1 = 1.0 / (1.0 / 0.0252 - 1.0 / u);
  EXPECT_NEAR(image_of_lens1, 0.049, 1e-12);  // in focus: the image is on the sensor
  const double two_step = (b / 1.0) * (image_of_lens1 / u);
  EXPECT_NEAR(optics.magnification(1.0), two_step, 1e-12);
  EXPECT_NEAR(optics.magnification(1.0), 0.0548889, 1e-6);
  EXPECT_NEAR(optics.effective_focal_length_m(), 0.0548889, 1e-6);
  // In focus the chief-ray magnification equals the imaging magnification; it scales as 1/o.
  for (double o : {0.5, 1.0, 3.0, 10.0}) {
    EXPECT_NEAR(optics.magnification(o, o), optics.magnification(o), 1e-12);
    EXPECT_NEAR(optics.magnification(o) * o, optics.effective_focal_length_m(), 1e-12);
  }
  // Focus breathing: the two-lens system's magnification of a fixed object changes with the focus.
  EXPECT_NE(optics.magnification(2.0, 0.5), optics.magnification(2.0, 10.0));
}

TEST(TwoLensOptics, DefocusedMagnificationFollowsTheChiefRay) {
  const TwoLensOptics optics;
  const double o = 2.0, plane = 0.7, y = 0.1;
  // Trace by hand: from (y, θ) at the object, reach the active lens at height h2 = y + o·θ, bend by −P2·h2, reach
  // lens 1 at h1 = h2 + D2·θ2. The chief ray has h1 = 0 (aperture stop at lens 1), which fixes θ; lens 1 does not
  // bend it, and it meets the sensor at D1·θ2.
  const double p2 = optics.focal_power_dpt(plane);
  const auto h1_of = [&](double theta) {
    const double h2 = y + o * theta;
    const double theta2 = theta - p2 * h2;
    return h2 + 0.110 * theta2;
  };
  // h1 is affine in θ: solve h1(θ) = 0 from two evaluations.
  const double h0 = h1_of(0.0), slope = h1_of(1.0) - h0;
  const double theta = -h0 / slope;
  const double theta2 = theta - p2 * (y + o * theta);
  const double sensor_height = 0.049 * theta2;
  EXPECT_NEAR(optics.magnification(o, plane), std::abs(sensor_height / y), 1e-12);
}

TEST(TwoLensOptics, MagnificationAtPowerIsThePlanesAndReachesBeyondInfinity) {
  const TwoLensOptics optics;
  for (double plane : {0.5, 2.0, 10.0})
    EXPECT_NEAR(optics.magnification_at_power(4.0, optics.focal_power_dpt(plane)), optics.magnification(4.0, plane),
                1e-15);
  // Below β the lens focuses beyond infinity; the chief ray still gives D1 / |o·(1 − D2·P2) + D2|.
  const double p2 = optics.beta_dpt() - 0.5;
  EXPECT_NEAR(optics.magnification_at_power(4.0, p2), 0.049 / std::abs(4.0 * (1.0 - 0.110 * p2) + 0.110), 1e-12);
  EXPECT_THROW(optics.magnification_at_power(0.0, p2), std::invalid_argument);
}

TEST(TwoLensOptics, RejectsNonPositiveDistances) {
  const TwoLensOptics optics;
  EXPECT_THROW(optics.blur_radius_px(0.0, 1.0), std::invalid_argument);
  EXPECT_THROW(optics.blur_radius_px(1.0, -1.0), std::invalid_argument);
  EXPECT_THROW(optics.focal_power_dpt(0.0), std::invalid_argument);
  EXPECT_THROW(optics.depth_of_field(1.0, 0.0), std::invalid_argument);
  EXPECT_THROW(optics.depth_of_field(1.0, 1e6), std::invalid_argument);
}

TEST(TwoLensOptics, RejectsInconsistentParams) {
  OpticsParams p;
  p.sensor_distance_mm = 20.0;  // D1 < f1
  EXPECT_THROW(TwoLensOptics{p}, std::invalid_argument);
  p = OpticsParams{};
  p.lens_separation_mm = 40.0;  // below the 51.9 mm conjugate distance
  EXPECT_THROW(TwoLensOptics{p}, std::invalid_argument);
}

TEST(TwoLensOptics, BlurAtPowerMatchesBlurAtPlaneAndCoversBeyondInfinity) {
  const TwoLensOptics optics;
  for (double plane : {0.5, 1.3, 7.0})
    for (double o : {0.6, 2.0, 30.0})
      EXPECT_NEAR(optics.blur_radius_px_at_power(o, optics.focal_power_dpt(plane)), optics.blur_radius_px(o, plane),
                  1e-9);
  // Below β the focus lies beyond infinity: even an object at infinity is blurred, more so the lower the power.
  const double inf = std::numeric_limits<double>::infinity();
  EXPECT_NEAR(optics.blur_radius_px_at_power(inf, optics.beta_dpt()), 0.0, 1e-9);
  const double a = optics.blur_radius_px_at_power(inf, optics.beta_dpt() - 0.05);
  const double b = optics.blur_radius_px_at_power(inf, optics.beta_dpt() - 0.2);
  EXPECT_GT(a, 1.0);
  EXPECT_GT(b, 3.0 * a);
  EXPECT_NEAR(optics.total_blur_px_at_power(inf, optics.beta_dpt() - 0.05), std::hypot(a, 0.8), 1e-12);
}
