#include "workers/worker_pool.hpp"

#include <gtest/gtest.h>

namespace focusdepth {
namespace {

using Clock = WorkerPool::Clock;
using std::chrono::milliseconds;

TEST(WorkerPool, EmptyPoolChoosesNobody) {
  WorkerPool pool;
  EXPECT_FALSE(pool.choose());
  EXPECT_FALSE(pool.oldest_report());
}

TEST(WorkerPool, SmallestBacklogWins) {
  WorkerPool pool;
  const auto t = Clock::time_point{};
  EXPECT_TRUE(pool.report({1, 5, 0, 0}, t));
  EXPECT_TRUE(pool.report({2, 1, 0, 0}, t));
  EXPECT_TRUE(pool.report({3, 3, 0, 0}, t));
  EXPECT_EQ(pool.choose(), 2u);
  EXPECT_FALSE(pool.report({2, 9, 0, 0}, t));  // known: refreshed, not new
  EXPECT_EQ(pool.choose(), 3u);
}

TEST(WorkerPool, FramesSentSinceTheReportCountAsLoad) {
  WorkerPool pool;
  const auto t = Clock::time_point{};
  pool.report({1, 0, 0, 0}, t);
  pool.report({2, 2, 0, 0}, t);
  pool.note_sent(1);
  pool.note_sent(1);
  EXPECT_EQ(pool.load(1), 2u);
  // Equal load (2 and 2): the one not chosen most recently.
  EXPECT_EQ(pool.choose(), 2u);
  pool.note_sent(2);
  EXPECT_EQ(pool.choose(), 1u);
  pool.report({1, 0, 0, 0}, t);  // a fresh report replaces the estimate
  EXPECT_EQ(pool.load(1), 0u);
}

TEST(WorkerPool, EqualLoadsTakeTurns) {
  WorkerPool pool;
  const auto t = Clock::time_point{};
  for (std::uint32_t id : {4u, 7u, 9u}) pool.report({id, 0, 0, 0}, t);
  std::vector<std::uint32_t> order;
  for (int i = 0; i < 6; ++i) {
    const auto w = *pool.choose();
    order.push_back(w);
    pool.note_sent(w);
    pool.report({w, 0, 0, 0}, t);  // the worker keeps up: its backlog stays 0
  }
  EXPECT_EQ(order, (std::vector<std::uint32_t>{4, 7, 9, 4, 7, 9}));
}

TEST(WorkerPool, SilentWorkersExpire) {
  WorkerPool pool;
  const auto t0 = Clock::time_point{};
  pool.report({1, 0, 0, 0}, t0);
  pool.report({2, 0, 0, 0}, t0 + milliseconds(600));
  EXPECT_EQ(pool.oldest_report(), t0);
  EXPECT_TRUE(pool.expire(t0 + milliseconds(1000), milliseconds(1000)).empty());  // exactly at the limit: kept
  EXPECT_EQ(pool.expire(t0 + milliseconds(1001), milliseconds(1000)), std::vector<std::uint32_t>{1});
  EXPECT_FALSE(pool.has(1));
  EXPECT_TRUE(pool.has(2));
  EXPECT_EQ(pool.choose(), 2u);
  EXPECT_TRUE(pool.remove(2));
  EXPECT_FALSE(pool.remove(2));
  EXPECT_EQ(pool.size(), 0u);
}

}  // namespace
}  // namespace focusdepth
