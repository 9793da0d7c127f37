// FocusCurveProfile (variable projection for a known width) and the projected solver of FocusCurveFitter, against
// the model itself and against the full TinySolver fit over (u, w, a, b).
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "depth/model/focus_curve_fitter.hpp"
#include "depth/model/focus_curve_profile.hpp"
#include "optics/focal_sweep_plan.hpp"

using namespace focusdepth;

namespace {

std::vector<double> ten_frames() {
  return FocalSweepPlan::depth_of_field_stepped(TwoLensOptics(), 0.5, 10.0).subsampled(10).distances_m();
}

std::vector<double> diopters(const std::vector<double>& metres) {
  std::vector<double> d;
  for (double m : metres) d.push_back(1.0 / m);
  return d;
}

std::vector<double> model_curve(const FocusCurveModel& model, const std::vector<double>& plane_dpt,
                                const FocusCurveParams& p, double noise, std::mt19937& rng) {
  std::normal_distribution<double> n(0.0, noise);
  std::vector<double> y;
  for (double x : plane_dpt) y.push_back(std::max(0.0, model.evaluate(x, p) + n(rng)));
  return y;
}

}  // namespace

class ProfileKernels : public ::testing::TestWithParam<FocusCurveKernel> {};

// The tabulated kernel (cubic Hermite between nodes) is the model's kernel, and so is its derivative.
TEST_P(ProfileKernels, TabulatedKernelMatchesTheModel) {
  const FocusCurveModel model(BlurProfile::from_optics(TwoLensOptics()), GetParam());
  const auto planes = diopters(ten_frames());
  const double w = 2.5;
  const FocusCurveProfile profile(model, planes, w, FocusCurveFitOptions{}.nodes_per_width);
  std::vector<double> g(planes.size()), d(planes.size());
  double worst_g = 0, worst_d = 0, max_d = 0;
  for (double u = 0.1; u <= 2.0; u += 0.00137) {
    profile.kernel(u, g.data(), d.data());
    for (std::size_t k = 0; k < planes.size(); ++k) {
      const auto truth = model.kernel(planes[k], u, w);
      worst_g = std::max(worst_g, std::abs(g[k] - truth.g));
      worst_d = std::max(worst_d, std::abs(d[k] - truth.dg_du));
      max_d = std::max(max_d, std::abs(truth.dg_du));
    }
  }
  EXPECT_LT(worst_g, 1e-3);          // of the peak g = 1
  EXPECT_LT(worst_d, 0.02 * max_d);  // of the steepest slope
}

