// depth_fit's share of the pipeline's latency: folding one plane's focus measure into its sweep, and finishing
// the sweep into a DepthMap, at the VGA focus-measure grid (320×240, stride 2).
#include <benchmark/benchmark.h>

#include <cmath>
#include <string>

#include "depth_fit/depth_fit_core.hpp"
#include "focus/focus_measure.hpp"
#include "optics/focal_sweep_plan.hpp"
#include "sim/sweep_renderer.hpp"

namespace focusdepth {
namespace {

constexpr int kPlanes = 30;

std::vector<PlaneMeasure> sweep_measures(std::uint32_t id, cv::Size size) {
  std::vector<PlaneMeasure> out;
  cv::RNG rng(7);
  for (int p = 1; p <= kPlanes; ++p) {
    PlaneMeasure m;
    m.sweep_id = id;
    m.plane_index = p;
    m.fm = cv::Mat(size, CV_32F);
    rng.fill(m.fm, cv::RNG::UNIFORM, 0.0f, 1.0f);
    m.fm += static_cast<float>(std::exp(-0.1 * (p - 12) * (p - 12)));
    out.push_back(std::move(m));
  }
  return out;
}

std::vector<double> distances() {
  std::vector<double> d;
  for (int p = 1; p <= kPlanes; ++p) d.push_back(0.5 + 0.3 * p);
  return d;
}

// A whole sweep in plane order: kPlanes measures folded, then the map; reported per sweep.
void BM_DepthFitSweep(benchmark::State& state) {
  DepthFitConfig c;
  DepthFitCore core(c);
  const auto base = sweep_measures(0, {320, 240});
  std::uint32_t id = 1;
  const DepthFitCore::Clock::time_point t0{};
  for (auto _ : state) {
    core.on_sweep_info({id, kPlanes, distances()}, t0);
    for (const PlaneMeasure& m : base) {
      PlaneMeasure x = m;
      x.sweep_id = id;
      auto done = core.on_measure(x, t0);
      benchmark::DoNotOptimize(done);
    }
    ++id;
  }
  state.counters["planes/s"] = benchmark::Counter(static_cast<double>(state.iterations()) * kPlanes,
                                                  benchmark::Counter::kIsRate);
}
BENCHMARK(BM_DepthFitSweep)->Unit(benchmark::kMillisecond);

// Only the last plane and the finish: what stands between the last FocusMeasure and the DepthMap. Arg: the
// DepthMethod (0 heisenberg, 1 model, 2 gauss); no threshold, so every cell is fitted (model's worst case), or with
// a second arg 1 the deployment's threshold auto (deploy/config/local.yaml); the third: depth_fit.threads.
void BM_DepthFitLastPlane(benchmark::State& state) {
  DepthFitConfig c;
  c.method = static_cast<DepthMethod>(state.range(0));
  if (state.range(1) != 0) c.threshold = DepthThreshold::parse("auto");
  c.threads = static_cast<int>(state.range(2));
  c.optics = OpticsParams{};
  DepthFitCore core(c);
  const auto base = sweep_measures(0, {320, 240});
  std::uint32_t id = 1;
  const DepthFitCore::Clock::time_point t0{};
  for (auto _ : state) {
    state.PauseTiming();
    core.on_sweep_info({id, kPlanes, distances()}, t0);
    for (int i = 0; i + 1 < kPlanes; ++i) {
      PlaneMeasure x = base[static_cast<std::size_t>(i)];
      x.sweep_id = id;
      core.on_measure(x, t0);
    }
    PlaneMeasure last = base.back();
    last.sweep_id = id;
    state.ResumeTiming();
    auto done = core.on_measure(last, t0);
    benchmark::DoNotOptimize(done);
    ++id;
  }
}
BENCHMARK(BM_DepthFitLastPlane)
    ->Args({0, 0, 2})
    ->Args({1, 0, 2})
    ->Args({2, 0, 2})
    ->Args({0, 1, 1})
    ->Args({0, 1, 2})
    ->Unit(benchmark::kMillisecond);

// A real scene's sweep as the pipeline benchmark replays it (tests/bench/pipeline/run_throughput.sh: three_objects,
// 30 depth-of-field-stepped 640×480 frames, the deployment's VWC measure at stride 2, so 320×240 maps), with the
// deployment's threshold (auto) and model options: the finish that stands between the last FocusMeasure and the
// DepthMap in that run, where most cells are rejected before a fit. Arg: the DepthMethod.
struct SceneSweep {
  std::vector<PlaneMeasure> measures;
  std::vector<double> distances;
  OpticsParams optics;
};
const SceneSweep& three_objects_sweep() {
  static const SceneSweep sweep = [] {
    SceneSweep s;
    const SweepRenderer renderer(Scene::load(std::string(FOCUSDEPTH_SOURCE_DIR) + "/deploy/scenes/three_objects.yaml"));
    s.optics = renderer.optics().params();
    const FocalSweepPlan plan =
        FocalSweepPlan::depth_of_field_stepped(renderer.optics(), 0.5, 10.0).subsampled(kPlanes);
    const auto measure = make_focus_measure(FocusMeasureParams{});
    for (const auto& p : plan.planes) {
      PlaneMeasure m;
      m.plane_index = p.index;
      m.stride = 2;
      measure->compute(renderer.render(p.distance_m, static_cast<std::uint64_t>(p.index)), m.fm);
      s.distances.push_back(p.distance_m);
      s.measures.push_back(std::move(m));
    }
    return s;
  }();
  return sweep;
}

void BM_DepthFitSceneLastPlane(benchmark::State& state) {
  const SceneSweep& sweep = three_objects_sweep();
  DepthFitConfig c;
  c.method = static_cast<DepthMethod>(state.range(0));
  c.optics = sweep.optics;
  c.threshold = DepthThreshold::parse("auto");
  DepthFitCore core(c);
  std::uint32_t id = 1;
  const DepthFitCore::Clock::time_point t0{};
  double coverage = 0;
  for (auto _ : state) {
    state.PauseTiming();
    core.on_sweep_info({id, kPlanes, sweep.distances}, t0);
    for (int i = 0; i + 1 < kPlanes; ++i) {
      PlaneMeasure x = sweep.measures[static_cast<std::size_t>(i)];
      x.sweep_id = id;
      core.on_measure(x, t0);
    }
    PlaneMeasure last = sweep.measures.back();
    last.sweep_id = id;
    state.ResumeTiming();
    auto done = core.on_measure(last, t0);
    if (!done.empty()) coverage = done.front().map.coverage;
    benchmark::DoNotOptimize(done);
    ++id;
  }
  state.counters["coverage"] = coverage;
}
BENCHMARK(BM_DepthFitSceneLastPlane)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace focusdepth
