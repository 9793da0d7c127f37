// Focus-measure speed per VGA frame, single thread. Compare our VWC (levels 1+2) with a straightforward OpenCV
// implementation of the same measure in the same run:
//   bench_focus --benchmark_repetitions=15 --benchmark_report_aggregates_only=true
// BM_Vwc_L1L2 runs the path the CPU supports (AVX2+FMA where it has them), BM_Vwc_L1L2_baseline the baseline
// path (simd_path.hpp), in the same process.
#include <benchmark/benchmark.h>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "focus/focus_measure.hpp"
#include "focus/simd_path.hpp"

namespace focusdepth {
namespace {

cv::Mat vga_frame() {
  cv::RNG rng(7);
  cv::Mat noise(480, 640, CV_32F);
  rng.fill(noise, cv::RNG::UNIFORM, 0.0, 255.0);
  cv::Mat smooth, frame;
  cv::GaussianBlur(noise, smooth, cv::Size(0, 0), 1.5);
  cv::normalize(smooth, smooth, 0, 255, cv::NORM_MINMAX);
  smooth.convertTo(frame, CV_8U);
  return frame;
}

void run(benchmark::State& state, const FocusMeasureParams& p) {
  cv::setNumThreads(1);
  const cv::Mat frame = vga_frame();
  auto measure = make_focus_measure(p);
  cv::Mat fm;
  measure->compute(frame, fm);  // sizes the scratch once, as a worker does on its first frame
  for (auto _ : state) {
    measure->compute(frame, fm);
    benchmark::DoNotOptimize(fm.data);
  }
  state.SetLabel(std::to_string(fm.cols) + "x" + std::to_string(fm.rows) + " " + simd_path_name(active_simd_path()));
}

// The defaults (window, wavelet, stride 2) with the given kind, levels and stride.
FocusMeasureParams params(FocusMeasureKind kind, int levels = 2, int stride = 2) {
  FocusMeasureParams p;
  p.kind = kind;
  p.levels = levels;
  p.stride = stride;
  return p;
}

FocusMeasureParams with_wavelet(FocusMeasureParams p, Wavelet w) {
  p.wavelet = w;
  return p;
}

void BM_Vwc_L1L2(benchmark::State& s) { run(s, params(FocusMeasureKind::vwc)); }
void BM_Vwc_L1L2_baseline(benchmark::State& s) {
  force_simd_path(SimdPath::baseline);
  run(s, params(FocusMeasureKind::vwc));
  force_simd_path(std::nullopt);
}
void BM_Vwc_L1(benchmark::State& s) { run(s, params(FocusMeasureKind::vwc, 1)); }
void BM_Vwc_L1L2_db1(benchmark::State& s) { run(s, with_wavelet(params(FocusMeasureKind::vwc), Wavelet::db1)); }
void BM_Vwc_L1L2_db6(benchmark::State& s) { run(s, with_wavelet(params(FocusMeasureKind::vwc), Wavelet::db6)); }
void BM_Vwc_L1L2_stride1(benchmark::State& s) { run(s, params(FocusMeasureKind::vwc, 2, 1)); }
// A sparse sweep's measure (sweep_focus_level.hpp): levels 3-4 on the approximation of two dwt2 levels, window 32.
FocusMeasureParams sparse_sweep_params() {
  FocusMeasureParams p = params(FocusMeasureKind::vwc);
  p.first_level = 3;
  p.window = 32;
  return p;
}
void BM_Vwc_L3L4(benchmark::State& s) { run(s, sparse_sweep_params()); }
void BM_Lapm(benchmark::State& s) { run(s, params(FocusMeasureKind::lapm)); }
void BM_Teng(benchmark::State& s) { run(s, params(FocusMeasureKind::teng)); }
void BM_Glva(benchmark::State& s) { run(s, params(FocusMeasureKind::glva)); }

// The same VWC (default window and wavelet, levels 1+2, stride 2) the obvious way: full-resolution 2-D filters,
// then keep every second sample, box filters of the bands and of their squares, level 2 resized up and added.
class OpenCvVwc {
 public:
  explicit OpenCvVwc(const FocusMeasureParams& p) : window_(p.window), weight_(p.level2_weight) {
    const WaveletFilters f = wavelet_filters(p.wavelet);
    // pywt convolves (flips the filter); filter2D correlates, so flip the taps.
    cv::Mat lo(1, static_cast<int>(f.dec_lo.size()), CV_32F), hi(1, static_cast<int>(f.dec_hi.size()), CV_32F);
    for (int j = 0; j < lo.cols; ++j) {
      lo.at<float>(0, lo.cols - 1 - j) = static_cast<float>(f.dec_lo[j]);
      hi.at<float>(0, hi.cols - 1 - j) = static_cast<float>(f.dec_hi[j]);
    }
    kernels_[0] = lo.t() * lo;  // approx
    kernels_[1] = hi.t() * lo;  // horizontal
    kernels_[2] = lo.t() * hi;  // vertical
    kernels_[3] = hi.t() * hi;  // diagonal
  }
  void level(const cv::Mat& image, int k, cv::Mat& variance, cv::Mat& approx) {
    variance = cv::Mat::zeros((image.rows + 1) / 2, (image.cols + 1) / 2, CV_32F);
    for (int b = 0; b < 4; ++b) {
      cv::filter2D(image, full_, CV_32F, kernels_[b], cv::Point(-1, -1), 0, cv::BORDER_REFLECT);
      cv::resize(full_, band_, variance.size(), 0, 0, cv::INTER_NEAREST);
      if (b == 0) {
        band_.copyTo(approx);
        continue;
      }
      cv::boxFilter(band_, mean_, CV_32F, cv::Size(k, k), cv::Point(-1, -1), true, cv::BORDER_REFLECT);
      cv::boxFilter(band_.mul(band_), mean_sq_, CV_32F, cv::Size(k, k), cv::Point(-1, -1), true, cv::BORDER_REFLECT);
      variance += mean_sq_ - mean_.mul(mean_);
    }
  }
  void compute(const cv::Mat& frame, cv::Mat& fm) {
    frame.convertTo(gray_, CV_32F);
    level(gray_, window_ / 2, fm, approx1_);
    level(approx1_, window_ / 4, var2_, approx2_);
    cv::resize(var2_, up_, fm.size(), 0, 0, cv::INTER_LINEAR);
    cv::scaleAdd(up_, weight_, fm, fm);
  }

 private:
  int window_;
  double weight_;
  cv::Mat kernels_[4];
  cv::Mat gray_, full_, band_, mean_, mean_sq_, approx1_, approx2_, var2_, up_;
};

void BM_Vwc_L1L2_OpenCvReference(benchmark::State& state) {
  cv::setNumThreads(1);
  const cv::Mat frame = vga_frame();
  OpenCvVwc reference(params(FocusMeasureKind::vwc));
  cv::Mat fm;
  reference.compute(frame, fm);
  for (auto _ : state) {
    reference.compute(frame, fm);
    benchmark::DoNotOptimize(fm.data);
  }
  state.SetLabel(std::to_string(fm.cols) + "x" + std::to_string(fm.rows));
}

BENCHMARK(BM_Vwc_L1L2)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Vwc_L1L2_baseline)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Vwc_L1L2_OpenCvReference)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Vwc_L1)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Vwc_L1L2_db1)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Vwc_L1L2_db6)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Vwc_L1L2_stride1)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Vwc_L3L4)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Lapm)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Teng)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Glva)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace focusdepth
