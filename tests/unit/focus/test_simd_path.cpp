// Every SIMD path of VWC (simd_path.hpp) against a reference written from the definitions alone, in double: pywt's
// dwt2 as its formula, eqs. 2.11–2.13 evaluated literally per window, bilinear resampling as output_grid.hpp defines
// it; and the AVX2 path (FMA) against the baseline path, the reference implementation, within 1e-5 of the measure's
// maximum (the scale: VWC grows with the square of the pixel values, so a MONO16 frame's measure is ~1e5 times an
// 8-bit one's).
#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <optional>
#include <string>
#include <vector>

#include "focus/dwt2.hpp"
#include "focus/focus_measure.hpp"
#include "focus/simd_path.hpp"
#include "vwc_reference.hpp"

namespace focusdepth {
namespace {

using reference::reference_native;
using reference::reference_resample;

cv::Mat texture(cv::Size size, int seed, int depth) {
  cv::RNG rng(seed);
  cv::Mat noise(size, CV_32F), img;
  rng.fill(noise, cv::RNG::UNIFORM, 0.0, 255.0);
  cv::GaussianBlur(noise, img, cv::Size(0, 0), 0.7);
  if (depth == CV_32F) return img;
  cv::Mat out;
  img.convertTo(out, depth, depth == CV_16U ? 257.0 : 1.0);  // MONO16: the whole 16-bit range
  return out;
}

// Uniform noise, every pixel independent: the most detail (and the largest sums) a frame can have.
cv::Mat random_frame(cv::Size size, int seed, int depth) {
  cv::RNG rng(seed);
  cv::Mat frame(size, depth);
  rng.fill(frame, cv::RNG::UNIFORM, 0, depth == CV_16U ? 65536 : 256);
  return frame;
}

// Max |a - b| over the largest value of b: the paths' difference on the measure's own scale.
double relative_difference(const cv::Mat& a, const cv::Mat& b) {
  double b_max = 0;
  cv::minMaxLoc(b, nullptr, &b_max);
  return cv::norm(a, b, cv::NORM_INF) / b_max;
}

std::vector<SimdPath> supported_paths() {
  std::vector<SimdPath> paths{SimdPath::baseline};
  if (simd_path_supported(SimdPath::avx2)) paths.push_back(SimdPath::avx2);
  return paths;
}

class ForcedPath {  // restores the automatic choice even when an assertion fails
 public:
  explicit ForcedPath(SimdPath p) { force_simd_path(p); }
  ~ForcedPath() { force_simd_path(std::nullopt); }
};

TEST(SimdPath, ForcingSelectsThePathAndUnsupportedFallsBack) {
  {
    ForcedPath f(SimdPath::baseline);
    EXPECT_EQ(active_simd_path(), SimdPath::baseline);
  }
  {
    ForcedPath f(SimdPath::avx2);
    EXPECT_EQ(active_simd_path(), simd_path_supported(SimdPath::avx2) ? SimdPath::avx2 : SimdPath::baseline);
  }
}

// The path the CPU picks (AVX2 with FMA where it has them), against the forced baseline path, the reference: VGA and
// odd-sized random MONO8 and MONO16 frames, the default measure and its stride-1, one-level and sparse-sweep forms.
TEST(SimdPath, DispatchedPathMatchesTheBaselineOnRandomFrames) {
  const SimdPath dispatched = active_simd_path();
  std::cout << "dispatched path: " << simd_path_name(dispatched) << '\n';
  const cv::Size sizes[] = {{640, 480}, {641, 479}, {97, 73}, {33, 47}};
  int seed = 0;
  for (const cv::Size size : sizes)
    for (int depth : {CV_8U, CV_16U}) {
      const cv::Mat frame = random_frame(size, ++seed, depth);
      FocusMeasureParams stride1, one_level, sparse;
      stride1.stride = 1;
      one_level.levels = 1;
      sparse.first_level = 3;
      sparse.window = 32;
      for (const FocusMeasureParams& p : {FocusMeasureParams{}, stride1, one_level, sparse}) {
        if (p.window > std::min(size.width, size.height)) continue;
        SCOPED_TRACE("size " + std::to_string(size.width) + "x" + std::to_string(size.height) + " depth " +
                     std::to_string(depth) + " stride " + std::to_string(p.stride) + " levels " +
                     std::to_string(p.levels) + " first_level " + std::to_string(p.first_level));
        cv::Mat fast, baseline;
        make_focus_measure(p)->compute(frame, fast);
        {
          ForcedPath forced(SimdPath::baseline);
          ASSERT_EQ(active_simd_path(), SimdPath::baseline);
          make_focus_measure(p)->compute(frame, baseline);
        }
        ASSERT_EQ(active_simd_path(), dispatched);  // the override is gone again
        ASSERT_EQ(fast.size(), baseline.size());
        EXPECT_LE(relative_difference(fast, baseline), 1e-5);
        if (dispatched == SimdPath::baseline) {
          EXPECT_EQ(cv::norm(fast, baseline, cv::NORM_INF), 0.0);
        }
      }
    }
}

// Every combination the module accepts, on frames of odd and even sizes: levels 1-2, first_level 1-4, the smallest
// window and larger odd/even ones, strides 1-3, every wavelet, 8-bit, 16-bit and float pixels.
TEST(SimdPath, EveryPathMatchesTheReferenceOnEveryConfiguration) {
  const std::vector<SimdPath> paths = supported_paths();
  std::cout << "paths tested:";
  for (SimdPath p : paths) std::cout << ' ' << simd_path_name(p);
  std::cout << '\n';
  const cv::Size sizes[] = {{37, 29}, {40, 34}, {33, 48}, {70, 67}};
  int checked = 0;
  for (int s = 0; s < 4; ++s) {
    const int depths[] = {CV_32F, CV_8U, CV_16U, CV_8U};
    const cv::Mat frame = texture(sizes[s], 10 + s, depths[s]);
    for (Wavelet w : {Wavelet::db1, Wavelet::db2, Wavelet::db3, Wavelet::db4, Wavelet::db5, Wavelet::db6})
      for (int levels : {1, 2})
        for (int first = 1; first <= FocusMeasureParams::kMaxFirstLevel; ++first) {
          FocusMeasureParams p;
          p.levels = levels;
          p.first_level = first;
          p.wavelet = w;
          const int min_window = p.min_vwc_window();
          for (int window : {min_window, min_window + 5, 2 * min_window + 2}) {
            if (window > std::min(frame.rows, frame.cols)) continue;
            p.window = window;
            const cv::Mat native = reference_native(frame, p);
            const double step = 1 << first;
            for (int stride : {1, 2, 3}) {
              p.stride = stride;
              const cv::Size out((frame.cols + stride - 1) / stride, (frame.rows + stride - 1) / stride);
              const cv::Mat ref = reference_resample(native, out, step, (step - 1) / 2, stride);
              double ref_max = 0;
              cv::minMaxLoc(ref, nullptr, &ref_max);
              cv::Mat baseline_fm;
              for (SimdPath path : paths) {
                SCOPED_TRACE(std::string(simd_path_name(path)) + " " + wavelet_name(w) + " size " +
                             std::to_string(frame.cols) + "x" + std::to_string(frame.rows) + " levels " +
                             std::to_string(levels) + " first_level " + std::to_string(first) + " window " +
                             std::to_string(window) + " stride " + std::to_string(stride));
                ForcedPath forced(path);
                auto m = make_focus_measure(p);
                cv::Mat fm;
                m->compute(frame, fm);
                ASSERT_EQ(fm.size(), out);
                cv::Mat fm64;
                fm.convertTo(fm64, CV_64F);
                EXPECT_LT(cv::norm(fm64, ref, cv::NORM_INF) / ref_max, 1e-5);
                if (baseline_fm.empty()) {
                  baseline_fm = fm;  // paths[0]
                } else {
                  EXPECT_LE(cv::norm(fm, baseline_fm, cv::NORM_INF) / ref_max, 1e-5) << "paths differ";
                }
                ++checked;
              }
            }
          }
        }
  }
  EXPECT_GT(checked, 500);
}

}  // namespace
}  // namespace focusdepth
