// depth_fit's method per sweep (depth_fit.method auto|heisenberg|model|gauss, depth_method.hpp's rule): which
// estimator each sweep gets, that model is accurate on a few-frame sweep, and that an explicit method a sweep cannot
// run is a counted refusal, never a silently different method.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "config/config_error.hpp"
#include "depth/model/focus_curve_model.hpp"
#include "depth_fit/depth_fit_core.hpp"
#include "optics/focal_sweep_plan.hpp"

using namespace focusdepth;
using Clock = DepthFitCore::Clock;

namespace {

// n planes from 0.5 m to 10 m, evenly spaced in diopters.
std::vector<double> frames(int n) {
  return FocalSweepPlan::uniform_diopters(TwoLensOptics(), 0.5, 10.0, n).distances_m();
}

// Plane `plane`'s focus map of a scene at truth_m everywhere, following the normal focus-curve model (w = 3 px),
// with a little noise.
PlaneMeasure model_measure(std::uint32_t sweep, const std::vector<double>& planes, int plane, double truth_m,
                           unsigned seed) {
  static const FocusCurveModel model(BlurProfile::from_optics(TwoLensOptics()), FocusCurveKernel::normal);
  std::mt19937 rng(seed * 1000 + static_cast<unsigned>(plane));
  std::normal_distribution<double> noise(0.0, 0.01);
  PlaneMeasure m;
  m.sweep_id = sweep;
  m.plane_index = plane;
  m.fm = cv::Mat(6, 8, CV_32F);
  const double u = 1.0 / planes[static_cast<std::size_t>(plane - 1)];
  for (int y = 0; y < m.fm.rows; ++y)
    for (int x = 0; x < m.fm.cols; ++x)
      m.fm.at<float>(y, x) =
          static_cast<float>(std::max(0.0, model.evaluate(u, {1.0 / truth_m, 3.0, 5.0, 1.0}) + noise(rng)));
  m.frame_stamp_ns = 1000 + static_cast<std::uint64_t>(plane);
  return m;
}

DepthFitConfig config(std::optional<DepthMethod> method, bool optics = true) {
  DepthFitConfig c;
  c.method = method;
  if (optics) c.optics = OpticsParams{};
  c.model.kernel = FocusCurveKernel::normal;  // the synthetic curves follow the normal model
  return c;
}

// Runs one whole sweep; returns its result (the last one finished).
SweepResult run(DepthFitCore& core, std::uint32_t id, const std::vector<double>& planes, bool with_distances,
                double truth_m = 2.0) {
  const Clock::time_point t0{};
  const int n = static_cast<int>(planes.size());
  core.on_sweep_info({id, n, with_distances ? planes : std::vector<double>{}}, t0);
  std::vector<SweepResult> done;
  for (int p = 1; p <= n; ++p)
    for (auto& r : core.on_measure(model_measure(id, planes, p, truth_m, id), t0)) done.push_back(std::move(r));
  EXPECT_EQ(done.size(), 1u);
  return done.empty() ? SweepResult{} : done.back();
}

}  // namespace

TEST(DepthFitMethods, AutoChoosesByPlaneCountDistancesAndOptics) {
  DepthFitCore core(config(std::nullopt));
  EXPECT_EQ(run(core, 1, frames(10), true).method, DepthMethod::model);        // few frames, distances, optics
  EXPECT_EQ(run(core, 2, frames(70), true).method, DepthMethod::heisenberg);   // dense sweep
  EXPECT_EQ(run(core, 3, frames(10), false).method, DepthMethod::heisenberg);  // no distances: index units
  EXPECT_FALSE(run(core, 3 + 1, frames(10), false).map.metric);
  DepthFitCore no_optics(config(std::nullopt, false));
  EXPECT_EQ(run(no_optics, 5, frames(10), true).method, DepthMethod::heisenberg);
  EXPECT_EQ(core.counters().errors, 0u);
  EXPECT_EQ(core.counters().sweeps_by_method[static_cast<int>(DepthMethod::model)], 1u);
  EXPECT_EQ(core.counters().sweeps_by_method[static_cast<int>(DepthMethod::heisenberg)], 3u);
}

TEST(DepthFitMethods, ExplicitMethodIsUsedWhateverThePlaneCount) {
  for (DepthMethod m : {DepthMethod::heisenberg, DepthMethod::model, DepthMethod::gauss}) {
    DepthFitCore core(config(m));
    EXPECT_EQ(run(core, 1, frames(10), true).method, m);
    EXPECT_EQ(run(core, 2, frames(70), true).method, m);
  }
}

