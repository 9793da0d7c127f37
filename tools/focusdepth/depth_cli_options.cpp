#include "focusdepth/depth_cli_options.hpp"

#include <algorithm>

#include "focusdepth/command.hpp"
#include "depth/sweep_focus_level.hpp"

namespace focusdepth {

std::vector<OptionSpec> depth_option_specs() {
  return {{"--measure", true},     {"--levels", true},    {"--window", true},        {"--stride", true},
          {"--wavelet", true},     {"--threshold", true}, {"--no-refine", false},    {"--keep-end-peaks", false},
          {"--method", true},      {"--kernel", true},    {"--level2-weight", true}, {"--first-level", true},
          {"--calibration", true}, {"--filter", true}};
}

const char* const kDepthOptionsUsage =
    "  --measure vwc|lapm|teng|glva   focus measure (default vwc: variance of wavelet coefficients, eqs. 2.11-2.13)\n"
    "  --levels 1|2                   VWC wavelet levels (default 2: levels 1 and 2, section 3.2.2)\n"
    "  --first-level L                VWC: the first of those levels, 1-4 (default 1; each level up doubles the\n"
    "                                 blur the focus response spans, for sweeps whose planes are far apart)\n"
    "  --window N                     focus window side in pixels\n"
    "  --stride N                     output grid step in pixels (1 = full resolution)\n"
    "  --wavelet db1..db6             VWC wavelet\n"
    "  --level2-weight W              VWC weight of the level-2 variance (default 0.25; larger widens the focus\n"
    "                                 response, which few-frame sweeps need)\n"
    "  --threshold SPEC               rejection: auto (default of depth for heisenberg: each cell's curve must\n"
    "                                 have one compact peak well above its floor; no constant to tune per optics,\n"
    "                                 PSF or exposure) | none | fixed:V | variable:A,B on the normalised\n"
    "                                 sigma^2 (flat curve = 1; accept sigma^2 <= V, or <= A*depth + B)\n"
    "  --method heisenberg|model|gauss  depth estimator (default: model below 60 frames, heisenberg from 60):\n"
    "                                 heisenberg = argmax + uncertainty (3.2.1); model = per-pixel fit of the focus-\n"
    "                                 curve model (3.3.4, needs focus distances and the sweep's optics block);\n"
    "                                 gauss = closed-form weighted log-parabola over all frames (needs distances)\n"
    "  --kernel normal|lognormal      focus-curve kernel of the model method (default lognormal)\n"
    "  --calibration CAL.yaml         a `focusdepth calibrate` file: its optics replace the sweep's (every method;\n"
    "                                 the focus breathing stays the sweep's unless the file says, and the two\n"
    "                                 saying different things is exit 2),\n"
    "                                 and the model fits its measured focus_response for the focus measure in use\n"
    "                                 instead of the built-in kernel (no response for that measure: exit 2)\n"
    "  --no-refine                    argmax plane only, no sub-frame Gaussian interpolation\n"
    "  --filter none|median:K         edge-preserving post-filter of the depth grid after the rejection (default\n"
    "                                 none): the median of each cell's KxK kept neighbours (K odd, 3-15, grid\n"
    "                                 cells); unknown cells stay unknown. HCI14 chooses median:9 (README,\n"
    "                                 HCI14, leave-one-scene-out; off by default: it erases thin structures)\n"
    "  --keep-end-peaks               with a threshold, keep cells that peak at the first or last plane (by\n"
    "                                 default they are rejected: the curve is cut off by the sweep)\n";

SweepDepthOptions depth_options_from(const CommandLine& cl, SweepDepthOptions o) {
  if (auto m = cl.value("--measure")) {
    cl.choice("--measure", {"vwc", "lapm", "teng", "glva"}, "vwc");
    o.focus.kind = parse_focus_measure_kind(*m);
  }
  o.focus.levels = cl.int_value("--levels", o.focus.levels, 1, 2);
  o.focus.first_level = cl.int_value("--first-level", o.focus.first_level, 1, FocusMeasureParams::kMaxFirstLevel);
  // Deeper levels need a wider window: without --window, the smallest they can use.
  if (o.focus.kind == FocusMeasureKind::vwc && !cl.value("--window"))
    o.focus.window = std::max(o.focus.window, o.focus.min_vwc_window());
  o.focus.window = cl.int_value("--window", o.focus.window, 1, 4096);
  o.focus.stride = cl.int_value("--stride", o.focus.stride, 1, 64);
  o.focus.level2_weight = cl.double_value("--level2-weight", o.focus.level2_weight, 0.0, 100.0);
  if (auto w = cl.value("--wavelet")) {
    try {
      o.focus.wavelet = parse_wavelet(*w);
    } catch (const InputError& e) {
      throw UsageError(std::string("--wavelet: ") + e.what());
    }
  }
  if (auto t = cl.value("--threshold")) {
    try {
      o.threshold = DepthThreshold::parse(*t);
    } catch (const InputError& e) {
      throw UsageError(std::string("--threshold: ") + e.what());
    }
  }
  if (auto m = cl.value("--method")) {
    o.method = parse_depth_method(cl.choice("--method", {"heisenberg", "model", "gauss"}, *m));
  }
  if (auto k = cl.value("--kernel")) {
    o.model.kernel = parse_focus_curve_kernel(cl.choice("--kernel", {"normal", "lognormal"}, *k));
  }
  if (auto file = cl.value("--calibration")) {
    o.calibration = std::make_shared<const CalibrationFile>(CalibrationFile::load(*file));
    o.optics = o.calibration->optics;
  }
  if (auto f = cl.value("--filter")) {
    try {
      o.filter = DepthFilter::parse(*f);
    } catch (const InputError& e) {
      throw UsageError(std::string("--filter: ") + e.what());
    }
  }
  if (cl.flag("--no-refine")) o.refine = false;
  if (cl.flag("--keep-end-peaks")) o.reject_end_peaks = false;
  try {
    o.focus.validate();
  } catch (const ConfigError& e) {
    throw UsageError(std::string("focus measure options: ") + e.what());
  }
  return o;
}

GivenFocusOptions given_focus_options(const CommandLine& cl) {
  return {cl.value("--window").has_value(), cl.value("--level2-weight").has_value(),
          cl.value("--first-level").has_value()};
}

void apply_few_frame_focus_defaults(const GivenFocusOptions& given, const std::vector<double>& distances_m,
                                    SweepDepthOptions& options) {
  if (!options.method || *options.method == DepthMethod::heisenberg) return;
  if (!given.window) options.focus.window = kFewFrameWindow;
  if (!given.first_level && options.focus.kind == FocusMeasureKind::vwc && options.optics) {
    options.focus.first_level =
        focus_first_level_for_sweep(BlurProfile::from_optics(TwoLensOptics(*options.optics)), distances_m);
  }
  if (!given.level2_weight)
    options.focus.level2_weight = options.focus.first_level > 1 ? kSparseSweepLevel2Weight : kFewFrameLevel2Weight;
  if (!given.window && options.focus.kind == FocusMeasureKind::vwc)
    options.focus.window = std::max(options.focus.window, options.focus.min_vwc_window());
  try {
    options.focus.validate();
  } catch (const ConfigError& e) {
    throw UsageError(std::string("focus measure options: ") + e.what());
  }
  if (options.calibration && *options.method == DepthMethod::model) {
    const FocusResponse* r = options.calibration->response_for(options.focus);
    if (!r) {
      throw InputError(options.calibration->path + ": focus_response: no response measured with " +
                       focus_settings_text(options.focus) + " (the file has: " +
                       options.calibration->response_settings() + "); calibrate with --response-levels " +
                       std::to_string(options.focus.first_level) + " and the same focus options");
    }
    options.model.response = r->table();
  }
}

FocusMeasureParams few_frame_focus(int first_level) {
  SweepDepthOptions o;
  o.method = DepthMethod::model;
  o.focus.first_level = first_level;
  apply_few_frame_focus_defaults(GivenFocusOptions{false, false, true}, {}, o);
  return o.focus;
}

}  // namespace focusdepth
