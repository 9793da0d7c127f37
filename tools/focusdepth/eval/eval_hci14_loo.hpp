#pragma once
// HCI14 by leave-one-scene-out: every setting the HCI14 path could pick (focus measure, levels, window, wavelet,
// level-2 weight; the rejection) is chosen on six of the seven stacks and measured on the seventh. Why: the focus
// module's defaults and the eval's rejection were chosen on these same seven stacks, so their in-sample figure
// (0.880 correlation) overstates what unseen stacks get (0.828, issue 11); the held-out mean is the honest proxy.
#include <cstdio>
#include <functional>
#include <string>
#include <vector>

#include "focusdepth/eval/eval_csv.hpp"
#include "focusdepth/eval/eval_metrics.hpp"
#include "offline/sweep_depth.hpp"

namespace focusdepth {

struct Hci14Candidate {
  std::string name;  // "vwc L2 db3 w12 l2w0.25", "lapm w15 median:5"
  FocusMeasureParams focus;
  DepthFilter filter;  // `--filter`, on the depth grid after the rejection
};
// The grid, declared in one place: the focus settings around the defaults (measure, levels, wavelet, window,
// level-2 weight), each with every post-filter (none and medians), and the rejections (fixed σ² bounds and auto).
// Settings are focus-major: the filters of one focus setting are consecutive (one pass over the frames serves them).
std::vector<Hci14Candidate> hci14_candidate_settings(const FocusMeasureParams& base);
std::vector<DepthFilter> hci14_candidate_filters();
std::vector<DepthThreshold> hci14_candidate_rejections();
// The rejection is chosen by the lowest mean affine RMSE of the kept pixels among those keeping at least this
// mean coverage on the training stacks (fewer kept pixels always look better; 0.75 is below fixed:0.2's 81 %).
inline constexpr double kHci14LooMinCoverage = 0.75;

// Every (setting, scene) figure, then the folds. full[s][i]: setting s on scene i; kept[s][r][i]: with rejection r,
// measured only for the settings some fold of the table chooses (kept[s] empty for the others).
struct Hci14Grid {
  std::vector<std::string> scenes;
  std::vector<Hci14Candidate> settings;
  std::vector<DepthThreshold> rejections;
  std::vector<std::vector<Agreement>> full;
  std::vector<std::vector<std::vector<Agreement>>> kept;
};
Hci14Grid run_hci14_grid(const std::vector<std::string>& scene_dirs, const SweepDepthOptions& options,
                         unsigned threads);

struct Hci14Fold {
  std::string held_out;
  std::size_t setting = 0, rejection = 0;  // chosen on the other scenes
  Agreement full, kept;                    // on the held-out scene
};
// Fold i holds out scene i. Selection: the lowest mean over the training scenes of the affine RMSE at full coverage
// relative to the best setting's on each scene (so that every stack weighs the same; ties: the first in grid order),
// then the rejection by the rule above (none keeping enough: the one keeping the most). `allowed` (empty: every
// setting) restricts the settings a fold may choose, for the table's fixed-filter rows.
using Hci14Allowed = std::function<bool(const Hci14Candidate&)>;
std::vector<Hci14Fold> hci14_leave_one_out(const Hci14Grid& grid, const Hci14Allowed& allowed = {});
// The same rule with all scenes in training: the in-sample choice and its mean over them (what tuning on the seven
// stacks reports).
Hci14Fold hci14_in_sample(const Hci14Grid& grid);

// `--out DIR`: hci14_loo.csv, every figure of the grid (one row per setting, scene and rejection; rejection "none"
// is full coverage, the only one for settings no fold chose), for trying another selection rule without another
// pass over the frames.
CsvTable hci14_loo_csv(const Hci14Grid& grid);

// The table: each fold's choice and held-out figures, their mean, the in-sample choice, the peers.
void print_hci14_leave_one_out(std::FILE* out, const std::string& root, const Hci14Grid& grid,
                               const std::vector<Hci14Fold>& folds, double seconds);

}  // namespace focusdepth
