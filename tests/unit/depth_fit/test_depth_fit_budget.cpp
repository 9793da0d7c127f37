// depth_fit's memory budgets and plane cap (issue 9's audit: 16 sweeps × 255 planes with plane 1 withheld held
// 4.9 GB). Maps here are 4×6 floats, 96 bytes, so budgets of a few maps show the rule.
#include <gtest/gtest.h>

#include <cmath>

#include "../error_of.hpp"
#include "config/config_error.hpp"
#include "depth_fit/depth_fit_core.hpp"

using namespace focusdepth;
using namespace std::chrono_literals;
using Clock = DepthFitCore::Clock;

namespace {

constexpr std::size_t kMap = 4 * 6 * sizeof(float);

PlaneMeasure measure(std::uint32_t sweep, int plane) {
  PlaneMeasure m;
  m.sweep_id = sweep;
  m.plane_index = plane;
  const double d = plane - 3;
  m.fm = cv::Mat(4, 6, CV_32F, cv::Scalar(static_cast<float>(std::exp(-d * d))));
  m.frame_stamp_ns = 1000 + static_cast<std::uint64_t>(plane);
  return m;
}

SweepPlanInfo plan(std::uint32_t sweep) { return {sweep, 5, {1.0, 2.0, 3.0, 4.0, 5.0}}; }

DepthFitConfig config(std::size_t sweep_maps, std::size_t total_maps, DepthMethod method = DepthMethod::heisenberg) {
  DepthFitConfig c;
  c.method = method;
  c.optics = OpticsParams{};
  c.max_sweep_bytes = sweep_maps * kMap;
  c.max_held_bytes = total_maps * kMap;
  return c;
}

using test::error_of;

}  // namespace

// In plane order Heisenberg holds nothing, so a one-map budget passes every sweep.
TEST(DepthFitBudget, InOrderSweepsHoldNoMaps) {
  DepthFitCore core(config(1, 1));
  const Clock::time_point t0{};
  core.on_sweep_info(plan(1), t0);
  std::vector<SweepResult> done;
  for (int p = 1; p <= 5; ++p) {
    done = core.on_measure(measure(1, p), t0);
    EXPECT_EQ(core.held_bytes(), 0u);
  }
  ASSERT_EQ(done.size(), 1u);
  EXPECT_TRUE(done[0].complete);
  EXPECT_EQ(core.counters().measures_over_budget, 0u);
}

// Plane 1 withheld: every later map is held; the one that would pass the sweep's budget is refused (counted, the
// message naming both keys), and once plane 1 arrives the held maps fold and the refused plane is taken again.
TEST(DepthFitBudget, OutOfOrderMapsPastTheSweepBudgetAreRefused) {
  DepthFitCore core(config(3, 10));
  const Clock::time_point t0{};
  core.on_sweep_info(plan(1), t0);
  for (int p : {2, 3, 4}) core.on_measure(measure(1, p), t0);
  EXPECT_EQ(core.held_bytes(), 3 * kMap);
  const std::string m = error_of([&] { core.on_measure(measure(1, 5), t0); });
  EXPECT_NE(m.find("sweep 1 plane 5: refused, the sweep would hold"), std::string::npos) << m;
  EXPECT_NE(m.find("depth_fit.max_sweep_mb"), std::string::npos) << m;
  EXPECT_NE(m.find("depth_fit.max_held_mb"), std::string::npos) << m;
  EXPECT_EQ(core.counters().measures_over_budget, 1u);
  EXPECT_EQ(core.counters().errors, 1u);
  EXPECT_EQ(core.held_bytes(), 3 * kMap);  // the refused map is not kept
  EXPECT_TRUE(core.on_measure(measure(1, 1), t0).empty());
  EXPECT_EQ(core.held_bytes(), 0u);  // planes 1-4 folded
  const auto done = core.on_measure(measure(1, 5), t0);
  ASSERT_EQ(done.size(), 1u);
  EXPECT_TRUE(done[0].complete);
}