TEST(DepthFitMethods, ModelOnATenFrameSweepIsNearTheTruth) {
  const auto planes = frames(10);
  for (double truth : {1.0, 2.7}) {
    DepthFitCore core(config(std::nullopt));
    const SweepResult r = run(core, 1, planes, true, truth);
    ASSERT_EQ(r.method, DepthMethod::model);
    ASSERT_TRUE(r.complete);
    EXPECT_TRUE(r.error.empty()) << r.error;
    ASSERT_EQ(r.map.depth.size(), cv::Size(8, 6));
    EXPECT_DOUBLE_EQ(r.map.coverage, 1.0);
    for (int y = 0; y < r.map.depth.rows; ++y)
      for (int x = 0; x < r.map.depth.cols; ++x) EXPECT_NEAR(r.map.depth.at<float>(y, x), truth, 0.01 * truth);
  }
}

TEST(DepthFitMethods, ExplicitModelWithoutDistancesIsACountedRefusal) {
  for (DepthMethod m : {DepthMethod::model, DepthMethod::gauss}) {
    DepthFitCore core(config(m));
    const auto planes = frames(10);
    const Clock::time_point t0{};
    // One measure before the SweepInfo (held), the rest after: all dropped, nothing published.
    EXPECT_TRUE(core.on_measure(model_measure(9, planes, 1, 2.0, 1), t0).empty());
    try {
      core.on_sweep_info({9, 10, {}}, t0);
      FAIL() << "no refusal";
    } catch (const InputError& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find("sweep 9"), std::string::npos) << what;
      EXPECT_NE(what.find("depth_fit.method " + depth_method_name(m)), std::string::npos) << what;
      EXPECT_NE(what.find("focus distance"), std::string::npos) << what;
    }
    for (int p = 2; p <= 10; ++p) EXPECT_TRUE(core.on_measure(model_measure(9, planes, p, 2.0, 1), t0).empty());
    EXPECT_EQ(core.counters().errors, 1u);  // one per sweep, not per plane
    EXPECT_EQ(core.counters().sweeps_refused, 1u);
    EXPECT_EQ(core.counters().measures_dropped, 10u);
    EXPECT_EQ(core.sweeps_in_flight(), 0u);
    EXPECT_TRUE(core.on_timer(t0 + std::chrono::seconds(60)).empty());
    EXPECT_TRUE(core.flush().empty());
    // The next sweep, with distances, runs.
    EXPECT_EQ(run(core, 10, planes, true).method, m);
  }
}

TEST(DepthFitMethods, IncompleteModelSweepFitsThePlanesPresentOrSaysWhy) {
  const auto planes = frames(10);
  const Clock::time_point t0{};
  DepthFitCore core(config(DepthMethod::model));
  core.on_sweep_info({1, 10, planes}, t0);
  for (int p = 3; p <= 10; ++p) core.on_measure(model_measure(1, planes, p, 2.0, 1), t0);  // 1 and 2 lost
  auto done = core.on_timer(t0 + std::chrono::seconds(5));
  ASSERT_EQ(done.size(), 1u);
  EXPECT_FALSE(done[0].complete);
  EXPECT_TRUE(done[0].error.empty()) << done[0].error;
  EXPECT_GT(done[0].map.coverage, 0.5);
  EXPECT_NEAR(done[0].map.depth.at<float>(3, 4), 2.0f, 0.02f);
  // Three planes: too few for 4 parameters; the map is empty and the reason given, counted.
  core.on_sweep_info({2, 10, planes}, t0);
  for (int p = 3; p <= 5; ++p) core.on_measure(model_measure(2, planes, p, 2.0, 1), t0);
  done = core.on_timer(t0 + std::chrono::seconds(5));
  ASSERT_EQ(done.size(), 1u);
  EXPECT_TRUE(done[0].map.depth.empty());
  EXPECT_NE(done[0].error.find("model with 3 of 10 planes"), std::string::npos) << done[0].error;
  EXPECT_EQ(core.counters().finish_errors, 1u);
}

