#pragma once
// The depth-method options shared by `depth` and `eval`: --measure --levels --window --stride --wavelet --threshold
// --no-refine. Defaults are the focus module's FocusMeasureParams and kDefaultThreshold.
#include <string>
#include <vector>

#include "command_line.hpp"
#include "sweep_depth.hpp"

namespace focusdepth {

// The Heisenberg rejection `depth` uses unless told otherwise (normalised σ², flat curve = 1; see DepthThreshold).
inline constexpr const char* kDefaultThreshold = "none";

std::vector<OptionSpec> depth_option_specs();
extern const char* const kDepthOptionsUsage;  // the usage lines for these options

// Reads the options over `defaults`; throws UsageError/ConfigError for bad values.
SweepDepthOptions depth_options_from(const CommandLine& cl, SweepDepthOptions defaults);

// Few frames need a wider focus response than the default (tuned for argmax on dense stacks): a 24 px window with
// the level-2 band dominating (measured: 10-frame three-object std at 2 m 4.7 cm against 13.5 cm with the defaults).
inline constexpr int kFewFrameWindow = 24;
inline constexpr double kFewFrameLevel2Weight = 16.0;
// For the model and gauss methods: those two focus settings unless --window / --level2-weight were given.
void apply_few_frame_focus_defaults(const CommandLine& cl, SweepDepthOptions& options);

}  // namespace focusdepth
