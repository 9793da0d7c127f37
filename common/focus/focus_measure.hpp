#pragma once
// Per-pixel focus measures: how much in-focus detail a frame has around each output-grid point. The depth stage takes
// the argmax over a sweep, so only the ordering of one pixel's values across frames matters, never their scale.
#include <opencv2/core.hpp>

#include <memory>
#include <string>

#include "config/yaml_section.hpp"
#include "focus/wavelet.hpp"

namespace focusdepth {

enum class FocusMeasureKind {
  vwc,   // Variance of Wavelet Coefficients, eqs. 2.11–2.13, levels 1 (+2, §3.2.2)
  lapm,  // modified Laplacian, mean of |I*[-1 2 -1]| + |I*[-1 2 -1]^T| over the window (Pertuz et al. 2013)
  teng,  // Tenengrad, mean of Sobel Gx^2 + Gy^2 over the window (Pertuz et al. 2013)
  glva,  // gray-level variance over the window (Pertuz et al. 2013)
};
FocusMeasureKind parse_focus_measure_kind(const std::string& name);  // "vwc" | "lapm" | "teng" | "glva"
std::string focus_measure_kind_name(FocusMeasureKind kind);

struct FocusMeasureParams {
  FocusMeasureKind kind = FocusMeasureKind::vwc;
  int levels = 2;  // VWC: 1 or 2 decomposition levels
  // VWC: the wavelet level the measure starts at (1..4); its `levels` are first_level .. first_level + levels − 1.
  // Each level up halves the frequencies the measure sees and so doubles the blur at which the focus response
  // falls: levels 1–2 fall to half at ~1 px of blur, levels 3–4 at ~3 px. A sweep whose planes are several pixels
  // of blur apart (the model's 10-frame sweeps: ~8 px) needs the wider response, so that more than one plane sees
  // each surface's peak (thesis §3.3.4: the fit needs the curve's shape, not one sample of it).
  int first_level = 1;
  static constexpr int kMaxFirstLevel = 4;
  // `first_level: auto` in a `focus:` block: the level is the sweep's to choose (focus_measure resolves it from the
  // deployment's sweep plan, sweep_focus_level.hpp). A measure is never made from an unresolved auto (validate).
  bool first_level_auto = false;
  // Sliding window side in full-resolution pixels. VWC uses window/2^L band samples on level L (window/2 on level 1,
  // window/4 on level 2), each at least 2 (so window >= 2^(L+1) for the deepest level L).
  int window = 12;
  // Output grid step in full-resolution pixels. Output cell (r, c) covers pixels [r*stride, (r+1)*stride) and the
  // measure is taken at its centre; size = ceil(H/stride) x ceil(W/stride). 2 is VWC's own grid (the level-1 bands:
  // 320x240 for VGA), which holds all the resolution it has; stride 1 interpolates that grid bilinearly.
  int stride = 2;
  Wavelet wavelet = Wavelet::db3;
  // VWC: weight of the level-2 variance added to level 1's (see variance_of_wavelet_coefficients.hpp).
  double level2_weight = 0.25;
  // The defaults (vwc, 2 levels, window 12, db3, weight 0.25) were chosen on the seven HCI14 focal stacks (argmax vs
  // ground truth: mean correlation 0.879, RMSE 4.52 frames; a 9x9 sum-modified-Laplacian gets 0.864 and 4.85). The
  // neighbours (db2..db6, window 8..14, weight 0.125..0.5) are within 0.005 in correlation: a plateau, not a spike.

  // The `focus:` block: keys measure, levels, first_level (1-4 or auto), window, stride, wavelet (and
  // level2_weight); range-checked; finish().
  static FocusMeasureParams from_yaml(YamlSection& section);
  // VWC: the smallest window its deepest level can use (2x2 band samples there): 2^(first_level + levels).
  int min_vwc_window() const { return 2 << (first_level + levels - 1); }
  // Throws ConfigError if the fields do not make a valid operator (e.g. a window smaller than VWC's levels need).
  void validate() const;
};

// One operator, reusable across frames; not thread-safe (it owns scratch buffers so frames allocate nothing).
class FocusMeasure {
 public:
  virtual ~FocusMeasure() = default;
  virtual cv::Size output_size(cv::Size frame) const = 0;
  // frame: single channel CV_8U, CV_16U or CV_32F (any scale); fm: CV_32F of output_size(frame.size()), >= 0.
  // Throws InputError for an empty frame, more than one channel, another depth, a frame smaller than the window, or
  // (CV_32F) non-finite pixels.
  virtual void compute(const cv::Mat& frame, cv::Mat& fm) = 0;
};

std::unique_ptr<FocusMeasure> make_focus_measure(const FocusMeasureParams& p);

}  // namespace focusdepth
