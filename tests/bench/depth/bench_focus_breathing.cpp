// The focus-breathing resample's cost per frame (focus_breathing.hpp) beside the VWC measure it follows, in the
// same run, single thread, VGA at the default stride 2 (a 320x240 measure) and at stride 1:
//   bench_depth --benchmark_filter='Breathing|Vwc' --benchmark_repetitions=15 --benchmark_report_aggregates_only=true
// BM_BreathingFrame is the full-resolution frame's resample, paid only when an all-in-focus image is kept.
#include <benchmark/benchmark.h>

#include <opencv2/core.hpp>
#include <opencv2/core/utility.hpp>

#include "depth/focus_breathing.hpp"
#include "focus/focus_measure.hpp"
#include "optics/focal_sweep_plan.hpp"

namespace focusdepth {
namespace {

const cv::Size kVga(640, 480);

cv::Mat vga_frame() {
  cv::Mat frame(kVga, CV_8U);
  cv::RNG(7).fill(frame, cv::RNG::UNIFORM, 0, 256);
  return frame;
}

OpticsParams breathing_optics() {
  OpticsParams p;
  p.lens_separation_mm = 100.0;  // README optics B
  p.breathing = true;
  return p;
}

FocusMeasureParams vwc(int stride) {
  FocusMeasureParams p;
  p.stride = stride;
  return p;
}

void BM_VwcMeasure(benchmark::State& state) {
  cv::setNumThreads(1);
  const cv::Mat frame = vga_frame();
  auto measure = make_focus_measure(vwc(static_cast<int>(state.range(0))));
  cv::Mat fm;
  measure->compute(frame, fm);
  for (auto _ : state) {
    measure->compute(frame, fm);
    benchmark::DoNotOptimize(fm.data);
  }
  state.SetLabel(std::to_string(fm.cols) + "x" + std::to_string(fm.rows));
}

// The sweep's last plane (the largest scale, ~1.18): every plane but the first costs the same.
void BM_BreathingMeasure(benchmark::State& state) {
  cv::setNumThreads(1);
  const int stride = static_cast<int>(state.range(0));
  const auto planes = FocalSweepPlan::uniform_diopters(TwoLensOptics(breathing_optics()), 0.5, 10.0, 40).distances_m();
  cv::Mat fm;
  make_focus_measure(vwc(stride))->compute(vga_frame(), fm);
  FocusBreathingCorrection c(breathing_optics(), planes, fm.size(), stride, kVga);
  const int last = static_cast<int>(planes.size());
  c.measure(last, fm);  // sizes the buffer once, as the first resampled plane does
  for (auto _ : state) benchmark::DoNotOptimize(c.measure(last, fm).data);
  state.SetLabel(std::to_string(fm.cols) + "x" + std::to_string(fm.rows) + " scale " + std::to_string(c.scale(last)));
}

void BM_BreathingFrame(benchmark::State& state) {
  cv::setNumThreads(1);
  const auto planes = FocalSweepPlan::uniform_diopters(TwoLensOptics(breathing_optics()), 0.5, 10.0, 40).distances_m();
  const cv::Mat frame = vga_frame();
  FocusBreathingCorrection c(breathing_optics(), planes, cv::Size(320, 240), 2, kVga);
  c.frame(40, frame);
  for (auto _ : state) benchmark::DoNotOptimize(c.frame(40, frame).data);
}

BENCHMARK(BM_VwcMeasure)->Arg(2)->Arg(1)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_BreathingMeasure)->Arg(2)->Arg(1)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_BreathingFrame)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace focusdepth
