// The continuous sweep's frame placement: frames on a rising ramp become one sweep each ramp with the waveform's
// lagged mean power over their exposure; falling-ramp frames are not used; frames across a turn are dropped;
// a short ramp is no sweep, nor the ramp the camera started in; late frames do not reopen a closed ramp.
#include <gtest/gtest.h>

#include <cmath>

#include "acquisition/ramp_sweeper.hpp"

namespace focusdepth {
namespace {

// 10 .. 18 dpt, 100 ms period (50 ms up), origin 1000 s; 1 ms exposure.
TriangleSweep wave() { return TriangleSweep(10.0, 18.0, 0.1, 1000.0); }

TEST(RampSweeper, PlacesFramesOnRampsAndTurns) {
  const RampSweeper s(wave(), 0.001, 0.0, 3);
  auto p = s.place(1000.010);
  EXPECT_EQ(p.where, RampSweeper::Where::rising);
  EXPECT_EQ(p.cycle, 0);
  EXPECT_NEAR(p.power_dpt, 10.0 + 8.0 * 0.0105 / 0.05, 1e-9);  // mean over the exposure = its middle
  EXPECT_EQ(s.place(1000.060).where, RampSweeper::Where::falling);
  EXPECT_EQ(s.place(1000.0495).where, RampSweeper::Where::straddles);  // across the top
  EXPECT_EQ(s.place(1000.0995).where, RampSweeper::Where::straddles);  // across the bottom
  EXPECT_EQ(s.place(1000.049).where, RampSweeper::Where::rising);      // ends on the turn
  p = s.place(1000.2101);
  EXPECT_EQ(p.where, RampSweeper::Where::rising);
  EXPECT_EQ(p.cycle, 2);
  EXPECT_EQ(s.place(999.99).where, RampSweeper::Where::falling);  // before the origin: cycle -1's fall
  EXPECT_EQ(s.place(999.99).cycle, -1);
}

TEST(RampSweeper, TheLagShiftsWhatAFrameSaw) {
  const RampSweeper lagged(wave(), 0.0, 0.005, 3);
  EXPECT_NEAR(lagged.place(1000.030).power_dpt, wave().power_at(1000.025), 1e-9);
  EXPECT_EQ(lagged.place(1000.052).where, RampSweeper::Where::rising);  // 5 ms late: still the rise
}

TEST(RampSweeper, OneSweepPerRisingRamp) {
  RampSweeper s(wave(), 0.001, 0.0, 3);
  // 200 fps for 0.35 s: 70 frames, from the fall of cycle -1 (not used, nor would a ramp be that the camera started
  // in) through cycles 0, 1, 2.
  std::vector<RampSweep> sweeps;
  for (int i = 0; i < 70; ++i) {
    if (auto done = s.add(static_cast<std::uint64_t>(i), 999.95 + 0.0002 + i * 0.005)) sweeps.push_back(*done);
  }
  if (auto last = s.flush()) sweeps.push_back(*last);
  ASSERT_EQ(sweeps.size(), 3u);
  for (std::size_t k = 0; k < sweeps.size(); ++k) {
    EXPECT_EQ(sweeps[k].half, static_cast<std::int64_t>(2 * k));
    EXPECT_TRUE(sweeps[k].rising);
    ASSERT_EQ(sweeps[k].frames.size(), 10u);  // 0.2 .. 45.2 ms of each cycle
    for (std::size_t i = 1; i < sweeps[k].frames.size(); ++i) {
      EXPECT_GT(sweeps[k].frames[i].power_dpt, sweeps[k].frames[i - 1].power_dpt);
    }
    EXPECT_EQ(sweeps[k].frames.front().key, 10 + 20 * k);
  }
  EXPECT_EQ(s.counters().frames_in_ramps, 30u);
  EXPECT_EQ(s.counters().frames_before_first_ramp, 10u);
  EXPECT_EQ(s.counters().frames_falling + s.counters().frames_straddling, 30u);
  EXPECT_EQ(s.counters().sweeps, 3u);
}

TEST(RampSweeper, BothRampsGiveTwoSweepsACycle) {
  RampSweeper s(wave(), 0.001, 0.0, 3, true);
  std::vector<RampSweep> sweeps;
  for (int i = 0; i < 70; ++i) {
    if (auto done = s.add(static_cast<std::uint64_t>(i), 999.95 + 0.0002 + i * 0.005)) sweeps.push_back(*done);
  }
  if (auto last = s.flush()) sweeps.push_back(*last);
  ASSERT_EQ(sweeps.size(), 6u);  // rise and fall of cycles 0, 1, 2 (the fall of cycle -1: the camera started in it)
  for (std::size_t k = 0; k < sweeps.size(); ++k) {
    EXPECT_EQ(sweeps[k].half, static_cast<std::int64_t>(k));
    EXPECT_EQ(sweeps[k].rising, k % 2 == 0);
    ASSERT_EQ(sweeps[k].frames.size(), 10u);
    for (std::size_t i = 1; i < sweeps[k].frames.size(); ++i) {
      EXPECT_EQ(sweeps[k].frames[i].power_dpt > sweeps[k].frames[i - 1].power_dpt, sweeps[k].rising);
    }
  }
  EXPECT_EQ(s.counters().frames_falling, 0u);
  EXPECT_EQ(s.counters().frames_in_ramps, 60u);
}

TEST(RampSweeper, ShortRampsAndLateFramesAreDropped) {
  RampSweeper s(wave(), 0.001, 0.0, 3);
  EXPECT_FALSE(s.add(0, 1000.030));  // the camera starts in ramp 0: not used
  EXPECT_FALSE(s.add(9, 1000.040));
  EXPECT_FALSE(s.add(8, 1000.060));  // the fall after it: not used (rising only)
  EXPECT_EQ(s.counters().frames_before_first_ramp, 2u);
  EXPECT_EQ(s.counters().frames_falling, 1u);
  EXPECT_FALSE(s.add(1, 1000.145));  // two frames at the end of ramp 1
  EXPECT_FALSE(s.add(2, 1000.147));
  EXPECT_FALSE(s.add(3, 1000.170));  // falling: closes ramp 1, too short
  EXPECT_EQ(s.counters().short_ramps, 1u);
  EXPECT_EQ(s.counters().frames_in_short_ramps, 2u);
  EXPECT_FALSE(s.add(4, 1000.146));  // a late frame of the closed ramp
  EXPECT_EQ(s.counters().frames_late, 1u);
  EXPECT_FALSE(s.flush());
  EXPECT_THROW(RampSweeper(wave(), -1.0, 0.0, 3), std::invalid_argument);
  EXPECT_THROW(RampSweeper(wave(), 0.001, 0.0, 0), std::invalid_argument);
}

}  // namespace
}  // namespace focusdepth
