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

}  // namespace focusdepth
