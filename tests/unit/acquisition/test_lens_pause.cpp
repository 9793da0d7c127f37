// AcquisitionCore::on_lens_health: a lens lost under lens_control aborts the sweep in progress and starts no other
// (however long it is away: sweeps are not used up), and sweeps resume by themselves when the lens is back.
#include <gtest/gtest.h>

#include <algorithm>

#include "acquisition/acquisition_core.hpp"
#include "core_actions.hpp"

namespace focusdepth {
namespace {

using Clock = AcquisitionCore::Clock;
using Kind = AcquisitionAction::Kind;
using std::chrono::milliseconds;

using testing::has;

TEST(AcquisitionLensPause, LostLensPausesSweepsAndTheyResumeWhenItIsBack) {
  AcquisitionParams p;
  p.sweeps = 3;
  p.lens_timeout_ms = 100;
  p.lens_retries = 1;
  p.min_workers = 1;
  p.first_sweep_id = 1;
  FocalSweepPlan plan;
  plan.planes = {{1, 0.5, 19.2}, {2, 1.0, 18.2}, {3, 2.0, 17.7}};
  AcquisitionCore core(p, plan);
  auto t = Clock::time_point{} + milliseconds(1000);
  core.start(t);
  ASSERT_TRUE(has(core.on_worker_status({5, 0, 0, 0}, t), Kind::send_lens_command));
  ASSERT_EQ(core.phase(), AcquisitionCore::Phase::waiting_lens);

  AcquisitionCore::Actions a = core.on_lens_health(false, "link lost", t);
  ASSERT_TRUE(has(a, Kind::sweep_finished));
  const auto* report = &*std::find_if(a.begin(), a.end(), [](const auto& x) { return x.kind == Kind::sweep_finished; });
  EXPECT_TRUE(report->report.aborted);
  EXPECT_NE(report->report.reason.find("sweep 1 plane 1: lens lost"), std::string::npos) << report->report.reason;
  EXPECT_FALSE(has(a, Kind::send_lens_command));
  EXPECT_EQ(core.phase(), AcquisitionCore::Phase::paused_for_lens);
  EXPECT_EQ(core.counters().lens_pauses, 1u);
  EXPECT_TRUE(core.on_lens_health(false, "link lost", t).empty());  // a repeat changes nothing

  for (int i = 0; i < 50; ++i) {  // away for 5 s: the clock starts nothing
    t += milliseconds(100);
    EXPECT_FALSE(has(core.on_worker_status({5, 0, 0, 0}, t), Kind::send_lens_command));  // the worker stays
    EXPECT_FALSE(has(core.tick(t), Kind::send_lens_command));
  }
  EXPECT_EQ(core.counters().sweeps_started, 1u);
  EXPECT_FALSE(core.next_deadline().has_value() && *core.next_deadline() < t);

  a = core.on_lens_health(true, "", t);
  EXPECT_TRUE(has(a, Kind::publish_sweep_info));
  EXPECT_TRUE(has(a, Kind::send_lens_command));
  EXPECT_EQ(core.sweep_id(), 2u);
  EXPECT_EQ(core.phase(), AcquisitionCore::Phase::waiting_lens);
}

TEST(AcquisitionLensPause, LossBetweenSweepsDelaysTheNextOne) {
  AcquisitionParams p;
  p.sweeps = 0;  // run until stopped
  p.min_workers = 1;
  FocalSweepPlan plan;
  plan.planes = {{1, 0.5, 19.2}, {2, 1.0, 18.2}, {3, 2.0, 17.7}};
  AcquisitionCore core(p, plan);
  auto t = Clock::time_point{} + milliseconds(1000);
  core.on_lens_health(false, "no device", t);  // lens_control came up without its lens
  core.start(t);
  EXPECT_FALSE(has(core.on_worker_status({5, 0, 0, 0}, t), Kind::send_lens_command));
  EXPECT_EQ(core.phase(), AcquisitionCore::Phase::paused_for_lens);
  EXPECT_EQ(core.counters().sweeps_started, 0u);
  EXPECT_TRUE(has(core.on_lens_health(true, "", t + milliseconds(10)), Kind::send_lens_command));
}

}  // namespace
}  // namespace focusdepth