// On noisy model curves with the width known, the projected solver and the full TinySolver fit (w fixed to the same
// value, and w free over all four parameters) give the same depth within a small part of the depth of field and
// accept the same curves. Where the fixed-width fits differ by more, the full fit has stopped short of the optimum
// (TinySolver's tolerances): the projected fit then has the lower residual.
TEST_P(ProfileKernels, ProjectedFitAgreesWithTheFullFit) {
  const auto planes = ten_frames();
  const double w = 2.5;
  FocusCurveFitOptions projected, full, free;
  projected.kernel = full.kernel = free.kernel = GetParam();
  projected.fixed_width_px = full.fixed_width_px = w;
  full.solver = FocusCurveSolver::full;
  const FocusCurveFitter fast(TwoLensOptics(), planes, projected), reference(TwoLensOptics(), planes, full),
      four(TwoLensOptics(), planes, free);
  const double dof = 1.0 / fast.model().blur().scale_px_per_dpt;  // dpt per px of blur
  std::mt19937 rng(17);
  std::uniform_real_distribution<double> pick(1.0 / 5.0, 1.0 / 0.6);
  int both = 0, differ = 0, apart = 0, four_accepted = 0;
  double sum_free2 = 0, err_fast2 = 0, err_four2 = 0;
  for (int i = 0; i < 400; ++i) {
    const FocusCurveParams truth{pick(rng), w, 10.0, 2.0};
    const auto y = model_curve(fast.model(), fast.plane_dpt(), truth, 0.05, rng);
    const FocusCurveFit a = fast.fit(y), b = reference.fit(y), c = four.fit(y);
    differ += a.accepted != b.accepted;
    if (!a.accepted || !b.accepted) continue;
    ++both;
    const double du = std::abs(a.params.inverse_distance_dpt - b.params.inverse_distance_dpt) / dof;
    if (du > 0.01) {
      ++apart;
      EXPECT_LT(a.rms_residual, b.rms_residual) << truth.inverse_distance_dpt;
      EXPECT_LT(du, 0.1) << truth.inverse_distance_dpt;
    } else {
      EXPECT_NEAR(a.explained, b.explained, 1e-4);
      EXPECT_NEAR(a.stderr_dpt, b.stderr_dpt, 0.02 * b.stderr_dpt);
    }
    if (c.accepted) {
      ++four_accepted;
      const double d = (a.params.inverse_distance_dpt - c.params.inverse_distance_dpt) / dof;
      sum_free2 += d * d;
      err_fast2 += std::pow((a.params.inverse_distance_dpt - truth.inverse_distance_dpt) / dof, 2);
      err_four2 += std::pow((c.params.inverse_distance_dpt - truth.inverse_distance_dpt) / dof, 2);
    }
  }
  EXPECT_GT(both, 300);
  EXPECT_LE(differ, 4);
  EXPECT_LE(apart, both / 20);
  ASSERT_GT(four_accepted, 300);
  const double rms_free = std::sqrt(sum_free2 / four_accepted), rms_fast = std::sqrt(err_fast2 / four_accepted),
               rms_four = std::sqrt(err_four2 / four_accepted);
  EXPECT_LT(rms_free, 0.3);  // the 4-parameter fit: the same depth within a third of the depth of field (rms)
  EXPECT_LE(rms_fast, rms_four);  // and knowing w is no less accurate
  std::cout << "fixed w: " << apart << " of " << both << " fits differ by > 0.01 dof; w free: rms difference "
            << rms_free << " dof; rms error " << rms_fast << " (projected) vs " << rms_four << " (4 parameters)\n";
}

INSTANTIATE_TEST_SUITE_P(Kernels, ProfileKernels,
                         ::testing::Values(FocusCurveKernel::normal, FocusCurveKernel::lognormal),
                         [](const auto& info) { return focus_curve_kernel_name(info.param); });

// A peak half-way between two planes has two nearly equal samples; the grid covers the whole bracket, so the fit
// finds the surface whichever of the two samples is higher.
TEST(FocusCurveProfile, FindsSurfacesAnywhereInTheBracket) {
  const FocusCurveModel model(BlurProfile::from_optics(TwoLensOptics()), FocusCurveKernel::lognormal);
  const auto planes = diopters(ten_frames());
  const FocusCurveProfile profile(model, planes, 3.0, FocusCurveFitOptions{}.nodes_per_width);
  std::vector<double> g(planes.size()), d(planes.size());
  for (std::size_t k = 1; k + 1 < planes.size(); ++k) {
    for (double t : {-0.45, -0.2, 0.0, 0.3, 0.5}) {
      const double u = planes[k] + t * (t < 0 ? planes[k] - planes[k - 1] : planes[k + 1] - planes[k]);
      std::mt19937 rng(static_cast<unsigned>(k));
      const auto y = model_curve(model, planes, {u, 3.0, 4.0, 1.0}, 0.0, rng);
      const std::size_t peak = static_cast<std::size_t>(std::max_element(y.begin(), y.end()) - y.begin());
      const auto m = profile.minimise(y.data(), peak, 20, g.data(), d.data());
      ASSERT_TRUE(m.found) << k << " " << t;
      EXPECT_NEAR(m.inverse_distance_dpt, u, 1e-5) << k << " " << t;
      EXPECT_NEAR(m.gain, 4.0, 1e-3);
      EXPECT_NEAR(m.offset, 1.0, 1e-3);
    }
  }
  // A flat curve has no a > 0 anywhere: not found.
  const std::vector<double> flat(planes.size(), 2.0);
  EXPECT_FALSE(profile.minimise(flat.data(), 3, 20, g.data(), d.data()).found);
}
