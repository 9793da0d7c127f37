#include "camera/frame_sequence_monitor.hpp"

#include <gtest/gtest.h>

namespace focusdepth {
namespace {

TEST(FrameSequenceMonitor, FirstIdIsArbitraryAndConsecutiveIdsDropNothing) {
  FrameSequenceMonitor m;
  EXPECT_EQ(m.observe(4711).dropped, 0u);
  EXPECT_EQ(m.observe(4712).dropped, 0u);
  EXPECT_EQ(m.observe(4713).dropped, 0u);
  EXPECT_EQ(m.frames(), 3u);
  EXPECT_EQ(m.dropped(), 0u);
}

TEST(FrameSequenceMonitor, GapsAreCounted) {
  FrameSequenceMonitor m;
  m.observe(10);
  EXPECT_EQ(m.observe(13).dropped, 2u);
  EXPECT_EQ(m.observe(14).dropped, 0u);
  EXPECT_EQ(m.observe(20).dropped, 5u);
  EXPECT_EQ(m.dropped(), 7u);
}

TEST(FrameSequenceMonitor, GigEVisionIdsWrapPastZero) {
  FrameSequenceMonitor m(65536);
  m.observe(65534);
  EXPECT_EQ(m.observe(65535).dropped, 0u);
  EXPECT_EQ(m.observe(1).dropped, 0u);  // 0 is not a valid block id
  EXPECT_EQ(m.observe(3).dropped, 1u);
  m.observe(65535);                     // far behind 3 in the forward sense: a step back, not 65531 drops
  EXPECT_EQ(m.out_of_order(), 1u);
  EXPECT_EQ(m.observe(2).dropped, 1u);  // 65535 → 1 (missing) → 2
  EXPECT_EQ(m.dropped(), 2u);
}

TEST(FrameSequenceMonitor, RepeatOrStepBackIsOutOfOrderAndResynchronises) {
  FrameSequenceMonitor m;
  m.observe(100);
  FrameGap g = m.observe(100);
  EXPECT_TRUE(g.out_of_order);
  EXPECT_EQ(g.dropped, 0u);
  EXPECT_TRUE(m.observe(5).out_of_order);  // camera restarted
  EXPECT_EQ(m.observe(6).dropped, 0u);     // counted from the new start
  EXPECT_EQ(m.out_of_order(), 2u);
  m.reset();
  EXPECT_EQ(m.frames(), 0u);
  EXPECT_FALSE(m.observe(1).out_of_order);
}

}  // namespace
}  // namespace focusdepth
