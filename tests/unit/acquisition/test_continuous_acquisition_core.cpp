// ContinuousAcquisitionCore: continuous mode with plain data. The start waits for the workers, then for the
// triangle's confirmation, before the camera runs; a rising ramp's frames become one SweepInfo and its frames near
// to far, each addressed to a worker; a lens lost mid-ramp aborts the ramp (reported, never a sweep); a frame with
// no worker to take it is counted; frames while paused are counted unused.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "acquisition/continuous_acquisition_core.hpp"
#include "core_actions.hpp"

namespace focusdepth {
namespace {

using Clock = ContinuousAcquisitionCore::Clock;
using Kind = ContinuousAcquisitionAction::Kind;
using Phase = ContinuousAcquisitionCore::Phase;
using Actions = ContinuousAcquisitionCore::Actions;
using std::chrono::milliseconds;

using testing::find;
using testing::has;

// 18 .. 20 dpt (the default optics focus 18 dpt at about 1.2 m), a 1 s triangle from 5 s (rising 5.0 .. 5.5 s,
// falling 5.5 .. 6.0 s); 1 ms exposure; ramps of 3+.
ContinuousSetup setup(int min_workers = 1) {
  ContinuousSetup s;
  s.params.mode = AcquisitionMode::continuous;
  s.params.period_s = 1.0;
  s.params.lens_timeout_ms = 100;
  s.params.lens_retries = 1;
  s.params.min_ramp_frames = 3;
  s.params.min_workers = min_workers;
  s.params.first_sweep_id = 41;
  s.low_dpt = 18.0;
  s.high_dpt = 20.0;
  s.exposure_s = 0.001;
  s.frame_rate_hz = 10;
  return s;
}

TriangleState running(std::uint32_t request) { return {request, true, true, "", 5'000'000'000, 18.0, 20.0, 1.0}; }

FrameStamps at(double t_s) { return {static_cast<std::uint64_t>(std::llround(t_s * 1e9)), 0}; }

std::vector<const ContinuousAcquisitionAction*> all(const Actions& a, Kind k) {
  std::vector<const ContinuousAcquisitionAction*> out;
  for (const auto& x : a)
    if (x.kind == k) out.push_back(&x);
  return out;
}

// Two workers, the triangle confirmed, the camera running.
struct Running {
  ContinuousAcquisitionCore core;
  Clock::time_point t = Clock::time_point{} + milliseconds(1000);
  Actions last;
  explicit Running(ContinuousSetup s = setup(), int workers = 2) : core(std::move(s)) {
    core.start(t);
    for (int w = 0; w < workers; ++w) core.on_worker_report({static_cast<std::uint32_t>(3 + w), 0, 0, 0}, t);
    const Actions a = core.tick(t);
    const auto* request = find(a, Kind::request_triangle);
    EXPECT_NE(request, nullptr);
    if (request) {
      EXPECT_TRUE(has(core.on_lens_state(running(request->request), t), Kind::log));
    }
    EXPECT_TRUE(has(core.tick(t), Kind::start_camera));
    EXPECT_EQ(core.phase(), Phase::running);
  }
  // Frames at these exposure starts (s): every action they brought.
  Actions frames(std::initializer_list<double> starts) {
    Actions out;
    for (double s : starts) {
      t += milliseconds(100);
      last = core.on_frame(at(s), t);
      out.insert(out.end(), last.begin(), last.end());
    }
    return out;
  }
};

TEST(ContinuousAcquisitionCore, TheStartWaitsForWorkersThenForTheTriangleConfirmation) {
  ContinuousAcquisitionCore core(setup(2));
  auto t = Clock::time_point{} + milliseconds(1000);
  auto a = core.start(t);
  ASSERT_NE(find(a, Kind::log), nullptr);
  EXPECT_EQ(find(a, Kind::log)->message, "waiting for 2 focus worker(s)");
  EXPECT_EQ(core.phase(), Phase::waiting_workers);
  core.on_worker_report({1, 0, 0, 0}, t);
  a = core.tick(t);
  EXPECT_FALSE(has(a, Kind::request_triangle)) << "asked for the triangle with one worker of two";
  core.on_worker_report({2, 0, 0, 0}, t);
  a = core.tick(t);
  ASSERT_NE(find(a, Kind::request_triangle), nullptr);
  const std::uint32_t request = find(a, Kind::request_triangle)->request;
  EXPECT_EQ(request, 1u);
  EXPECT_FALSE(has(a, Kind::start_camera));
  EXPECT_EQ(core.phase(), Phase::waiting_triangle);
  // Not confirmed yet: a frame now would be no sweep's, and an answer to another request confirms nothing.
  t += milliseconds(50);
  EXPECT_FALSE(has(core.tick(t), Kind::start_camera));
  core.on_lens_state(running(request + 7), t);
  EXPECT_FALSE(has(core.tick(t), Kind::start_camera));
  a = core.on_lens_state(running(request), t);
  ASSERT_NE(find(a, Kind::log), nullptr);
  EXPECT_NE(find(a, Kind::log)->message.find("continuous sweep, triangle 18..20 dpt every 1000 ms (origin 5.000 s)"),
            std::string::npos)
      << find(a, Kind::log)->message;
  a = core.tick(t);
  EXPECT_TRUE(has(a, Kind::start_camera));
  EXPECT_EQ(core.phase(), Phase::running);
  EXPECT_FALSE(has(core.tick(t), Kind::start_camera));  // once
}

TEST(ContinuousAcquisitionCore, TheTriangleRefusedAtTheStartFailsTheRun) {
  ContinuousAcquisitionCore core(setup());
  auto t = Clock::time_point{} + milliseconds(1000);
  core.start(t);
  core.on_worker_report({1, 0, 0, 0}, t);
  core.tick(t);
  const auto a = core.on_lens_state({1, false, false, "no signal generator", 0, 0, 0, 0}, t);
  ASSERT_NE(find(a, Kind::fail), nullptr);
  EXPECT_NE(find(a, Kind::fail)->message.find("triangle refused: no signal generator"), std::string::npos);
  EXPECT_FALSE(has(core.tick(t), Kind::start_camera));
  EXPECT_TRUE(core.finished());
  EXPECT_EQ(core.exit_status(), 1);
}

TEST(ContinuousAcquisitionCore, ARampBecomesOneSweepNearToFarAddressedToWorkers) {
  Running r;
  // 5.05: the half-cycle the camera started in (never a sweep); 5.6 .. 5.9 falling; 6.05 .. 6.45 the rising ramp
  // (half 2); 7.05 (half 4) closes it.
  auto a = r.frames({5.05, 5.6, 5.9, 6.05, 6.15, 6.25, 6.35, 6.45});
  EXPECT_FALSE(has(a, Kind::publish_sweep));
  EXPECT_EQ(all(a, Kind::keep_frame).size(), 5u);  // only the rising ramp's frames are kept
  a = r.frames({7.05});
  const auto sweeps = all(a, Kind::publish_sweep);
  ASSERT_EQ(sweeps.size(), 1u);
  const ContinuousSweep& sweep = sweeps[0]->sweep;
  EXPECT_EQ(sweep.sweep_id, 41u);
  ASSERT_EQ(sweep.power_dpt.size(), 5u);
  ASSERT_EQ(sweep.distance_m.size(), 5u);
  ASSERT_EQ(sweep.frames.size(), 5u);
  // Near to far: the rising ramp reversed, so descending power, ascending distance; plane i is frame 6.45 - i·0.1.
  const TriangleSweep wave(18.0, 20.0, 1.0, 5.0);
  const TwoLensOptics optics;
  for (std::size_t i = 0; i < 5; ++i) {
    EXPECT_NEAR(sweep.power_dpt[i], wave.frame_power(6.45 - 0.1 * static_cast<double>(i), 0.001, 0.0), 1e-9) << i;
    EXPECT_NEAR(sweep.distance_m[i], optics.plane_for_focal_power_m(sweep.power_dpt[i]), 1e-9) << i;
    if (i > 0) {
      EXPECT_GT(sweep.distance_m[i], sweep.distance_m[i - 1]) << i;
    }
    EXPECT_EQ(sweep.frames[i].plane_index, i + 1);
  }
  // Frame keys in arrival order: the last of the ramp is plane 1.
  EXPECT_GT(sweep.frames[0].key, sweep.frames[4].key);
  // Spread over both workers, least loaded first (equal loads take turns).
  const auto to = [&](std::uint32_t w) {
    return std::count_if(sweep.frames.begin(), sweep.frames.end(),
                         [w](const AddressedFrame& f) { return f.worker_id == w; });
  };
  EXPECT_EQ(to(3) + to(4), 5);
  EXPECT_GE(to(3), 2);
  EXPECT_GE(to(4), 2);
  // The frames it took are dropped once the sweep is out; the new ramp's first frame is kept.
  ASSERT_NE(find(a, Kind::forget_frames), nullptr);
  EXPECT_EQ(find(a, Kind::forget_frames)->key, find(a, Kind::keep_frame)->key);
  EXPECT_EQ(r.core.counters().sweeps, 0u);  // not yet: the node has not said it published it
  a = r.core.on_sweep_published(41, {2}, r.t + milliseconds(500));
  ASSERT_NE(find(a, Kind::report), nullptr);
  EXPECT_EQ(find(a, Kind::report)->message.rfind("sweep 41: 4/5 frames (rising ramp 2, ", 0), 0u)
      << find(a, Kind::report)->message;
  EXPECT_EQ(r.core.counters().sweeps, 1u);
  EXPECT_EQ(r.core.counters().frames_published, 4u);
}

TEST(ContinuousAcquisitionCore, TheLastSweepAskedForIsDone) {
  ContinuousSetup s = setup();
  s.params.sweeps = 1;
  Running r(s, 1);
  const auto a = r.frames({5.05, 6.05, 6.15, 6.25, 7.05});
  ASSERT_NE(find(a, Kind::publish_sweep), nullptr);
  EXPECT_FALSE(r.core.finished());
  EXPECT_TRUE(has(r.core.on_sweep_published(find(a, Kind::publish_sweep)->sweep.sweep_id, {}, r.t), Kind::done));
  EXPECT_TRUE(r.core.finished());
  EXPECT_EQ(r.core.exit_status(), 0);
}

TEST(ContinuousAcquisitionCore, ALensLostMidRampAbortsItNeverASweep) {
  Running r;
  r.frames({5.05, 6.05, 6.15, 6.25});
  auto a = r.core.on_lens_health(false, "link lost", r.t);
  ASSERT_NE(find(a, Kind::report), nullptr);
  EXPECT_EQ(find(a, Kind::report)->message,
            "ramp 2 (rising): 3 frames collected, ABORTED: lens lost: lens_control lost the lens: link lost");
  ASSERT_NE(find(a, Kind::forget_frames), nullptr);
  EXPECT_EQ(find(a, Kind::forget_frames)->key, UINT64_MAX);  // every kept frame dropped
  ASSERT_NE(find(a, Kind::log), nullptr);
  EXPECT_NE(find(a, Kind::log)->message.find("sweeps paused"), std::string::npos);
  EXPECT_FALSE(has(a, Kind::publish_sweep));
  // Frames go on coming (the camera runs free): none of them makes a sweep, each is counted unused.
  a = r.frames({6.35, 6.45, 7.05, 7.15, 7.25, 8.05});
  EXPECT_FALSE(has(a, Kind::publish_sweep));
  EXPECT_FALSE(has(a, Kind::keep_frame));
  EXPECT_EQ(r.core.counters().unused_paused, 6u);
  EXPECT_EQ(r.core.counters().ramps_aborted, 1u);
  EXPECT_EQ(r.core.exit_status(), 1);  // an aborted ramp makes the run's status 1
  // The lens back: a new triangle is asked for, not the old one used.
  a = r.core.on_lens_health(true, "", r.t);
  EXPECT_TRUE(has(a, Kind::request_triangle));
  EXPECT_EQ(r.core.link().counters().lens_pauses, 1u);
}

TEST(ContinuousAcquisitionCore, AFrameWithNoWorkerIsCounted) {
  Running r;
  r.frames({5.05, 6.05, 6.15});
  // Both workers silent past worker_timeout_ms: dropped, said as errors.
  r.t += milliseconds(setup().params.worker_timeout_ms + 1);
  const Actions expired = r.core.tick(r.t);
  const auto dropped = all(expired, Kind::error);
  ASSERT_EQ(dropped.size(), 2u);
  EXPECT_EQ(dropped[0]->message, "worker 3 silent for 1000 ms, dropped");
  auto a = r.frames({6.25, 7.05});
  ASSERT_NE(find(a, Kind::publish_sweep), nullptr);
  EXPECT_EQ(find(a, Kind::publish_sweep)->sweep.power_dpt.size(), 3u);  // the SweepInfo still says 3 planes
  EXPECT_TRUE(find(a, Kind::publish_sweep)->sweep.frames.empty());
  EXPECT_EQ(r.core.counters().no_worker, 3u);
  a = r.core.on_sweep_published(41, {}, r.t);
  EXPECT_EQ(find(a, Kind::report)->message.rfind("sweep 41: 0/3 frames", 0), 0u);
}

TEST(ContinuousAcquisitionCore, AFrameWhilePausedIsCountedUnused) {
  Running r;
  r.frames({5.05, 6.05});
  auto a = r.core.on_camera_health(false, "camera gone", r.t);
  EXPECT_TRUE(has(a, Kind::report));  // the ramp of one frame so far: aborted
  // A frame grabbed before the loss was seen, placed after it.
  a = r.frames({6.15});
  EXPECT_TRUE(a.empty());
  EXPECT_EQ(r.core.counters().unused_paused, 1u);
  EXPECT_EQ(r.core.counters().frames_grabbed, 3u);
  // The camera back: the running triangle is used again at once.
  a = r.core.on_camera_health(true, "", r.t);
  EXPECT_FALSE(has(a, Kind::request_triangle));
  a = r.frames({7.05, 8.05, 8.15, 8.25, 9.05});
  EXPECT_TRUE(has(a, Kind::publish_sweep));
  EXPECT_EQ(r.core.counters().unused_paused, 1u);
  r.core.on_grab_timeout();
  r.core.finish();
  const std::string line = r.core.summary(1, 1);
  EXPECT_NE(line.find("camera 8 frames, 1 timeouts"), std::string::npos) << line;
  EXPECT_NE(line.find("while paused 1; lens pauses 0, camera pauses 1 (losses 1, reopens 1)"), std::string::npos)
      << line;
}

TEST(ContinuousAcquisitionCore, AFrameWhosePixelsWereNotKeptIsInNoSweep) {
  Running r;
  const auto a = r.frames({5.05, 6.05, 6.15, 6.25});
  r.core.on_frame_unkept(find(r.last, Kind::keep_frame)->key);  // 6.25's pixels could not be decoded
  ASSERT_EQ(all(a, Kind::keep_frame).size(), 3u);
  const auto b = r.frames({7.05});
  ASSERT_NE(find(b, Kind::publish_sweep), nullptr);
  const ContinuousSweep& sweep = find(b, Kind::publish_sweep)->sweep;
  EXPECT_EQ(sweep.power_dpt.size(), 3u);
  ASSERT_EQ(sweep.frames.size(), 2u);
  EXPECT_EQ(sweep.frames[0].plane_index, 2u);  // plane 1 (the last frame, 6.25) is missing
  EXPECT_EQ(r.core.counters().no_worker, 0u);
}

}  // namespace
}  // namespace focusdepth
