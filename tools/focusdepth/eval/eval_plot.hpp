#pragma once
// The accuracy plot of `focusdepth eval --out DIR` (accuracy.png): error % (top) and coverage % (bottom) against
// distance for the checkerboard sweep, ours beside the thesis's Table B.1 (Heisenberg) or B.2 (model) over the
// distances run, and the three objects of Table 3.1 as triangles, ours beside the thesis's column they are compared
// with. Drawn with OpenCV (plot_canvas.hpp).
#include <opencv2/core.hpp>

#include <vector>

#include "focusdepth/eval/eval_experiments.hpp"
#include "focusdepth/eval/eval_report.hpp"

namespace focusdepth {

struct AccuracyPlotData {
  std::vector<TargetDistanceResult> board;  // empty: no board curves
  ThesisBoardTable board_table = ThesisBoardTable::heisenberg_b1;
  std::vector<RoiStats> objects;   // Table 3.1's objects in its order (1, 2, 4 m); empty: none
  bool objects_few_frame = false;  // ours is the few-frame method's run: beside the thesis's 10-frame model column
};

inline constexpr int kAccuracyPlotWidth = 960, kAccuracyPlotHeight = 760;

// CV_8UC3, kAccuracyPlotWidth × kAccuracyPlotHeight.
cv::Mat draw_accuracy_plot(const AccuracyPlotData& data);

}  // namespace focusdepth
