#include "focus/focus_measure.hpp"

#include <cmath>
#include <optional>
#include <utility>

#include "focus/classic_focus_measures.hpp"
#include "focus/variance_of_wavelet_coefficients.hpp"

namespace focusdepth {
namespace {

// The first thing wrong with p, as (key, message), or nothing.
std::optional<std::pair<std::string, std::string>> problem(const FocusMeasureParams& p) {
  if (p.levels < 1 || p.levels > 2) return std::pair{"levels", "must be 1 or 2"};
  // An unresolved auto is checked as level 1, the least demanding; the chosen level is checked again once chosen.
  if (!p.first_level_auto && (p.first_level < 1 || p.first_level > FocusMeasureParams::kMaxFirstLevel))
    return std::pair{"first_level", "must be 1 to " + std::to_string(FocusMeasureParams::kMaxFirstLevel)};
  if (p.stride < 1) return std::pair{"stride", "must be at least 1"};
  if (p.window < 1) return std::pair{"window", "must be at least 1"};
  if (p.kind != FocusMeasureKind::vwc && (p.first_level != 1 || p.first_level_auto))
    return std::pair{"first_level", "only vwc has wavelet levels (" + focus_measure_kind_name(p.kind) + " does not)"};
  if (p.kind == FocusMeasureKind::vwc) {
    // The deepest level's window must hold at least 2x2 band samples: a one-sample window has zero variance.
    const int deepest = p.first_level + p.levels - 1;
    const int needed = p.min_vwc_window();
    if (p.window < needed)
      return std::pair{"window", "vwc down to level " + std::to_string(deepest) + " needs a window of at least " +
                                     std::to_string(needed) + " pixels, got " + std::to_string(p.window)};
  }
  if (!std::isfinite(p.level2_weight) || p.level2_weight < 0)
    return std::pair{"level2_weight", "must be a finite value >= 0"};
  return std::nullopt;
}

}  // namespace

FocusMeasureKind parse_focus_measure_kind(const std::string& name) {
  if (name == "vwc") return FocusMeasureKind::vwc;
  if (name == "lapm") return FocusMeasureKind::lapm;
  if (name == "teng") return FocusMeasureKind::teng;
  if (name == "glva") return FocusMeasureKind::glva;
  throw InputError("unknown focus measure '" + name + "' (expected vwc, lapm, teng or glva)");
}

std::string focus_measure_kind_name(FocusMeasureKind kind) {
  switch (kind) {
    case FocusMeasureKind::vwc: return "vwc";
    case FocusMeasureKind::lapm: return "lapm";
    case FocusMeasureKind::teng: return "teng";
    case FocusMeasureKind::glva: return "glva";
  }
  return "invalid";
}

FocusMeasureParams FocusMeasureParams::from_yaml(YamlSection& section) {
  const FocusMeasureParams defaults;
  FocusMeasureParams p;
  p.kind = parse_focus_measure_kind(
      section.choice("measure", {"vwc", "lapm", "teng", "glva"}, focus_measure_kind_name(defaults.kind)));
  p.levels = section.get<int>("levels", defaults.levels, Range<int>{1, 2});
  const YAML::Node level = section.node()["first_level"];
  if (level && level.IsScalar() && level.Scalar() == "auto") {
    section.get<std::string>("first_level", "auto");  // read, so finish() counts it
    p.first_level_auto = true;
  } else {
    p.first_level = section.get<int>("first_level", defaults.first_level, Range<int>{1, FocusMeasureParams::kMaxFirstLevel});
  }
  p.window = section.get<int>("window", defaults.window, Range<int>{1, 1024});
  p.stride = section.get<int>("stride", defaults.stride, Range<int>{1, 64});
  p.wavelet = parse_wavelet(section.choice("wavelet", {"db1", "db2", "db3", "db4", "db5", "db6", "haar"},
                                           wavelet_name(defaults.wavelet)));
  p.level2_weight = section.get<double>("level2_weight", defaults.level2_weight, Range<double>{0.0, 100.0});
  if (const auto bad = problem(p)) section.fail(bad->first, bad->second);
  section.finish();
  return p;
}

void FocusMeasureParams::validate() const {
  if (first_level_auto)
    throw ConfigError("focus.first_level: auto must be resolved for the sweep before a measure is made");
  if (const auto bad = problem(*this)) throw ConfigError("focus." + bad->first + ": " + bad->second);
}

std::unique_ptr<FocusMeasure> make_focus_measure(const FocusMeasureParams& p) {
  p.validate();
  if (p.kind == FocusMeasureKind::vwc) return std::make_unique<VarianceOfWaveletCoefficients>(p);
  return std::make_unique<ClassicFocusMeasure>(p);
}

}  // namespace focusdepth
