// ContinuousLink: continuous mode's pause and resume. A lens lost under lens_control or a vanished camera aborts the
// ramp being collected and stops taking sweeps; the lens back means a new triangle asked for (and its new origin
// used), the camera back means the running one used again; a LensState saying the triangle ended (lens_control
// reconnected) while sweeping is asked for again.
#include <gtest/gtest.h>

#include <limits>

#include "acquisition/continuous_link.hpp"
#include "core_actions.hpp"

namespace focusdepth {
namespace {

using Clock = ContinuousLink::Clock;
using Kind = ContinuousAction::Kind;
using Phase = ContinuousLink::Phase;
using std::chrono::milliseconds;

using testing::find;

TriangleState running(std::uint32_t request, std::uint64_t origin_ns) {
  return {request, true, true, "", origin_ns, 17.0, 20.0, 1.0};
}

struct Started {
  ContinuousLink link{100, 1};
  Clock::time_point t = Clock::time_point{} + milliseconds(1000);
  Started() {
    const auto a = link.start(t);
    EXPECT_EQ(find(a, Kind::request_triangle)->request, 1u);
    EXPECT_NE(find(link.on_lens_state(running(1, 5'000'000'000), t), Kind::start_ramps), nullptr);
    EXPECT_EQ(link.phase(), Phase::sweeping);
  }
};

// Ticks come before the start (acquisition waiting for its workers): nothing is asked for, nothing counted, until
// start(). (Before: the first tick found the unset deadline passed and asked, with an error, while workers were
// still awaited; an answer to that request could confirm a triangle the run then never swept by.)
TEST(ContinuousLink, NoRequestBeforeTheStart) {
  ContinuousLink link(100, 1);
  auto t = Clock::time_point{} + milliseconds(1000);
  for (int i = 0; i < 30; ++i, t += milliseconds(100)) EXPECT_TRUE(link.tick(t).empty()) << i;
  EXPECT_EQ(link.counters().triangle_requests, 0u);
  EXPECT_EQ(link.next_deadline(), std::nullopt);
  const auto a = link.start(t);
  ASSERT_NE(find(a, Kind::request_triangle), nullptr);
  EXPECT_EQ(find(a, Kind::request_triangle)->request, 1u);
}

TEST(ContinuousLink, ConfirmedTriangleStartsRampsOnItsWaveform) {
  Started s;
  ASSERT_TRUE(s.link.wave().has_value());
  EXPECT_DOUBLE_EQ(s.link.wave()->origin_s(), 5.0);
  EXPECT_DOUBLE_EQ(s.link.wave()->period_s(), 1.0);
  EXPECT_TRUE(s.link.on_lens_state(running(1, 5'000'000'000), s.t).empty());  // a repeat changes nothing
  EXPECT_TRUE(s.link.tick(s.t + milliseconds(500)).empty());
}

// A LensState saying the triangle runs with a waveform no lens can run (found by tests/fuzz: TriangleSweep threw
// and acquisition exited 1) is a refusal: at the start the run fails with the reason, while sweeping it ends the
// triangle and a new one is asked for. Nothing throws.
TEST(ContinuousLink, MalformedTriangleIsARefusalNotAWave) {
  const double inf = std::numeric_limits<double>::infinity();
  for (const TriangleState& bad : {TriangleState{1, true, true, "", 0, 2.0, 2.0, 1.0},
                                  TriangleState{1, true, true, "", 0, 3.0, 1.0, 1.0},
                                  TriangleState{1, true, true, "", 0, 1.0, 3.0, inf},
                                  TriangleState{1, true, true, "", 0, 1.0, 3.0, 0.0},
                                  TriangleState{1, true, true, "", 0, 1.0, 3.0, -1.0},
                                  TriangleState{1, true, true, "", 0, -inf, 3.0, 1.0}}) {
    ContinuousLink link(100, 1);
    const Clock::time_point t = Clock::time_point{} + milliseconds(1000);
    link.start(t);
    ContinuousLink::Actions a;
    EXPECT_NO_THROW(a = link.on_lens_state(bad, t));
    ASSERT_NE(find(a, Kind::fail), nullptr);
    EXPECT_NE(find(a, Kind::fail)->message.find("malformed triangle in LensState"), std::string::npos);
    EXPECT_FALSE(link.wave().has_value());
    EXPECT_EQ(link.counters().malformed_lens_states, 1u);
  }
  Started s;
  const auto a = s.link.on_lens_state(TriangleState{0, true, true, "", 0, 5.0, 4.0, 1.0}, s.t);
  ASSERT_NE(find(a, Kind::abort_ramp), nullptr);
  EXPECT_NE(find(a, Kind::abort_ramp)->message.find("low_dpt 5 must be below high_dpt 4"), std::string::npos);
  EXPECT_NE(find(a, Kind::request_triangle), nullptr);
  EXPECT_FALSE(s.link.wave().has_value());
}

TEST(ContinuousLink, LostLensAbortsTheRampPausesAndAsksForANewTriangleWhenBack) {
  Started s;
  auto a = s.link.on_lens_health(false, "link lost", s.t);
  ASSERT_NE(find(a, Kind::abort_ramp), nullptr);
  EXPECT_NE(find(a, Kind::abort_ramp)->message.find("lens lost: link lost"), std::string::npos);
  ASSERT_NE(find(a, Kind::paused), nullptr);
  EXPECT_EQ(find(a, Kind::request_triangle), nullptr);
  EXPECT_EQ(s.link.phase(), Phase::paused_for_lens);
  EXPECT_FALSE(s.link.sweeping());
  EXPECT_FALSE(s.link.wave().has_value());  // the old waveform is not used for any frame
  EXPECT_EQ(s.link.counters().lens_pauses, 1u);
  EXPECT_TRUE(s.link.on_lens_health(false, "link lost", s.t).empty());
  for (int i = 0; i < 50; ++i) {  // away for 5 s: nothing is asked, nothing swept
    s.t += milliseconds(100);
    EXPECT_TRUE(s.link.tick(s.t).empty());
    EXPECT_TRUE(s.link.on_lens_state(running(1, 5'000'000'000), s.t).empty());
  }
  a = s.link.on_lens_health(true, "", s.t);
  ASSERT_NE(find(a, Kind::request_triangle), nullptr);
  EXPECT_EQ(find(a, Kind::request_triangle)->request, 2u);
  EXPECT_EQ(find(a, Kind::start_ramps), nullptr);
  EXPECT_EQ(s.link.phase(), Phase::requesting);
  EXPECT_TRUE(s.link.on_lens_state(running(1, 5'000'000'000), s.t).empty());  // the old answer: not this request
  EXPECT_EQ(s.link.phase(), Phase::requesting);
  a = s.link.on_lens_state(running(2, 11'000'000'000), s.t + milliseconds(10));
  ASSERT_NE(find(a, Kind::start_ramps), nullptr);
  ASSERT_NE(find(a, Kind::resumed), nullptr);
  EXPECT_NE(find(a, Kind::resumed)->message.find("paused 5.010 s"), std::string::npos) << find(a, Kind::resumed)->message;
  EXPECT_DOUBLE_EQ(s.link.wave()->origin_s(), 11.0);
  EXPECT_EQ(s.link.counters().ramps_aborted, 1u);
}

TEST(ContinuousLink, AnswerArrivingAfterTheLossIsNotUsed) {
  ContinuousLink link(100, 1);
  auto t = Clock::time_point{} + milliseconds(1000);
  link.start(t);
  EXPECT_TRUE(find(link.on_lens_health(false, "gone", t), Kind::abort_ramp) == nullptr);  // no ramp yet
  EXPECT_TRUE(link.on_lens_state(running(1, 1), t).empty());
  EXPECT_FALSE(link.wave().has_value());
  EXPECT_EQ(find(link.on_lens_health(true, "", t), Kind::request_triangle)->request, 2u);
}

TEST(ContinuousLink, TriangleEndedByAReconnectIsAskedForAgain) {
  Started s;
  TriangleState ended{0, true, false, "reconnected: the triangle ended", 0, 0, 0, 0};  // lens_control's announcement
  auto a = s.link.on_lens_state(ended, s.t);
  ASSERT_NE(find(a, Kind::abort_ramp), nullptr);
  ASSERT_NE(find(a, Kind::request_triangle), nullptr);
  EXPECT_EQ(find(a, Kind::request_triangle)->request, 2u);
  EXPECT_FALSE(s.link.wave().has_value());
  EXPECT_EQ(s.link.counters().triangle_ended, 1u);
  EXPECT_TRUE(s.link.on_lens_state(ended, s.t).empty());  // asked already
  a = s.link.on_lens_state(running(2, 7'000'000'000), s.t);
  EXPECT_NE(find(a, Kind::start_ramps), nullptr);
  EXPECT_DOUBLE_EQ(s.link.wave()->origin_s(), 7.0);
  // A failed status on the running triangle's request is the same.
  TriangleState failed{2, false, true, "timeout", 0, 0, 0, 0};
  EXPECT_NE(find(s.link.on_lens_state(failed, s.t), Kind::request_triangle), nullptr);
}

TEST(ContinuousLink, LostCameraPausesAndTheRunningTriangleIsUsedAgain) {
  Started s;
  auto a = s.link.on_camera_health(false, "control lost", s.t);
  ASSERT_NE(find(a, Kind::abort_ramp), nullptr);
  EXPECT_NE(find(a, Kind::abort_ramp)->message.find("camera lost"), std::string::npos);
  EXPECT_EQ(s.link.phase(), Phase::paused_for_camera);
  EXPECT_EQ(s.link.counters().camera_pauses, 1u);
  EXPECT_TRUE(s.link.tick(s.t + milliseconds(1000)).empty());
  a = s.link.on_camera_health(true, "", s.t + milliseconds(2000));
  EXPECT_EQ(find(a, Kind::request_triangle), nullptr);
  ASSERT_NE(find(a, Kind::start_ramps), nullptr);
  EXPECT_NE(find(a, Kind::resumed), nullptr);
  EXPECT_DOUBLE_EQ(s.link.wave()->origin_s(), 5.0);
}

TEST(ContinuousLink, LensLostWhileTheCameraIsAwayWaitsForBoth) {
  Started s;
  s.link.on_camera_health(false, "gone", s.t);
  s.link.on_lens_health(false, "unplugged", s.t);
  EXPECT_EQ(s.link.phase(), Phase::paused_for_lens);
  auto a = s.link.on_lens_health(true, "", s.t);
  EXPECT_EQ(s.link.phase(), Phase::paused_for_camera);
  EXPECT_TRUE(a.empty());
  a = s.link.on_camera_health(true, "", s.t);
  EXPECT_NE(find(a, Kind::request_triangle), nullptr);  // the triangle ended with the lens: a new one
  EXPECT_EQ(find(a, Kind::start_ramps), nullptr);
}

TEST(ContinuousLink, AtTheStartARefusalOrSilenceFailsAfterThePauseTheyAreRetried) {
  {
    ContinuousLink link(100, 1);
    auto t = Clock::time_point{} + milliseconds(1000);
    link.start(t);
    EXPECT_NE(find(link.on_lens_state({1, false, false, "out of range", 0, 0, 0, 0}, t), Kind::fail), nullptr);
  }
  {
    ContinuousLink link(100, 1);
    auto t = Clock::time_point{} + milliseconds(1000);
    link.start(t);
    // Asked again every timeout for the start's patience (discovery), then the run fails.
    int requests = 0;
    auto now = t;
    for (; now < t + ContinuousLink::kStartPatience; now += milliseconds(100)) {
      const auto a = link.tick(now);
      EXPECT_EQ(find(a, Kind::fail), nullptr);
      requests += find(a, Kind::request_triangle) != nullptr;
    }
    EXPECT_EQ(requests, 99);
    EXPECT_NE(find(link.tick(now), Kind::fail), nullptr);
  }
  Started s;
  s.link.on_lens_health(false, "unplugged", s.t);
  s.link.on_lens_health(true, "", s.t);
  for (int i = 1; i <= 5; ++i) {  // lens_control slow to answer after the reconnect: asked again, never fail
    const auto a = s.link.tick(s.t + milliseconds(100 * i));
    EXPECT_EQ(find(a, Kind::fail), nullptr);
    EXPECT_NE(find(a, Kind::request_triangle), nullptr);
  }
}

TEST(ContinuousLink, AStalledLoopDoesNotSpendTheStartPatience) {
  // A process starved on loaded cores ticks late: the patience is the requests sent, not only the time gone.
  ContinuousLink link(200, 1);
  const auto t = Clock::time_point{} + milliseconds(1000);
  link.start(t);
  EXPECT_NE(find(link.tick(t + milliseconds(200)), Kind::request_triangle), nullptr);
  auto now = t + ContinuousLink::kStartPatience + milliseconds(500);  // no tick for 10 s
  auto a = link.tick(now);
  EXPECT_EQ(find(a, Kind::fail), nullptr);
  EXPECT_NE(find(a, Kind::request_triangle), nullptr);
  int requests = 3;
  for (; requests < 50; ++requests) {  // 10 s / 200 ms: the run fails on the 50th request left unanswered
    now += milliseconds(200);
    a = link.tick(now);
    ASSERT_EQ(find(a, Kind::fail), nullptr) << "after " << requests << " requests";
  }
  now += milliseconds(200);
  EXPECT_NE(find(link.tick(now), Kind::fail), nullptr);
  EXPECT_EQ(link.counters().triangle_requests, 50u);
  // Answered in time, a late tick changes nothing: the triangle is confirmed.
  ContinuousLink late(200, 1);
  late.start(t);
  late.tick(t + ContinuousLink::kStartPatience + milliseconds(500));
  const auto confirmed =
      late.on_lens_state({2, true, true, "", 0, 0.5, 2.0, 0.1}, t + ContinuousLink::kStartPatience + milliseconds(600));
  EXPECT_NE(find(confirmed, Kind::start_ramps), nullptr);
}

TEST(ContinuousLink, LensAlreadyLostAtTheStartIsWaitedFor) {
  ContinuousLink link(100, 1);
  auto t = Clock::time_point{} + milliseconds(1000);
  EXPECT_TRUE(link.on_lens_health(false, "no device", t).empty());
  auto a = link.start(t);
  EXPECT_EQ(find(a, Kind::request_triangle), nullptr);
  ASSERT_NE(find(a, Kind::paused), nullptr);
  EXPECT_NE(find(a, Kind::paused)->message.find("no device"), std::string::npos);
  EXPECT_EQ(link.phase(), Phase::paused_for_lens);
  EXPECT_TRUE(link.tick(t + milliseconds(1000)).empty());  // no fail while waiting
  a = link.on_lens_health(true, "", t + milliseconds(2000));
  EXPECT_EQ(find(a, Kind::request_triangle)->request, 1u);
  EXPECT_NE(find(link.on_lens_state(running(1, 3'000'000'000), t + milliseconds(2010)), Kind::resumed), nullptr);
}

}  // namespace
}  // namespace focusdepth
