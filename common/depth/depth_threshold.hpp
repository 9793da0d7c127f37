#pragma once
// Which pixels keep their depth: the Heisenberg rejection of thesis §3.2.1 (a noise curve is spread out over the
// sweep, a focused surface is localised) with a fixed or a depth-dependent (§3.2.3) bound on σ².
//
// σ² here is always the NORMALISED uncertainty of HeisenbergAccumulator (N · eq. 3.13, a flat curve gives 1), so a
// threshold means the same for a 40-plane and a 200-plane sweep.
//
// "auto" derives the acceptance from each cell's curve instead of a bound on σ². Why: σ² is measured in plane
// index, so a true peak's σ² depends on how many planes its response spans — 40 at 8 m on a 5 cm sweep, two at
// 1 m — and that width changes with the aperture, the PSF and the blur floor; the same fixed bound keeps 96 % of a
// board on one optics and nothing on another (README, "Robustness"). auto asks two questions that are ratios, so
// gain, exposure, optics, PSF and plane spacing cancel:
//   1. Is there a peak above the floor? max ≥ kAutoMinPeakToFloor × the curve's minimum (its most defocused value,
//      the noise floor of that cell). A variance measure of a textureless cell varies by tens of percent over the
//      sweep; a focused surface rises many times above its defocused floor.
//   2. Is it ONE compact peak? On the diopter axis (PeakMoments: the curve relative to its maximum to the 8th
//      power, spacing-weighted) a single peak of any width and shape has spread ≈ 0.3–0.4 × its width (flat top
//      0.29, Gaussian 0.40); noise spreads its mass over the sweep, and the defocus spread of an edge into a flat
//      region has a bump on each side of the focus, both of which give a spread of several widths. Accept ≤
//      kAutoMaxSpreadRatio anywhere in the sweep, with room above a Gaussian for noise on the peak;
//   3. or ≤ kAutoMaxSpreadRatioInside when its centroid is at least kAutoInsideWidths widths from either end of the
//      sweep. A real surface whose cell mixes depths (a slope, a leaf's edge before the background: the structure
//      scene) has a lumpy top of spread 0.6–1, with a depth as good as the compact peaks'; the edge spread that
//      spread 0.6–1 also lets in (the flat inside of a board's square at 1 m) puts its larger bump against the far
//      end, where 5 cm planes are 0.0005 diopters apart: a bump a few planes wide hugging the end (~1 width from it),
//      which no surface in focus there makes (a surface at 9.6 m is ~0.05 diopters, ~90 planes, wide). Both bounds
//      are ratios of lengths on the same axis, so the rule stays free of spacing and optics.
// The constants were chosen on all of gaussian, pillbox and pillbox_gaussian PSFs × two optics (eval --psf
// --optics) and the structure scene at once and checked on a second noise seed; the figures are in the README.
#include <algorithm>
#include <cmath>
#include <string>

#include "depth/peak_moments.hpp"

namespace focusdepth {

class YamlSection;

// The automatic rule's constants (see above). kAutoMaxSpreadRatio: 0.5 loses coverage (the objects at 4 m on
// optics B fall below the thesis's), 0.7 lets edge spread through anywhere (pillbox, 1 m: 3.8 % error).
// kAutoMaxSpreadRatioInside: 1.0 keeps 79–91 % of the structure scene at 3.0–4.6 % error on both PSFs × optics
// (0.6: 51–74 %); 1.2 keeps 2–3 points more at 0.1–0.2 points more error. kAutoInsideWidths: 2 and 3 widths keep the
// same cells; 5 starts dropping real peaks (B, pillbox_gaussian: structure 88.8 → 86.9 %); without the condition
// (0.8 anywhere) the board at 1 m reads 12 % (pillbox) from far-end bumps.
inline constexpr double kAutoMinPeakToFloor = 4.0;
inline constexpr double kAutoMaxSpreadRatio = 0.6;
inline constexpr double kAutoMaxSpreadRatioInside = 1.0;
inline constexpr double kAutoInsideWidths = 3.0;
inline constexpr double kAutoSigma2Only = 0.3;  // DepthThreshold::for_sigma2_only()

struct DepthThreshold {
  enum class Kind { none, fixed, variable, automatic } kind = Kind::none;
  double value = 0;             // fixed: accept σ² <= value
  double slope = 0, shift = 0;  // variable: accept σ² <= slope * depth + shift (depth in the map's units)

  // "none" | "fixed:V" | "variable:A,B" | "auto" (V, A, B decimal numbers, V >= 0). Throws InputError quoting the
  // spec.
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
      case Kind::automatic: return !std::isnan(sigma2);  // decided by accepts_peak() where the curve's peak is known
    }
    return false;
  }

  // The automatic rule (Kind::automatic) on one cell's curve: its maximum, its floor (the curve's minimum), its
  // peak moments and half the length of the sweep's axis they are centred on. Every test is a ratio, so gain,
  // exposure, optics and the sweep's spacing cancel.
  static bool accepts_peak(double max, double floor, const PeakMoments& peak, double half_span) {
    if (!(max > 0 && max >= kAutoMinPeakToFloor * std::max(floor, 0.0))) return false;
    const double spread = peak.spread_ratio();
    return spread <= kAutoMaxSpreadRatio ||
           (spread <= kAutoMaxSpreadRatioInside && peak.widths_from_end(half_span) >= kAutoInsideWidths);
  }

  // What a method that sees only σ² and depth (the model's and gauss's pre-selection) applies: this threshold, or
  // for auto the σ² bound kAutoSigma2Only. Their sweeps have 5–40 planes, too few samples for the peak moments to
  // say much, and that bound is what the deployment ran them with before auto existed.
  DepthThreshold for_sigma2_only() const {
    if (kind != Kind::automatic) return *this;
    DepthThreshold t;
    t.kind = Kind::fixed;
    t.value = kAutoSigma2Only;
    return t;
  }

  // The spec again, in the form parse() reads (round-trips).
  std::string to_string() const;
};

}  // namespace focusdepth
