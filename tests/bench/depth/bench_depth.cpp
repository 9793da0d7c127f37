// Streaming argmax + Heisenberg against the straightforward batch way, on the brief's reference size: a 320×240
// focus-measure map (VGA at stride 2) and 200 planes, one thread. Run with --benchmark_repetitions=N to get medians.
//
//   accumulate/*  per-frame cost of add() (counter per_frame_us), whole sweep per iteration
//   finish        the latency after the last frame: σ², refinement, threshold
//   baseline/*    store the stack (a copy per frame, as a receiver must), then argmax and σ² with OpenCV per-plane ops
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>
#include <vector>

#include <opencv2/core.hpp>

#include "depth/heisenberg/heisenberg_accumulator.hpp"

using namespace focusdepth;

namespace {

constexpr int kPlanes = 200;

// The goals are for one thread: keep OpenCV's own parallel_for out of both sides.
const bool kSingleThread = [] {
  cv::setNumThreads(0);
  return true;
}();
const cv::Size kSize(320, 240);

// Gaussian focus curves with random peaks and widths plus a little noise, one curve per cell.
const std::vector<cv::Mat>& stack() {
  static const std::vector<cv::Mat> s = [] {
    std::mt19937 rng(1);
    std::uniform_real_distribution<float> mu(1.0f, kPlanes), width(1.0f, 12.0f), amp(1.0f, 1000.0f), u(0.0f, 1.0f);
    cv::Mat m(kSize, CV_32F), w(kSize, CV_32F), a(kSize, CV_32F);
    for (int i = 0; i < kSize.area(); ++i) {
      m.at<float>(i) = mu(rng), w.at<float>(i) = width(rng), a.at<float>(i) = amp(rng);
    }
    std::vector<cv::Mat> out;
    for (int p = 1; p <= kPlanes; ++p) {
      cv::Mat fm(kSize, CV_32F);
      for (int i = 0; i < kSize.area(); ++i) {
        const float d = (p - m.at<float>(i)) / w.at<float>(i);
        fm.at<float>(i) = a.at<float>(i) * (std::exp(-0.5f * d * d) + 0.01f * u(rng));
      }
      out.push_back(fm);
    }
    return out;
  }();
  return s;
}

std::vector<int> order(int kind) {
  std::vector<int> o(kPlanes);
  std::iota(o.begin(), o.end(), 1);
  if (kind == 1) std::shuffle(o.begin(), o.end(), std::mt19937(3));
  if (kind == 2) {  // what 4 workers deliver: each frame at most 3 places from its slot
    std::mt19937 rng(4);
    for (std::size_t i = 0; i + 4 <= o.size(); i += 4) std::shuffle(o.begin() + long(i), o.begin() + long(i) + 4, rng);
  }
  return o;
}

std::vector<double> distances() {
  std::vector<double> d;
  for (int p = 0; p < kPlanes; ++p) d.push_back(1.0 / (2.0 - 1.9 * p / (kPlanes - 1)));  // 0.5 m .. 10 m, uniform dpt
  return d;
}

void per_frame_counter(benchmark::State& state) {
  state.counters["per_frame_us"] = benchmark::Counter(
      kPlanes * 1e-6, benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}

void BM_Accumulate(benchmark::State& state) {
  const auto& s = stack();
  const auto o = order(static_cast<int>(state.range(0)));
  HeisenbergAccumulator acc(kSize, kPlanes, distances());
  for (auto _ : state) {
    state.PauseTiming();
    acc.reset();
    state.ResumeTiming();
    for (int p : o) acc.add(p, s[static_cast<std::size_t>(p - 1)]);
    benchmark::DoNotOptimize(acc.planes_received());
  }
  per_frame_counter(state);
}
BENCHMARK(BM_Accumulate)->Name("accumulate/in_order")->Arg(0)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Accumulate)->Name("accumulate/jitter4")->Arg(2)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Accumulate)->Name("accumulate/shuffled")->Arg(1)->Unit(benchmark::kMillisecond);

// range(0): refine; range(1): reuse one DepthMap (as a service can) instead of a fresh one per sweep.
void BM_Finish(benchmark::State& state) {
  const auto& s = stack();
  HeisenbergAccumulator acc(kSize, kPlanes, distances());
  for (int p = 1; p <= kPlanes; ++p) acc.add(p, s[static_cast<std::size_t>(p - 1)]);
  const auto threshold = DepthThreshold::parse("variable:0.002,0.01");
  DepthMap kept;
  for (auto _ : state) {
    if (state.range(1) != 0) {
      acc.finish(threshold, state.range(0) != 0, kept);
      benchmark::DoNotOptimize(kept.coverage);
    } else {
      DepthMap d = acc.finish(threshold, state.range(0) != 0);
      benchmark::DoNotOptimize(d.coverage);
    }
  }
}
BENCHMARK(BM_Finish)->Name("finish/refined")->Args({1, 0})->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Finish)->Name("finish/refined_reuse")->Args({1, 1})->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Finish)->Name("finish/coarse_reuse")->Args({0, 1})->Unit(benchmark::kMillisecond);

// The straightforward way: keep every map, then two passes of whole-image OpenCV operations (argmax; then σ² of
// eq. 3.13 about it) — no refinement, so it does less than finish/refined.
DepthMap batch_baseline(const std::vector<cv::Mat>& kept) {
  cv::Mat max_fm(kSize, CV_32F, cv::Scalar(-1)), arg(kSize, CV_32F, cv::Scalar(0)), mask;
  for (int p = 1; p <= kPlanes; ++p) {
    const cv::Mat& fm = kept[static_cast<std::size_t>(p - 1)];
    cv::compare(fm, max_fm, mask, cv::CMP_GT);
    fm.copyTo(max_fm, mask);
    arg.setTo(p, mask);
  }
  cv::Mat num = cv::Mat::zeros(kSize, CV_32F), energy = cv::Mat::zeros(kSize, CV_32F);
  cv::Mat spread = cv::Mat::zeros(kSize, CV_32F), fm2, d, d2;
  for (int p = 1; p <= kPlanes; ++p) {
    const cv::Mat& fm = kept[static_cast<std::size_t>(p - 1)];
    cv::multiply(fm, fm, fm2);
    cv::subtract(arg, cv::Scalar(p), d);
    cv::multiply(d, d, d2);
    spread += d2;
    energy += fm2;
    cv::multiply(d2, fm2, d);
    num += d;
  }
  DepthMap out;
  cv::Mat den;
  cv::multiply(energy, spread, den);
  cv::divide(num, den, out.sigma2, kPlanes);
  out.depth = arg;
  return out;
}

void BM_BaselineAccumulate(benchmark::State& state) {
  const auto& s = stack();
  std::vector<cv::Mat> kept(kPlanes);
  for (auto _ : state) {
    for (int p = 1; p <= kPlanes; ++p) s[static_cast<std::size_t>(p - 1)].copyTo(kept[static_cast<std::size_t>(p - 1)]);
    benchmark::DoNotOptimize(kept.back().data);
  }
  per_frame_counter(state);
}
BENCHMARK(BM_BaselineAccumulate)->Name("baseline/accumulate")->Unit(benchmark::kMillisecond);

void BM_BaselineFinish(benchmark::State& state) {
  const auto& s = stack();
  for (auto _ : state) {
    DepthMap d = batch_baseline(s);
    benchmark::DoNotOptimize(d.sigma2.data);
  }
}
BENCHMARK(BM_BaselineFinish)->Name("baseline/finish")->Unit(benchmark::kMillisecond);

}  // namespace
