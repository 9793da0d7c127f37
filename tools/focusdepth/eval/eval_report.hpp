#pragma once
// The tables `focusdepth eval` prints: ours beside the thesis's Table B.1 and Table 3.1, and beside the HCI14 peers.
#include <cstdio>
#include <string>
#include <vector>

#include "focusdepth/eval/eval_experiments.hpp"

namespace focusdepth {

struct RunInfo {
  std::string method;  // describe(options)
  std::size_t planes = 0;
  double seconds = 0;
};

// Which of the thesis's Appendix B tables ours is printed beside.
enum class ThesisBoardTable { heisenberg_b1, model_b2 };

// Returns how many distances have an error below the thesis's (of those the thesis has a row for). `sweep` names the
// plan in the heading.
int print_checkerboard_table(std::FILE* out, const std::vector<TargetDistanceResult>& results, const RunInfo& info,
                             ThesisBoardTable table = ThesisBoardTable::heisenberg_b1,
                             const std::string& sweep = "5 cm sweep");
void print_three_objects_table(std::FILE* out, const std::vector<RoiStats>& objects, double map_coverage,
                               const RunInfo& info);
// Table 3.1 in the thesis's form: ours with Heisenberg (dense sweep) and with the few-frame method, beside the
// thesis's Heisenberg (200 frames) and model (10 frames) columns. Returns how many objects beat the thesis's model on
// every column (coverage higher, standard deviation and error lower).
int print_model_three_objects_table(std::FILE* out, const std::vector<RoiStats>& dense, const RunInfo& dense_info,
                                    const std::vector<RoiStats>& few, const RunInfo& few_info);
// Returns true when the mean at full coverage beats every peer on correlation, RMSE and affine RMSE.
bool print_hci14_table(std::FILE* out, const std::string& root, const std::vector<Hci14Result>& results,
                       const RunInfo& info);

}  // namespace focusdepth
