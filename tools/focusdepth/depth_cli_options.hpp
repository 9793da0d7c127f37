#pragma once
// The depth-method options shared by `depth` and `eval`: --measure --levels --window --stride --wavelet --threshold
// --no-refine. Defaults are the focus module's FocusMeasureParams and kDefaultThreshold.
#include <string>
#include <vector>

#include "offline/sweep_depth.hpp"
#include "program/command_line.hpp"

namespace focusdepth {

// The rejection `depth` uses unless told otherwise: for the Heisenberg method the sweep's own rule (auto, see
// DepthThreshold), which holds across optics, PSFs and exposure; the few-frame methods fit every cell (none).
inline constexpr const char* kDefaultThreshold = "none";
inline constexpr const char* kDefaultHeisenbergThreshold = "auto";

std::vector<OptionSpec> depth_option_specs();
extern const char* const kDepthOptionsUsage;  // the usage lines for these options

// Reads the options over `defaults`; throws UsageError/ConfigError for bad values.
SweepDepthOptions depth_options_from(const CommandLine& cl, SweepDepthOptions defaults);

// Few frames need a wider focus response than the default (tuned for argmax on dense stacks): a 24 px window with
// the level-2 band dominating (measured: 10-frame three-object std at 2 m 4.7 cm against 13.5 cm with the defaults),
// and on a sparse sweep the measure starting at a coarser wavelet level (sweep_focus_level.hpp) with the window the
// deeper levels need (32 px for levels 3-4) and the level-2 weight below.
inline constexpr int kFewFrameWindow = 24;
inline constexpr double kFewFrameLevel2Weight = 16.0;
// From a coarser first level the response is wide already; weighting its second level up only widens it further.
// Measured (Table 3.1, 10 frames, levels 3-4, seeds 1-8): weight 0.25 (the focus module's default) gives 1 m errors
// of 1.76-1.86 % against 1.96-2.13 % with 16 (thesis 2.12 %), 2 m 0.00-0.23 % against 0.58-0.80 %.
inline constexpr double kSparseSweepLevel2Weight = 0.25;
// Which focus options the command line set, so that the few-frame defaults leave them alone.
struct GivenFocusOptions {
  bool window = false, level2_weight = false, first_level = false;
};
GivenFocusOptions given_focus_options(const CommandLine& cl);
// For the model and gauss methods, the focus settings above unless given; the first level from the sweep's plane
// distances and options.optics (none: level 1).
// With options.calibration, the model's kernel is then the calibration's response for the resulting focus measure
// (InputError naming the file and focus_response when it has none).
void apply_few_frame_focus_defaults(const GivenFocusOptions& given, const std::vector<double>& distances_m,
                                    SweepDepthOptions& options);
// The few-frame focus measure starting at `first_level` with nothing given: what `calibrate` measures responses of.
FocusMeasureParams few_frame_focus(int first_level);

}  // namespace focusdepth
