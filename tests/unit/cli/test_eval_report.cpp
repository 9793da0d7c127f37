#include <gtest/gtest.h>

#include <cstdio>
#include <numeric>
#include <stdexcept>

#include "focusdepth/eval/eval_report.hpp"
#include "offline/parallel_indices.hpp"

using namespace focusdepth;

namespace {
std::string printed(const std::function<void(std::FILE*)>& f) {
  char* buf = nullptr;
  std::size_t len = 0;
  std::FILE* mem = open_memstream(&buf, &len);
  f(mem);
  std::fclose(mem);
  std::string s(buf, len);
  std::free(buf);
  return s;
}
}  // namespace

TEST(ParallelIndices, RunsEveryIndexOnceAndRethrows) {
  std::vector<int> hits(100, 0);
  parallel_indices(hits.size(), 3, [&](std::size_t i) { ++hits[i]; });
  EXPECT_EQ(std::accumulate(hits.begin(), hits.end(), 0), 100);
  EXPECT_EQ(*std::min_element(hits.begin(), hits.end()), 1);
  EXPECT_THROW(parallel_indices(10, 2,
                                [](std::size_t i) {
                                  if (i == 4) throw std::runtime_error("job 4");
                                }),
               std::runtime_error);
}

TEST(CheckerboardTable, ComparesWithTheThesisRowAtEachDistance) {
  TargetDistanceResult good, empty, off_table;
  good.distance_m = 5.0;  // thesis: 0.26 % error
  good.stats.coverage = 0.5;
  good.stats.mean = 5.001;
  good.stats.stddev = 0.02;
  good.stats.error = 0.0002;
  good.depth_of_field = {4.5, 5.7};
  empty.distance_m = 2.0;  // nothing kept: NaN error is not "better"
  empty.depth_of_field = {1.9, 2.1};
  off_table.distance_m = 6.1;
  off_table.depth_of_field = {5.3, 7.2};
  int better = -1;
  const std::string out = printed([&](std::FILE* f) {
    better = print_checkerboard_table(f, {good, empty, off_table}, {"vwc", 191, 1.0});
  });
  EXPECT_EQ(better, 1);
  EXPECT_NE(out.find(" 500 cm | 450-570 cm"), std::string::npos) << out;
  EXPECT_NE(out.find("498.69 cm"), std::string::npos) << out;  // the thesis's average at 5 m beside ours
  EXPECT_NE(out.find("| yes"), std::string::npos) << out;
  EXPECT_NE(out.find("| NO"), std::string::npos) << out;
  EXPECT_NE(out.find("(no thesis row)"), std::string::npos) << out;
  EXPECT_NE(out.find("below the thesis's at 1 of 2 distances"), std::string::npos) << out;
}

TEST(Hci14Table, MeanAgainstThePeers) {
  Hci14Result a{"a", {}, {}}, b{"b", {}, {}};
  a.full.correlation = 0.9, a.full.rmse = 4.0, a.full.affine_rmse = 3.0;
  b.full.correlation = 0.8, b.full.rmse = 5.0, b.full.affine_rmse = 4.0;  // mean 0.85 / 4.5 / 3.5
  bool beats = true;
  const std::string out = printed([&](std::FILE* f) { beats = print_hci14_table(f, "root", {a, b}, {"vwc", 0, 0}); });
  EXPECT_FALSE(beats) << "0.85 correlation does not beat the SML peer's 0.86";
  EXPECT_NE(out.find("mean                   |                 0.850   4.50    3.50"), std::string::npos) << out;
  EXPECT_NE(out.find("does NOT beat"), std::string::npos);
}
