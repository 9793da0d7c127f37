// StreamCounters sum over the cameras a service opened (a vanished camera's counts are kept when it is reopened).
#include "camera/stream_counters.hpp"

#include <gtest/gtest.h>

namespace focusdepth {
namespace {

TEST(StreamCounters, SumEveryCounterAndStreamInfoByName) {
  StreamCounters a;
  a.completed = 10;
  a.failures = 1;
  a.underruns = 2;
  a.resent_packets = 3;
  a.missing_packets = 4;
  a.resend_requests = 5;
  a.grabbed = 9;
  a.timeouts = 5;
  a.incomplete = 1;
  a.malformed = 3;
  a.flushed = 6;
  a.dropped = 7;
  a.out_of_order = 8;
  a.stream_info = {{"n_resent_packets", 3}, {"n_size_mismatch_errors", 1}};
  StreamCounters b = a;
  b.completed = 20;
  b.stream_info = {{"n_resent_packets", 4}, {"n_timeouts", 2}};
  a += b;
  EXPECT_EQ(a.completed, 30u);
  EXPECT_EQ(a.failures, 2u);
  EXPECT_EQ(a.underruns, 4u);
  EXPECT_EQ(a.resent_packets, 6u);
  EXPECT_EQ(a.missing_packets, 8u);
  EXPECT_EQ(a.resend_requests, 10u);
  EXPECT_EQ(a.grabbed, 18u);
  EXPECT_EQ(a.timeouts, 10u);
  EXPECT_EQ(a.incomplete, 2u);
  EXPECT_EQ(a.malformed, 6u);
  EXPECT_EQ(a.flushed, 12u);
  EXPECT_EQ(a.dropped, 14u);
  EXPECT_EQ(a.out_of_order, 16u);
  EXPECT_EQ(a.stream_info.at("n_resent_packets"), 7u);
  EXPECT_EQ(a.stream_info.at("n_size_mismatch_errors"), 1u);
  EXPECT_EQ(a.stream_info.at("n_timeouts"), 2u);
}

}  // namespace
}  // namespace focusdepth
