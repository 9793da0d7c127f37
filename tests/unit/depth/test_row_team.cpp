#include <gtest/gtest.h>

#include <atomic>
#include <stdexcept>
#include <thread>
#include <vector>

#include "depth/heisenberg/row_team.hpp"

using namespace focusdepth;

TEST(RowTeam, EveryRowOnceWhateverTheThreads) {
  for (const int rows : {0, 1, 3, 4, 5, 41, 240}) {
    for (const int threads : {1, 2, 3, 8}) {
      std::vector<std::atomic<int>> seen(static_cast<std::size_t>(rows));
      RowTeam::shared().run(rows, threads, [&](int first, int end) {
        ASSERT_LT(first, end);
        ASSERT_LE(end - first, RowTeam::kBlockRows);
        for (int r = first; r < end; ++r) ++seen[static_cast<std::size_t>(r)];
      });
      for (int r = 0; r < rows; ++r) EXPECT_EQ(seen[static_cast<std::size_t>(r)], 1) << rows << " rows, " << threads;
    }
  }
}

TEST(RowTeam, RunBothRunsEachTaskOnce) {
  for (const int threads : {1, 2}) {
    std::atomic<int> a{0}, b{0};
    RowTeam::shared().run_both(
        threads, [&] { ++a; }, [&] { ++b; });
    EXPECT_EQ(a, 1);
    EXPECT_EQ(b, 1);
  }
}

TEST(RowTeam, RethrowsTheFirstFailureAndStaysUsable) {
  EXPECT_THROW(RowTeam::shared().run(100, 2,
                                     [](int first, int) {
                                       if (first == 8) throw std::runtime_error("row 8");
                                     }),
               std::runtime_error);
  std::atomic<int> rows{0};
  RowTeam::shared().run(100, 2, [&](int first, int end) { rows += end - first; });
  EXPECT_EQ(rows, 100);
}

// Two callers at once: the second runs on its own thread instead of waiting for the team.
TEST(RowTeam, ConcurrentCallersEachCoverTheirRows) {
  std::atomic<int> total{0};
  std::vector<std::thread> callers;
  for (int c = 0; c < 4; ++c) {
    callers.emplace_back([&] {
      for (int i = 0; i < 50; ++i) RowTeam::shared().run(64, 2, [&](int first, int end) { total += end - first; });
    });
  }
  for (auto& t : callers) t.join();
  EXPECT_EQ(total, 4 * 50 * 64);
}
