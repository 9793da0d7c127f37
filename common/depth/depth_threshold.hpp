#pragma once
// Which pixels keep their depth: the Heisenberg rejection of thesis §3.2.1 (a noise curve is spread out over the
// sweep, a focused surface is localised) with a fixed or a depth-dependent (§3.2.3) bound on σ².
//
// σ² here is always the NORMALISED uncertainty of HeisenbergAccumulator (N · eq. 3.13, a flat curve gives 1), so a
// threshold means the same for a 40-plane and a 200-plane sweep.
#include <cmath>
#include <string>

namespace focusdepth {

class YamlSection;

struct DepthThreshold {
  enum class Kind { none, fixed, variable } kind = Kind::none;
  double value = 0;             // fixed: accept σ² <= value
  double slope = 0, shift = 0;  // variable: accept σ² <= slope * depth + shift (depth in the map's units)

  // "none" | "fixed:V" | "variable:A,B" (V, A, B decimal numbers, V >= 0). Throws InputError quoting the spec.
  static DepthThreshold parse(const std::string& spec);
  // The spec string at `key` of a config section (absent → `fallback`); a bad spec throws ConfigError naming the
  // file, line and key.
  static DepthThreshold from_yaml(YamlSection& section, const std::string& key = "threshold",
                                  const std::string& fallback = "none");

  // True when a pixel with this σ² and depth keeps its depth. A NaN σ² or depth is never accepted.
  // Inline: finish() asks once per cell.
  bool accepts(double sigma2, double depth) const {
    if (std::isnan(depth)) return false;
    switch (kind) {
      case Kind::none:
        return !std::isnan(sigma2);
      case Kind::fixed:
        return sigma2 <= value;
      case Kind::variable:
        return sigma2 <= slope * depth + shift;  // §3.2.3: far surfaces are less localised, so allow more
    }
    return false;
  }

  // The spec again, in the form parse() reads (round-trips).
  std::string to_string() const;
};

}  // namespace focusdepth
