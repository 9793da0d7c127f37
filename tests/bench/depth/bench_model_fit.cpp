// Speed of the few-frame depth methods (issue 4): one per-pixel model fit on one core, and a 320×240 map from a
// 10-frame depth-of-field-stepped sweep on 2 threads (goal < 50 ms, to keep pace with a 10-frame sweep at 751 fps
// once pipelined; issue 12: <= 15 ms), the projected solver (default) against the full 4-parameter path and the
// closed-form log-parabola baseline, in the same run (the threads are FocusCurveFitOptions::threads):
//   bench_depth --benchmark_filter='FitOneCurve|Map' --benchmark_repetitions=5 --benchmark_report_aggregates_only
#include <benchmark/benchmark.h>

#include <opencv2/core/utility.hpp>

#include <random>
#include <string>
#include <vector>

#include "depth/gauss/gauss_accumulator.hpp"
#include "depth/model/model_fit_accumulator.hpp"
#include "optics/focal_sweep_plan.hpp"

using namespace focusdepth;

namespace {

std::vector<double> frames(int n) {
  return FocalSweepPlan::depth_of_field_stepped(TwoLensOptics(), 0.5, 10.0).subsampled(n).distances_m();
}
std::vector<double> ten_frames() { return frames(10); }

// A 320×240 sweep: 70 % of the cells see a surface at a random depth of the sweep (the normal model plus 2 % noise),
// 30 % are untextured noise, as a road scene's sky and tarmac.
std::vector<cv::Mat> synthetic_sweep(const std::vector<double>& planes, FocusCurveKernel kernel) {
  const FocusCurveModel model(BlurProfile::from_optics(TwoLensOptics()), kernel);
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> u(0.11, 1.9), w(1.0, 4.0), pick(0, 1);
  std::normal_distribution<double> noise(0.0, 0.02);
  const cv::Size size(320, 240);
  std::vector<cv::Mat> maps(planes.size());
  for (auto& m : maps) m.create(size, CV_32F);
  for (int y = 0; y < size.height; ++y) {
    for (int x = 0; x < size.width; ++x) {
      const bool textured = pick(rng) < 0.7;
      const FocusCurveParams p{u(rng), w(rng), textured ? 1.0 : 0.0, 0.3};
      for (std::size_t k = 0; k < planes.size(); ++k) {
        maps[k].at<float>(y, x) = static_cast<float>(std::max(0.0, model.evaluate(1.0 / planes[k], p) + noise(rng)));
      }
    }
  }
  return maps;
}

// Fits 4096 cells' curves of the synthetic sweep one at a time with `o` and reports the share accepted and the
// mean solver iterations; `label` names the variant.
void fit_curves(benchmark::State& state, const FocusCurveFitOptions& o, const std::string& label) {
  const auto planes = ten_frames();
  const FocusCurveFitter fitter(TwoLensOptics(), planes, o);
  const auto maps = synthetic_sweep(planes, o.kernel);
  std::vector<std::vector<double>> curves(4096, std::vector<double>(planes.size()));
  for (std::size_t i = 0; i < curves.size(); ++i) {
    for (std::size_t k = 0; k < planes.size(); ++k) curves[i][k] = maps[k].at<float>(static_cast<int>(i / 320), static_cast<int>(i % 320));
  }
  std::size_t i = 0, accepted = 0, iterations = 0;
  for (auto _ : state) {
    const FocusCurveFit f = fitter.fit(curves[i++ % curves.size()]);
    accepted += f.accepted;
    iterations += static_cast<std::size_t>(f.iterations);
    benchmark::DoNotOptimize(f);
  }
  state.SetLabel(label);
  state.counters["accepted"] = static_cast<double>(accepted) / static_cast<double>(state.iterations());
  state.counters["lm_iterations"] = static_cast<double>(iterations) / static_cast<double>(state.iterations());
}

void BM_FitOneCurve(benchmark::State& state) {
  FocusCurveFitOptions o;
  o.kernel = static_cast<FocusCurveKernel>(state.range(0));
  fit_curves(state, o, focus_curve_kernel_name(o.kernel));
}
BENCHMARK(BM_FitOneCurve)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

// The same curves with the width known (the second pass's shared width; 2.5 px, the middle of the curves' 1–4 px):
// full = TinySolver over (u, w fixed, a, b) with a second start, projected = variable projection + polish.
void BM_FitOneCurveFixedWidth(benchmark::State& state) {
  FocusCurveFitOptions o;
  o.kernel = static_cast<FocusCurveKernel>(state.range(0));
  o.solver = static_cast<FocusCurveSolver>(state.range(1));
  o.fixed_width_px = 2.5;
  fit_curves(state, o, focus_curve_kernel_name(o.kernel) + (o.solver == FocusCurveSolver::projected ? ", projected" : ", full"));
}
BENCHMARK(BM_FitOneCurveFixedWidth)->Args({0, 0})->Args({0, 1})->Args({1, 0})->Args({1, 1})
    ->Unit(benchmark::kMicrosecond);

void model_map(benchmark::State& state, bool fast_paths, int num_frames = 10) {
  const auto kernel = static_cast<FocusCurveKernel>(state.range(0));
  const auto solver = static_cast<FocusCurveSolver>(state.range(2));
  cv::setNumThreads(static_cast<int>(state.range(1)));
  const auto planes = frames(num_frames);
  const auto maps = synthetic_sweep(planes, kernel);
  FocusCurveFitOptions o;
  o.kernel = kernel;
  o.solver = solver;
  o.threads = static_cast<int>(state.range(1));  // model.threads (capped by OpenCV's count, set above)
  o.fast_paths = fast_paths;
  ModelFitAccumulator acc(maps[0].size(), static_cast<int>(planes.size()), planes, TwoLensOptics(), o);
  for (std::size_t k = 0; k < maps.size(); ++k) acc.add(static_cast<int>(k + 1), maps[k]);
  for (auto _ : state) {
    const DepthMap m = acc.finish(DepthThreshold{});
    benchmark::DoNotOptimize(m.coverage);
    state.counters["coverage"] = m.coverage;
  }
  state.SetLabel(focus_curve_kernel_name(kernel) + ", " + std::to_string(state.range(1)) + " threads, " +
                 (solver == FocusCurveSolver::projected ? "projected" : "full") + (fast_paths ? "" : ", reference"));
  cv::setNumThreads(0);  // bench_depth.cpp's benchmarks in this binary run single-threaded
}

void BM_ModelMap320x240(benchmark::State& state) { model_map(state, true); }
// Args: kernel (0 normal, 1 lognormal), threads, solver (0 projected = the default, 1 full = the reference path).
BENCHMARK(BM_ModelMap320x240)
    ->Args({0, 2, 0})
    ->Args({1, 2, 0})
    ->Args({1, 1, 0})
    ->Args({0, 2, 1})
    ->Args({1, 2, 1})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

// The same maps on the reference path (FocusCurveFitOptions::fast_paths off: one curve at a time, the exact
// pre-screen for each), which the fast paths give bit for bit: their gain in the same run.
void BM_ModelMapReference320x240(benchmark::State& state) { model_map(state, false); }
BENCHMARK(BM_ModelMapReference320x240)->Args({1, 2, 0})->Args({1, 1, 0})->Unit(benchmark::kMillisecond)->UseRealTime();

// 30 planes of the same sweep (issue 12's other case). Args as above, then 1 fast paths / 0 the reference path.
void BM_ModelMap30Planes320x240(benchmark::State& state) { model_map(state, state.range(3) != 0, 30); }
BENCHMARK(BM_ModelMap30Planes320x240)
    ->Args({1, 2, 0, 1})
    ->Args({1, 2, 0, 0})
    ->Args({1, 1, 0, 1})
    ->Args({1, 1, 0, 0})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

void BM_GaussMap320x240(benchmark::State& state) {
  const auto planes = ten_frames();
  const auto maps = synthetic_sweep(planes, FocusCurveKernel::normal);
  GaussAccumulator acc(maps[0].size(), static_cast<int>(planes.size()), planes);
  for (auto _ : state) {
    acc.reset();
    for (std::size_t k = 0; k < maps.size(); ++k) acc.add(static_cast<int>(k + 1), maps[k]);
    const DepthMap m = acc.finish(DepthThreshold{});
    benchmark::DoNotOptimize(m.coverage);
  }
}
BENCHMARK(BM_GaussMap320x240)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
