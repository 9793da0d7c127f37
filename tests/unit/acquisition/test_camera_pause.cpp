// AcquisitionCore::on_camera_health: a camera that vanishes mid-sweep aborts that sweep (reported aborted, never
// complete) and starts no other until the node has reopened it; then sweeps resume. With the lens lost too, sweeps
// wait for both.
#include <gtest/gtest.h>

#include <algorithm>

#include "acquisition/acquisition_core.hpp"
#include "core_actions.hpp"

namespace focusdepth {
namespace {

using Clock = AcquisitionCore::Clock;
using Kind = AcquisitionAction::Kind;
using std::chrono::milliseconds;

using testing::find;
using testing::has;

AcquisitionParams params() {
  AcquisitionParams p;
  p.sweeps = 3;
  p.lens_timeout_ms = 100;
  p.min_workers = 1;
  p.first_sweep_id = 1;
  return p;
}

FocalSweepPlan three_planes() {
  FocalSweepPlan plan;
  plan.planes = {{1, 0.5, 19.2}, {2, 1.0, 18.2}, {3, 2.0, 17.7}};
  return plan;
}

// Runs the core to the trigger of plane 2 of sweep 1 (plane 1 grabbed and delivered).
void to_second_plane(AcquisitionCore& core, Clock::time_point t) {
  core.start(t);
  core.on_worker_status({5, 0, 0, 0}, t);
  ASSERT_EQ(core.phase(), AcquisitionCore::Phase::waiting_lens);
  core.on_lens_state({1, 1, true, true, 19.2, ""}, t);
  ASSERT_EQ(core.phase(), AcquisitionCore::Phase::grabbing);
  core.on_grab({true, 100, 0}, t);
  core.on_lens_state({1, 2, true, true, 18.2, ""}, t);
  ASSERT_EQ(core.phase(), AcquisitionCore::Phase::grabbing);
}

TEST(AcquisitionCameraPause, VanishedCameraAbortsTheSweepAndSweepsResumeWhenReopened) {
  AcquisitionCore core(params(), three_planes());
  auto t = Clock::time_point{} + milliseconds(1000);
  to_second_plane(core, t);

  AcquisitionCore::Actions a = core.on_camera_health(false, "control lost", t);
  const AcquisitionAction* report = find(a, Kind::sweep_finished);
  ASSERT_NE(report, nullptr);
  EXPECT_TRUE(report->report.aborted);
  EXPECT_EQ(report->report.frames, 1);
  EXPECT_NE(report->report.reason.find("sweep 1 plane 2: camera lost"), std::string::npos) << report->report.reason;
  ASSERT_NE(find(a, Kind::error), nullptr);
  EXPECT_NE(find(a, Kind::error)->message.find("control lost"), std::string::npos);
  EXPECT_FALSE(has(a, Kind::send_lens_command));
  EXPECT_EQ(core.phase(), AcquisitionCore::Phase::paused_for_camera);
  EXPECT_EQ(core.counters().camera_pauses, 1u);
  EXPECT_EQ(core.counters().sweeps_completed, 0u);
  EXPECT_EQ(core.counters().sweeps_aborted, 1u);
  EXPECT_TRUE(core.on_camera_health(false, "control lost", t).empty());  // a repeat changes nothing
  // A grab result arriving now (the node's last try) is not taken for the aborted sweep's.
  EXPECT_TRUE(core.on_grab({true, 101, 0}, t).empty());

  for (int i = 0; i < 50; ++i) {  // away for 5 s: nothing starts
    t += milliseconds(100);
    EXPECT_FALSE(has(core.on_worker_status({5, 0, 0, 0}, t), Kind::send_lens_command));
    EXPECT_FALSE(has(core.tick(t), Kind::send_lens_command));
  }
  EXPECT_EQ(core.counters().sweeps_started, 1u);

  a = core.on_camera_health(true, "", t);
  EXPECT_TRUE(has(a, Kind::publish_sweep_info));
  EXPECT_TRUE(has(a, Kind::send_lens_command));
  EXPECT_EQ(core.sweep_id(), 2u);
  EXPECT_EQ(core.phase(), AcquisitionCore::Phase::waiting_lens);
}

TEST(AcquisitionCameraPause, WithTheLensAlsoLostSweepsWaitForBoth) {
  AcquisitionCore core(params(), three_planes());
  auto t = Clock::time_point{} + milliseconds(1000);
  to_second_plane(core, t);
  core.on_camera_health(false, "3 grabs in a row without a frame", t);
  core.on_lens_health(false, "link lost", t);
  EXPECT_EQ(core.phase(), AcquisitionCore::Phase::paused_for_lens);
  EXPECT_FALSE(has(core.on_camera_health(true, "", t), Kind::send_lens_command));  // the lens is still away
  EXPECT_TRUE(has(core.on_lens_health(true, "", t), Kind::send_lens_command));

  AcquisitionCore other(params(), three_planes());
  to_second_plane(other, t);
  other.on_lens_health(false, "link lost", t);
  other.on_camera_health(false, "control lost", t);
  EXPECT_FALSE(has(other.on_lens_health(true, "", t), Kind::send_lens_command));  // the camera is still away
  EXPECT_EQ(other.phase(), AcquisitionCore::Phase::paused_for_camera);
  EXPECT_TRUE(has(other.on_camera_health(true, "", t), Kind::send_lens_command));
  EXPECT_EQ(other.counters().sweeps_aborted, 1u);  // one sweep aborted, by the first loss only
}

}  // namespace
}  // namespace focusdepth
