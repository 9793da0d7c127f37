#pragma once
// The target cells a calibration fits: the most textured cells of a target sweep, away from the target's outline
// (cells there also see what is behind it), each with its focus curve divided by its maximum.
#include <opencv2/core.hpp>

#include <vector>

#include "calibration/target_sweep.hpp"

namespace focusdepth {

struct TargetCell {
  std::size_t sweep = 0;  // index of its sweep
  cv::Point at;           // on the focus-measure grid
  std::vector<double> y;  // focus value per frame / the cell's maximum
};

// Throws InputError naming the sweep on: fewer than 2 sweeps, a sweep with fewer than 5 frames, powers and maps of
// different counts, maps of different sizes or types, a mask of another size, a target distance that is not
// positive.
void validate_target_sweeps(const std::vector<TargetSweep>& sweeps);

// At most `count` cells of `s` (index `sweep`), the largest focus-curve maxima first, at least `margin_cells` cells
// inside the target's outline (a cell's focus window reaches window/2 pixels out: window / (2·stride) cells).
// Throws InputError naming the sweep when no cell inside the eroded target mask has texture.
std::vector<TargetCell> select_target_cells(const TargetSweep& s, std::size_t sweep, int count, int margin_cells = 2);

}  // namespace focusdepth
