// depth_fit corrects focus breathing as `focusdepth depth` does (one implementation, DepthEstimator): with the
// deployment's optics saying `breathing: on`, a breathing sweep's depth is right in the first plane's geometry.
// A calibration_file that says nothing of breathing keeps that correction.
#include <gtest/gtest.h>

#include "../depth/breathing_step_scene.hpp"
#include "depth/depth_estimator.hpp"
#include "depth_fit/depth_fit_core.hpp"

using namespace focusdepth;
using Clock = DepthFitCore::Clock;

namespace {

const test::BreathingStepScene kScene;

DepthMap service_depth(const OpticsParams& optics, DepthMethod method,
                       std::shared_ptr<const CalibrationFile> calibration = nullptr) {
  DepthFitConfig config;
  config.method = method;
  config.optics = optics;
  config.calibration = std::move(calibration);
  config.model.kernel = FocusCurveKernel::normal;
  config.threshold = DepthThreshold{};
  config.reject_end_peaks = false;
  DepthFitCore core(config);
  const int n = static_cast<int>(kScene.planes_m.size());
  const Clock::time_point t0{};
  core.on_sweep_info({7, n, kScene.planes_m}, t0);
  std::vector<SweepResult> done;
  // Reverse order: the correction depends on the plane, not on arrival.
  for (int k = n; k >= 1; --k) {
    PlaneMeasure m;
    m.sweep_id = 7;
    m.plane_index = k;
    m.fm = kScene.measure(k);
    m.stride = 1;
    for (auto& r : core.on_measure(m, t0)) done.push_back(std::move(r));
  }
  EXPECT_EQ(done.size(), 1u);
  EXPECT_EQ(core.counters().errors, 0u);
  return done.empty() ? DepthMap{} : done.back().map;
}

}  // namespace

TEST(DepthFitBreathing, DepthIsInTheFirstPlanesGeometryAsTheCliGivesIt) {
  OpticsParams off = kScene.optics;
  off.breathing = false;
  const int n = static_cast<int>(kScene.planes_m.size());
  for (DepthMethod method : {DepthMethod::heisenberg, DepthMethod::model}) {
    const std::string name = depth_method_name(method);
    const DepthMap on = service_depth(kScene.optics, method);
    EXPECT_EQ(kScene.wrong_cells(on.depth), 0) << name;
    EXPECT_GT(kScene.wrong_cells(service_depth(off, method).depth), 0) << name;
    // The same numbers as the CLI's estimator fed in plane order.
    FocusCurveFitOptions model;
    model.kernel = FocusCurveKernel::normal;
    DepthEstimator cli(method, kScene.grid, n, kScene.planes_m, kScene.optics, model, true, false);
    for (int k = 1; k <= n; ++k) cli.add(k, kScene.measure(k));
    const cv::Mat cli_depth = cli.finish(DepthThreshold{}).depth;
    EXPECT_EQ(cv::norm(on.depth, cli_depth, cv::NORM_INF), 0.0) << name;
  }
}

// A calibration file that says nothing of breathing (calibrate's output for a camera set up without it) replaces
// the lens constants only: the deployment's breathing is still corrected.
TEST(DepthFitBreathing, ACalibrationSilentOnBreathingKeepsTheDeploymentsCorrection) {
  auto calibration = std::make_shared<CalibrationFile>();
  calibration->path = "cal.yaml";
  calibration->optics = kScene.optics;  // the same lens constants: the planes stay where they are
  calibration->optics.breathing = false;
  EXPECT_EQ(kScene.wrong_cells(service_depth(kScene.optics, DepthMethod::heisenberg, calibration).depth), 0);
}