// The total budget spans sweeps and the measures waiting for a SweepInfo; a finished sweep gives its share back.
TEST(DepthFitBudget, TotalBudgetSpansSweepsAndPendingMeasures) {
  DepthFitCore core(config(3, 4));
  const Clock::time_point t0{};
  core.on_sweep_info(plan(1), t0);
  for (int p : {2, 3}) core.on_measure(measure(1, p), t0);
  core.on_measure(measure(2, 2), t0);  // no SweepInfo yet: pending, counted
  core.on_measure(measure(2, 3), t0);
  EXPECT_EQ(core.held_bytes(), 4 * kMap);
  EXPECT_THROW(core.on_measure(measure(2, 4), t0), InputError);
  EXPECT_THROW(core.on_measure(measure(1, 4), t0), InputError);
  EXPECT_EQ(core.counters().measures_over_budget, 2u);
  core.on_timer(t0 + 10s);  // both time out
  EXPECT_EQ(core.sweeps_in_flight(), 0u);
  EXPECT_EQ(core.held_bytes(), 0u);
}

// A model fit keeps every map whatever the order: its sweep needs the budget of all its planes.
TEST(DepthFitBudget, ModelHoldsEveryMap) {
  DepthFitCore core(config(4, 10, DepthMethod::model));
  const Clock::time_point t0{};
  core.on_sweep_info(plan(1), t0);
  for (int p = 1; p <= 4; ++p) core.on_measure(measure(1, p), t0);
  EXPECT_EQ(core.held_bytes(), 4 * kMap);
  EXPECT_THROW(core.on_measure(measure(1, 5), t0), InputError);
  EXPECT_EQ(core.counters().measures_over_budget, 1u);
}

TEST(DepthFitBudget, PlaneCountAboveThePlanIsRefused) {
  DepthFitConfig c = config(10, 10);
  c.max_planes = 4;
  DepthFitCore core(c);
  const std::string m = error_of([&] { core.on_sweep_info(plan(1), Clock::time_point{}); });
  EXPECT_NE(m.find("sweep 1 SweepInfo: plane_count 5 outside 1..4"), std::string::npos) << m;
  EXPECT_EQ(core.sweeps_in_flight(), 0u);
}

TEST(DepthFitBudget, DefaultsTakeTheLargestLegalSweep) {
  const DepthFitConfig c;
  EXPECT_EQ(c.max_sweep_bytes, 256u * 640 * 480 * sizeof(float));
  EXPECT_EQ(c.max_held_bytes, 2 * c.max_sweep_bytes);
  auto s = YamlSection::from_string("max_sweep_mb: 10\nmax_held_mb: 15\nmax_planes: 30\n", "d.yaml");
  const DepthFitConfig y = DepthFitConfig::from_yaml(s);
  EXPECT_EQ(y.max_sweep_bytes, 10u << 20);
  EXPECT_EQ(y.max_held_bytes, 15u << 20);
  EXPECT_EQ(y.max_planes, 30);
  auto bad = YamlSection::from_string("max_sweep_mb: 10\nmax_held_mb: 5\n", "d.yaml");
  EXPECT_NE(error_of([&] { DepthFitConfig::from_yaml(bad); }).find("max_held_mb: must be at least max_sweep_mb"),
            std::string::npos);
}

// The deployment: max_planes from the stepped plan; a sweep timeout that a lost worker's resend would outlast is a
// ConfigError naming both keys.
TEST(DepthFitDeployment, PlanCapsPlanesAndTimeoutMustCoverAResend) {
  auto ok = YamlSection::from_string(
      "depth_fit: {sweep_timeout_s: 2.0}\nsweep: {plan: uniform_diopters, near_m: 0.5, far_m: 5, count: 12}\n",
      "d.yaml");
  EXPECT_EQ(DepthFitConfig::from_deployment(ok).max_planes, 12);
  auto continuous = YamlSection::from_string(
      "depth_fit: {}\nacquisition: {mode: continuous}\nsweep: {plan: uniform_diopters, near_m: 0.5, far_m: 5, "
      "count: 12}\n",
      "d.yaml");
  EXPECT_EQ(DepthFitConfig::from_deployment(continuous).max_planes, 256);
  auto slow_workers = YamlSection::from_string(
      "depth_fit: {sweep_timeout_s: 2.0}\nacquisition: {worker_timeout_ms: 2000}\n", "d.yaml");
  const std::string m = error_of([&] { DepthFitConfig::from_deployment(slow_workers); });
  EXPECT_NE(m.find("d.yaml:1: depth_fit.sweep_timeout_s: 2 s is shorter than acquisition.worker_timeout_ms (2000 ms)"),
            std::string::npos)
      << m;
  EXPECT_NE(m.find("give at least 3 s"), std::string::npos) << m;
}