TEST(DepthFitMethods, ConfigReadsMethodAndModelBlockAndRejectsUnknownMethodNamingTheKey) {
  auto yaml = YamlSection::from_string("method: gauss\n", "l.yaml");
  EXPECT_EQ(DepthFitConfig::from_yaml(yaml).method, DepthMethod::gauss);
  auto automatic = YamlSection::from_string("threshold: none\n", "l.yaml");
  EXPECT_FALSE(DepthFitConfig::from_yaml(automatic).method.has_value());
  auto explicit_auto = YamlSection::from_string("method: auto\n", "l.yaml");
  EXPECT_FALSE(DepthFitConfig::from_yaml(explicit_auto).method.has_value());
  auto model = YamlSection::from_string("method: model\nmodel:\n  kernel: lognormal\n  min_snr: 4\n", "l.yaml");
  const DepthFitConfig c = DepthFitConfig::from_yaml(model, OpticsParams{});
  EXPECT_EQ(c.model.kernel, FocusCurveKernel::lognormal);
  EXPECT_DOUBLE_EQ(c.model.min_snr, 4.0);
  EXPECT_TRUE(c.optics.has_value());
  auto bad_model = YamlSection::from_string("model:\n  kernal: normal\n", "l.yaml");
  EXPECT_THROW(DepthFitConfig::from_yaml(bad_model), ConfigError);
  auto unknown = YamlSection::from_string("method: argmax\n", "l.yaml");
  try {
    DepthFitConfig::from_yaml(unknown);
    FAIL() << "accepted method argmax";
  } catch (const ConfigError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("method"), std::string::npos) << what;
    EXPECT_NE(what.find("argmax"), std::string::npos) << what;
  }
}

// The end-peak rule of `focusdepth depth` holds in the service (DepthEstimator applies it for every method): with a
// threshold, a surface beyond the sweep's far plane (its curve rising to the last plane, cut off there) is not
// reported at the last plane.
TEST(DepthFitMethods, WithAThresholdEndPeaksAreRejected) {
  for (DepthMethod method : {DepthMethod::heisenberg, DepthMethod::model}) {
    SCOPED_TRACE(depth_method_name(method));
    DepthFitConfig c = config(method);
    c.threshold = DepthThreshold::parse("fixed:0.9");
    DepthFitCore core(c);
    const SweepResult beyond = run(core, 1, frames(20), true, 30.0);
    EXPECT_EQ(beyond.map.coverage, 0.0);
    const SweepResult inside = run(core, 2, frames(20), true, 2.0);  // the same sweep on a surface inside it
    EXPECT_GT(inside.map.coverage, 0.9);
    if (method == DepthMethod::model) continue;  // the model also refuses end peaks before fitting
    c.reject_end_peaks = false;
    DepthFitCore keeping(c);
    EXPECT_GT(run(keeping, 3, frames(20), true, 30.0).map.coverage, 0.9);
  }
}

// A model fit keeps every map until its sweep finishes: a map handed over (an rvalue nothing else holds) is kept
// as it is, but one the caller still holds, and may rewrite for its next plane, is copied; so are the measures held
// before their SweepInfo. The same maps, handed over, held by the caller and overwritten, or arriving before the
// plan, give the same map bit for bit.
TEST(DepthFitMethods, ModelKeepsAHandedOverMapAndCopiesOneTheCallerHolds) {
  const auto planes = frames(10);
  const int n = static_cast<int>(planes.size());
  const Clock::time_point t0{};
  DepthFitCore handed(config(DepthMethod::model));
  const SweepResult reference = run(handed, 1, planes, true, 3.0);
  ASSERT_FALSE(reference.map.depth.empty());
  ASSERT_GT(reference.map.coverage, 0.5);

  DepthFitCore held(config(DepthMethod::model));
  held.on_sweep_info({1, n, planes}, t0);
  PlaneMeasure reused = model_measure(1, planes, 1, 3.0, 1);  // one buffer for every plane, rewritten
  std::vector<SweepResult> done;
  for (int p = 1; p <= n; ++p) {
    model_measure(1, planes, p, 3.0, 1).fm.copyTo(reused.fm);
    reused.plane_index = p;
    for (auto& r : held.on_measure(reused, t0)) done.push_back(std::move(r));
    reused.fm.setTo(cv::Scalar(1e6));  // the caller's next use of its buffer must not reach the kept map
  }
  ASSERT_EQ(done.size(), 1u);
  EXPECT_EQ(cv::norm(done[0].map.depth, reference.map.depth, cv::NORM_INF | cv::NORM_RELATIVE), 0.0);
  for (const cv::Mat& spare : done[0].spare_maps) EXPECT_NE(spare.data, reused.fm.data);  // its own copies

  DepthFitCore early(config(DepthMethod::model));
  std::vector<PlaneMeasure> kept;  // the caller keeps a header of each map it hands in
  for (int p = 1; p <= n; ++p) {
    kept.push_back(model_measure(1, planes, p, 3.0, 1));
    EXPECT_TRUE(early.on_measure(kept.back(), t0).empty());
    kept.back().fm.setTo(cv::Scalar(1e6));
  }
  done = early.on_sweep_info({1, n, planes}, t0);
  ASSERT_EQ(done.size(), 1u);
  EXPECT_EQ(cv::norm(done[0].map.depth, reference.map.depth, cv::NORM_INF | cv::NORM_RELATIVE), 0.0);
  EXPECT_EQ(reference.spare_maps.size(), static_cast<std::size_t>(n));  // the handed-over maps come back
}
