#pragma once
// The tables `focusdepth eval` prints: ours beside the thesis's Table B.1 and Table 3.1, and beside the HCI14 peers.
#include <cstdio>
#include <string>
#include <vector>

#include "eval_experiments.hpp"

namespace focusdepth {

struct RunInfo {
  std::string method;  // describe(options)
  std::size_t planes = 0;
  double seconds = 0;
};

// Returns how many distances have an error below the thesis's (of those the thesis has a row for).
int print_checkerboard_table(std::FILE* out, const std::vector<TargetDistanceResult>& results, const RunInfo& info);
void print_three_objects_table(std::FILE* out, const std::vector<RoiStats>& objects, double map_coverage,
                               const RunInfo& info);
// Returns true when the mean at full coverage beats every peer on correlation, RMSE and affine RMSE.
bool print_hci14_table(std::FILE* out, const std::string& root, const std::vector<Hci14Result>& results,
                       const RunInfo& info);

}  // namespace focusdepth
