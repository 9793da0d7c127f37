#include "acquisition/acquisition_core.hpp"

#include <gtest/gtest.h>

#include <algorithm>

#include "core_actions.hpp"

namespace focusdepth {
namespace {

using Clock = AcquisitionCore::Clock;
using Kind = AcquisitionAction::Kind;
using Actions = AcquisitionCore::Actions;
using std::chrono::milliseconds;

FocalSweepPlan three_planes() {
  FocalSweepPlan p;
  p.planes = {{1, 0.5, 19.2}, {2, 1.0, 18.2}, {3, 2.0, 17.7}};
  return p;
}

AcquisitionParams params(int sweeps = 1) {
  AcquisitionParams a;
  a.sweeps = sweeps;
  a.lens_timeout_ms = 100;
  a.lens_retries = 1;
  a.grab_retries = 1;
  a.min_workers = 1;
  a.worker_timeout_ms = 1000;
  a.worker_status_period_ms = 250;
  a.keep_sweeps = 2;
  a.first_sweep_id = 10;
  return a;
}

std::vector<Kind> kinds(const Actions& a) {
  std::vector<Kind> k;
  for (const auto& x : a) k.push_back(x.kind);
  return k;
}

using testing::find;

std::vector<const AcquisitionAction*> all(const Actions& a, Kind k) {
  std::vector<const AcquisitionAction*> v;
  for (const auto& x : a) {
    if (x.kind == k) v.push_back(&x);
  }
  return v;
}

LensReply settled(std::uint32_t sweep, std::uint32_t plane, double applied) {
  return {sweep, plane, true, true, applied, ""};
}

GrabResult frame(std::uint64_t id) { return {true, id, 0}; }

// Drives one plane through lens and camera, returns the actions of the grab.
Actions take_plane(AcquisitionCore& core, Clock::time_point t, std::uint64_t frame_id) {
  const FocalPlane& p = core.plan().planes[static_cast<std::size_t>(core.plane_index() - 1)];
  Actions a = core.on_lens_state(settled(core.sweep_id(), p.index, p.power_dpt), t);
  EXPECT_EQ(kinds(a), std::vector<Kind>{Kind::trigger_and_grab});
  return core.on_grab(frame(frame_id), t);
}

TEST(AcquisitionCore, WaitsForAWorkerThenRunsAWholeSweep) {
  AcquisitionCore core(params(), three_planes());
  const auto t = Clock::time_point{} + milliseconds(1000);
  EXPECT_TRUE(core.start(t).empty());
  EXPECT_EQ(core.phase(), AcquisitionCore::Phase::waiting_workers);

  Actions a = core.on_worker_status({5, 0, 0, 0}, t);
  EXPECT_EQ(kinds(a), (std::vector<Kind>{Kind::publish_sweep_info, Kind::send_lens_command}));
  EXPECT_EQ(a[0].sweep_id, 10u);
  EXPECT_EQ(a[1].plane_index, 1);
  EXPECT_DOUBLE_EQ(a[1].power_dpt, 19.2);

  a = take_plane(core, t, 100);
  ASSERT_EQ(kinds(a), (std::vector<Kind>{Kind::publish_frame, Kind::send_lens_command}));
  EXPECT_EQ(a[0].worker_id, 5u);
  EXPECT_EQ(a[0].plane_index, 1);
  EXPECT_FALSE(a[0].resend);
  EXPECT_EQ(a[1].plane_index, 2);

  // Plane 2: the lens takes 10 ms, the camera 5 ms.
  core.on_lens_state(settled(10, 2, 18.2), t + milliseconds(10));
  core.on_grab(frame(101), t + milliseconds(15));
  a = take_plane(core, t + milliseconds(30), 102);
  ASSERT_EQ(kinds(a), (std::vector<Kind>{Kind::publish_frame, Kind::sweep_finished, Kind::finished}));
  const SweepReport& r = a[1].report;
  EXPECT_EQ(r.sweep_id, 10u);
  EXPECT_EQ(r.planes, 3);
  EXPECT_EQ(r.frames, 3);
  EXPECT_FALSE(r.aborted);
  EXPECT_NEAR(r.duration_s, 0.030, 1e-9);
  EXPECT_NEAR(r.lens_s, 0.010 + 0.015, 1e-9);  // plane 3 was commanded at 15 ms and settled at 30 ms
  EXPECT_NEAR(r.camera_s, 0.005, 1e-9);
  EXPECT_TRUE(core.finished());
  EXPECT_EQ(core.counters().frames_published, 3u);
  EXPECT_EQ(core.counters().sweeps_completed, 1u);
}

TEST(AcquisitionCore, MinWorkersGatesOnlyTheFirstSweep) {
  AcquisitionParams p = params(2);
  p.min_workers = 2;
  AcquisitionCore core(p, three_planes());
  const auto t = Clock::time_point{};
  core.start(t);
  EXPECT_TRUE(core.on_worker_status({1, 0, 0, 0}, t).empty());  // one of two: still waiting
  EXPECT_EQ(core.phase(), AcquisitionCore::Phase::waiting_workers);
  EXPECT_NE(find(core.on_worker_status({2, 0, 0, 0}, t), Kind::publish_sweep_info), nullptr);
  take_plane(core, t, 1);
  core.on_worker_lost(2, t);
  take_plane(core, t, 2);
  Actions a = take_plane(core, t, 3);  // sweep 1 ends; sweep 2 starts with worker 1 alone
  ASSERT_NE(find(a, Kind::publish_sweep_info), nullptr);
  EXPECT_EQ(find(a, Kind::publish_sweep_info)->sweep_id, 11u);
  core.on_worker_lost(1, t);
  take_plane(core, t, 4);
  take_plane(core, t, 5);
  a = take_plane(core, t, 6);
  // No worker left: every kept frame waits — sweep 1's (worker 1 had them all by then) and sweep 2's.
  EXPECT_EQ(core.counters().frames_waiting, 6u);
  EXPECT_TRUE(core.finished());
}

TEST(AcquisitionCore, IgnoresLensStatesOfOtherPlanesAndWaitsForSettled) {
  AcquisitionCore core(params(), three_planes());
  const auto t = Clock::time_point{};
  core.on_worker_status({1, 0, 0, 0}, t);
  core.start(t);
  EXPECT_TRUE(core.on_lens_state(settled(10, 2, 18.2), t).empty());  // another plane
  EXPECT_TRUE(core.on_lens_state(settled(9, 1, 19.2), t).empty());   // another sweep
  EXPECT_EQ(core.counters().stale_lens_states, 2u);
  LensReply moving = settled(10, 1, 19.2);
  moving.settled = false;
  EXPECT_TRUE(core.on_lens_state(moving, t).empty());
  EXPECT_EQ(core.phase(), AcquisitionCore::Phase::waiting_lens);
  EXPECT_EQ(kinds(core.on_lens_state(settled(10, 1, 19.2), t)), std::vector<Kind>{Kind::trigger_and_grab});
}

TEST(AcquisitionCore, LensTimeoutResendsTheCommandThenAbortsTheSweep) {
  AcquisitionCore core(params(2), three_planes());
  const auto t0 = Clock::time_point{};
  core.on_worker_status({1, 0, 0, 0}, t0);
  core.start(t0);
  ASSERT_EQ(core.next_deadline(), t0 + milliseconds(100));
  EXPECT_TRUE(core.tick(t0 + milliseconds(99)).empty());

  Actions a = core.tick(t0 + milliseconds(100));
  ASSERT_EQ(kinds(a), (std::vector<Kind>{Kind::error, Kind::send_lens_command}));
  EXPECT_NE(a[0].message.find("sweep 10 plane 1: no settled LensState within 100 ms; commanding again"),
            std::string::npos)
      << a[0].message;
  EXPECT_EQ(a[1].plane_index, 1);

  core.on_worker_status({1, 0, 0, 0}, t0 + milliseconds(150));  // keep the worker alive
  a = core.tick(t0 + milliseconds(200));
  const AcquisitionAction* finished = find(a, Kind::sweep_finished);
  ASSERT_NE(finished, nullptr);
  EXPECT_TRUE(finished->report.aborted);
  EXPECT_EQ(finished->report.frames, 0);
  EXPECT_NE(finished->report.reason.find("after 2 command(s)"), std::string::npos) << finished->report.reason;
  // The next sweep starts (sweep_interval 0) with a new id.
  const AcquisitionAction* info = find(a, Kind::publish_sweep_info);
  ASSERT_NE(info, nullptr);
  EXPECT_EQ(info->sweep_id, 11u);
  EXPECT_EQ(core.counters().lens_timeouts, 2u);
  EXPECT_EQ(core.counters().sweeps_aborted, 1u);
}

TEST(AcquisitionCore, LensErrorOrWrongPowerAbortsAtOnce) {
  {
    AcquisitionCore core(params(), three_planes());
    const auto t = Clock::time_point{};
    core.on_worker_status({1, 0, 0, 0}, t);
    core.start(t);
    LensReply bad{10, 1, false, false, 0, "focal power outside the device's limits"};
    Actions a = core.on_lens_state(bad, t);
    ASSERT_NE(find(a, Kind::error), nullptr);
    EXPECT_NE(find(a, Kind::error)->message.find("lens error: focal power outside"), std::string::npos);
    ASSERT_NE(find(a, Kind::sweep_finished), nullptr);
    EXPECT_TRUE(find(a, Kind::sweep_finished)->report.aborted);
    EXPECT_EQ(core.counters().lens_errors, 1u);
  }
  {
    AcquisitionCore core(params(), three_planes());
    const auto t = Clock::time_point{};
    core.on_worker_status({1, 0, 0, 0}, t);
    core.start(t);
    Actions a = core.on_lens_state(settled(10, 1, 18.0), t);  // 1.2 dpt off target
    ASSERT_NE(find(a, Kind::sweep_finished), nullptr);
    EXPECT_NE(find(a, Kind::error)->message.find("lens applied 18 dpt for a target of 19.2 dpt"), std::string::npos)
        << find(a, Kind::error)->message;
  }
}

TEST(AcquisitionCore, MissingFrameIsRetriggeredThenAbortsTheSweep) {
  AcquisitionCore core(params(), three_planes());
  const auto t = Clock::time_point{};
  core.on_worker_status({1, 0, 0, 0}, t);
  core.start(t);
  core.on_lens_state(settled(10, 1, 19.2), t);
  Actions a = core.on_grab({false, 0, 0}, t);
  EXPECT_EQ(kinds(a), (std::vector<Kind>{Kind::error, Kind::trigger_and_grab}));
  a = core.on_grab({false, 0, 0}, t);
  ASSERT_NE(find(a, Kind::sweep_finished), nullptr);
  EXPECT_TRUE(find(a, Kind::sweep_finished)->report.aborted);
  EXPECT_NE(find(a, Kind::sweep_finished)->report.reason.find("no frame after 2 triggers"), std::string::npos);
  EXPECT_EQ(core.counters().grab_timeouts, 2u);
}

TEST(AcquisitionCore, CameraFrameIdGapsAreReported) {
  AcquisitionCore core(params(), three_planes());
  const auto t = Clock::time_point{};
  core.on_worker_status({1, 0, 0, 0}, t);
  core.start(t);
  core.on_lens_state(settled(10, 1, 19.2), t);
  Actions a = core.on_grab({true, 57, 2}, t);
  ASSERT_NE(find(a, Kind::error), nullptr);
  EXPECT_NE(find(a, Kind::error)->message.find("skipped 2 frame(s) before frame 57"), std::string::npos);
  EXPECT_NE(find(a, Kind::publish_frame), nullptr);  // the frame itself is good
  EXPECT_EQ(core.counters().camera_dropped, 2u);
}

TEST(AcquisitionCore, FramesSpreadOverWorkersByLoad) {
  AcquisitionCore core(params(), three_planes());
  const auto t = Clock::time_point{};
  core.on_worker_status({1, 0, 0, 0}, t);
  core.on_worker_status({2, 0, 0, 0}, t);
  core.start(t);
  std::vector<std::uint32_t> to;
  for (int i = 0; i < 3; ++i) to.push_back(find(take_plane(core, t, 100 + i), Kind::publish_frame)->worker_id);
  // No reports in between: each frame raises its worker's load, so they alternate.
  EXPECT_EQ(to, (std::vector<std::uint32_t>{1, 2, 1}));
}

TEST(AcquisitionCore, FramesOfAVanishedWorkerAreResentToAnother) {
  AcquisitionCore core(params(), three_planes());
  const auto t0 = Clock::time_point{};
  core.on_worker_status({1, 0, 0, 0}, t0);
  core.on_worker_status({2, 5, 0, 0}, t0);  // busy: frames go to 1 first
  core.start(t0);
  take_plane(core, t0, 100);   // → 1
  take_plane(core, t0, 101);   // → 1 (load 1 < 5)
  ASSERT_EQ(core.frame_worker(10, 1), 1u);
  ASSERT_EQ(core.frame_worker(10, 2), 1u);

  Actions a = core.on_worker_lost(1, t0 + milliseconds(10));
  ASSERT_NE(find(a, Kind::error), nullptr);
  EXPECT_NE(find(a, Kind::error)->message.find("focus worker 1 lost its liveliness; 2 frame(s)"), std::string::npos);
  auto resent = all(a, Kind::publish_frame);
  ASSERT_EQ(resent.size(), 2u);
  for (const auto* r : resent) {
    EXPECT_EQ(r->worker_id, 2u);
    EXPECT_TRUE(r->resend);
    EXPECT_EQ(r->sweep_id, 10u);
  }
  EXPECT_EQ(resent[0]->plane_index, 1);
  EXPECT_EQ(resent[1]->plane_index, 2);
  EXPECT_EQ(core.frame_worker(10, 1), 2u);
  EXPECT_EQ(core.counters().frames_resent, 2u);
  EXPECT_EQ(core.counters().workers_lost, 1u);
  // The sweep goes on with worker 2.
  EXPECT_EQ(find(take_plane(core, t0 + milliseconds(10), 102), Kind::publish_frame)->worker_id, 2u);
}

// A frame DDS did not take is not with its worker: it waits and the tick kResendDelay later sends it again, so it is
// neither lost nor counted as delivered. A refusal of an unknown frame changes nothing.
TEST(AcquisitionCore, AFrameDdsRefusedIsSentAgain) {
  AcquisitionCore core(params(), three_planes());
  const auto t0 = Clock::time_point{};
  core.on_worker_status({1, 0, 0, 0}, t0);
  core.on_worker_status({2, 0, 0, 0}, t0);
  core.start(t0);
  ASSERT_EQ(find(take_plane(core, t0, 100), Kind::publish_frame)->worker_id, 1u);
  EXPECT_TRUE(core.on_frame_refused(10, 1, t0).empty());
  EXPECT_EQ(core.frame_worker(10, 1), std::nullopt);
  EXPECT_EQ(core.counters().frames_refused, 1u);
  EXPECT_EQ(core.counters().frames_waiting, 1u);
  ASSERT_TRUE(core.next_deadline().has_value());
  EXPECT_LE(*core.next_deadline(), t0 + AcquisitionCore::kResendDelay);
  EXPECT_TRUE(all(core.tick(t0 + milliseconds(1)), Kind::publish_frame).empty());  // not at once
  const Actions a = core.tick(t0 + AcquisitionCore::kResendDelay);
  const auto resent = all(a, Kind::publish_frame);
  ASSERT_EQ(resent.size(), 1u);
  EXPECT_EQ(resent[0]->plane_index, 1);
  EXPECT_TRUE(resent[0]->resend);
  EXPECT_EQ(resent[0]->worker_id, 2u);  // worker 1 still counts the refused frame as sent: 2 has less load
  EXPECT_EQ(core.frame_worker(10, 1), 2u);
  EXPECT_EQ(core.counters().frames_waiting, 0u);
  EXPECT_EQ(core.counters().frames_resent, 1u);
  EXPECT_TRUE(core.on_frame_refused(10, 3, t0).empty());   // never grabbed
  EXPECT_TRUE(core.on_frame_refused(99, 1, t0).empty());   // not a sweep of this run
  EXPECT_EQ(core.counters().frames_refused, 1u);
}

TEST(AcquisitionCore, SilentWorkerIsDroppedByTheClockAndItsFramesWaitForANewOne) {
  AcquisitionCore core(params(), three_planes());
  const auto t0 = Clock::time_point{};
  core.on_worker_status({1, 0, 0, 0}, t0);
  core.start(t0);
  take_plane(core, t0, 100);
  ASSERT_EQ(core.next_deadline(), t0 + milliseconds(100));  // the lens timeout comes first
  // Worker 1 stops reporting; the lens answers the second plane after its timeout window is refreshed.
  core.on_lens_state(settled(10, 2, 18.2), t0 + milliseconds(50));
  Actions a = core.on_grab(frame(101), t0 + milliseconds(50));
  EXPECT_EQ(find(a, Kind::publish_frame)->worker_id, 1u);
  a = core.tick(t0 + milliseconds(1001));
  ASSERT_NE(find(a, Kind::error), nullptr);
  EXPECT_NE(find(a, Kind::error)->message.find("focus worker 1 silent for over 1000 ms; 2 frame(s)"),
            std::string::npos);
  EXPECT_EQ(core.counters().frames_waiting, 2u);  // nobody to send them to
  EXPECT_FALSE(core.frame_worker(10, 1));
  // A new worker appears: both waiting frames go to it.
  a = core.on_worker_status({3, 0, 0, 0}, t0 + milliseconds(1100));
  auto resent = all(a, Kind::publish_frame);
  ASSERT_EQ(resent.size(), 2u);
  EXPECT_EQ(resent[0]->worker_id, 3u);
  EXPECT_EQ(core.counters().frames_waiting, 0u);
}

TEST(AcquisitionCore, LivelinessLossDropsOnlyTheSilentWorkers) {
  AcquisitionCore core(params(), three_planes());
  const auto t0 = Clock::time_point{};
  core.on_worker_status({1, 0, 0, 0}, t0);
  core.on_worker_status({2, 0, 0, 0}, t0 + milliseconds(400));
  core.start(t0 + milliseconds(400));
  Actions a = core.on_worker_liveliness_lost(t0 + milliseconds(550));  // 1 silent 550 ms > 2 × 250; 2 for 150
  ASSERT_NE(find(a, Kind::error), nullptr);
  EXPECT_NE(find(a, Kind::error)->message.find("focus worker 1 lost its liveliness"), std::string::npos);
  EXPECT_FALSE(core.workers().has(1));
  EXPECT_TRUE(core.workers().has(2));
  EXPECT_EQ(core.counters().workers_lost, 1u);
}

TEST(AcquisitionCore, OnlyTheLastSweepsAreKeptForResending) {
  AcquisitionParams p = params(3);
  p.keep_sweeps = 1;
  AcquisitionCore core(p, three_planes());
  const auto t = Clock::time_point{};
  core.on_worker_status({1, 0, 0, 0}, t);
  core.start(t);
  take_plane(core, t, 1);
  take_plane(core, t, 2);
  Actions a = take_plane(core, t, 3);  // sweep 10 ends, 11 begins: 10 is forgotten
  const AcquisitionAction* forget = find(a, Kind::forget_sweep);
  ASSERT_NE(forget, nullptr);
  EXPECT_EQ(forget->sweep_id, 10u);
  EXPECT_FALSE(core.frame_worker(10, 1));
  EXPECT_EQ(core.sweep_id(), 11u);
}

TEST(AcquisitionCore, SweepIntervalPacesTheSweeps) {
  AcquisitionParams p = params(2);
  p.sweep_interval_ms = 500;
  AcquisitionCore core(p, three_planes());
  const auto t0 = Clock::time_point{};
  core.on_worker_status({1, 0, 0, 0}, t0);
  core.start(t0);
  take_plane(core, t0, 1);
  take_plane(core, t0, 2);
  Actions a = take_plane(core, t0 + milliseconds(100), 3);
  EXPECT_EQ(find(a, Kind::publish_sweep_info), nullptr);
  EXPECT_EQ(core.phase(), AcquisitionCore::Phase::between_sweeps);
  EXPECT_EQ(core.next_deadline(), t0 + milliseconds(500));
  core.on_worker_status({1, 0, 0, 0}, t0 + milliseconds(300));
  EXPECT_EQ(find(core.tick(t0 + milliseconds(499)), Kind::publish_sweep_info), nullptr);
  a = core.tick(t0 + milliseconds(500));
  ASSERT_NE(find(a, Kind::publish_sweep_info), nullptr);
  EXPECT_EQ(find(a, Kind::publish_sweep_info)->sweep_id, 11u);
}

TEST(AcquisitionCore, AFinishedRunDrainsAndStillResendsALostWorkersFrames) {
  AcquisitionParams p = params(1);
  AcquisitionCore core(p, three_planes());
  const auto t0 = Clock::time_point{};
  core.on_worker_status({1, 0, 0, 0}, t0);
  core.on_worker_status({2, 0, 0, 0}, t0);
  core.start(t0);
  for (int i = 0; i < 3; ++i) take_plane(core, t0, 1 + i);
  ASSERT_TRUE(core.finished());
  EXPECT_FALSE(core.drained());  // frames sent since the workers' last reports
  core.on_worker_status({2, 0, 0, 0}, t0 + milliseconds(100));  // 2 caught up; 1 went silent holding frames
  EXPECT_FALSE(core.drained());
  Actions a = core.tick(t0 + milliseconds(1001));
  auto resent = all(a, Kind::publish_frame);
  ASSERT_EQ(resent.size(), 2u);  // planes 1 and 3 went to worker 1
  EXPECT_EQ(resent[0]->worker_id, 2u);
  EXPECT_FALSE(core.drained());
  core.on_worker_status({2, 0, 0, 0}, t0 + milliseconds(1100));
  EXPECT_TRUE(core.drained());
}

TEST(AcquisitionCore, StopAbortsTheSweepInProgressAndStartsNoOther) {
  AcquisitionCore core(params(0), three_planes());
  const auto t = Clock::time_point{};
  core.on_worker_status({1, 0, 0, 0}, t);
  core.start(t);
  take_plane(core, t, 1);
  Actions a = core.stop(t);
  EXPECT_EQ(kinds(a), (std::vector<Kind>{Kind::sweep_finished, Kind::finished}));
  EXPECT_TRUE(a[0].report.aborted);
  EXPECT_EQ(a[0].report.frames, 1);
  EXPECT_TRUE(core.finished());
  EXPECT_TRUE(core.tick(t + milliseconds(5000)).empty());
  EXPECT_THROW(AcquisitionCore(params(), FocalSweepPlan{}), std::invalid_argument);
}

TEST(AcquisitionParams, YamlKeysAndErrors) {
  YamlSection ok = YamlSection::from_string("sweeps: 5\nlens_timeout_ms: 50\nmin_workers: 2\n", "dep.yaml");
  const AcquisitionParams p = AcquisitionParams::from_yaml(ok);
  EXPECT_EQ(p.sweeps, 5);
  EXPECT_EQ(p.lens_timeout_ms, 50);
  EXPECT_EQ(p.min_workers, 2);
  YamlSection unknown = YamlSection::from_string("sweep: 5\n", "dep.yaml");
  EXPECT_THROW(AcquisitionParams::from_yaml(unknown), ConfigError);
  YamlSection range = YamlSection::from_string("lens_timeout_ms: 0\n", "dep.yaml");
  EXPECT_THROW(AcquisitionParams::from_yaml(range), ConfigError);
  YamlSection relation = YamlSection::from_string("worker_timeout_ms: 400\nworker_status_period_ms: 250\n", "dep.yaml");
  try {
    AcquisitionParams::from_yaml(relation);
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("worker_status_period_ms"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace focusdepth
