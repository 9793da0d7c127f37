// How fast a 640×480 frame renders (the fake camera renders live, one frame per focal plane).
#include <benchmark/benchmark.h>

#include "optics/focal_sweep_plan.hpp"
#include "sim/defocus_blur.hpp"
#include "sim/defocus_psf.hpp"
#include "sim/sweep_renderer.hpp"

using namespace focusdepth;

namespace {

const std::string kScenes = std::string(FOCUSDEPTH_SOURCE_DIR) + "/deploy/scenes/";

// One frame per iteration, cycling through the 40 planes of the depth-of-field-stepped sweep.
void render_sweep(benchmark::State& state, const std::string& scene_file, bool moving,
                  PsfShape psf = PsfShape::gaussian, bool breathing = false) {
  Scene scene = Scene::load(kScenes + scene_file);
  scene.psf.shape = psf;
  scene.breathing = breathing;
  const SweepRenderer renderer(std::move(scene));
  const auto plan = FocalSweepPlan::depth_of_field_stepped(renderer.optics(), 0.5, 10.0);
  std::size_t k = 0;
  for (auto _ : state) {
    const FocalPlane& p = plan.planes[k % plan.size()];
    const double t = moving ? 0.001 * static_cast<double>(k % 1000) : 0.0;
    benchmark::DoNotOptimize(renderer.render(p.distance_m, k, t));
    ++k;
  }
}

void BM_RenderThreeObjects(benchmark::State& state) { render_sweep(state, "three_objects.yaml", false); }
void BM_RenderCheckerboard(benchmark::State& state) { render_sweep(state, "checkerboard.yaml", false); }
void BM_RenderApproachingObstacle(benchmark::State& state) { render_sweep(state, "approaching_obstacle.yaml", true); }
// The same sweep with the other PSF shapes (their kernels by DFT beyond 17 px) and with focus breathing.
void BM_RenderCheckerboardPillbox(benchmark::State& state) {
  render_sweep(state, "checkerboard.yaml", false, PsfShape::pillbox);
}
void BM_RenderCheckerboardPillboxGaussian(benchmark::State& state) {
  render_sweep(state, "checkerboard.yaml", false, PsfShape::pillbox_gaussian);
}
void BM_RenderThreeObjectsPillboxGaussian(benchmark::State& state) {
  render_sweep(state, "three_objects.yaml", false, PsfShape::pillbox_gaussian);
}
void BM_RenderCheckerboardBreathing(benchmark::State& state) {
  render_sweep(state, "checkerboard.yaml", false, PsfShape::gaussian, true);
}

void BM_PillboxBlur(benchmark::State& state) {
  cv::Mat src(480 + 200, 640 + 200, CV_32FC2);
  cv::randu(src, 0.0, 1.0);
  cv::Mat dst;
  const DefocusPsf psf{PsfShape::pillbox_gaussian, nullptr};
  const double radius = static_cast<double>(state.range(0));
  for (auto _ : state) {
    defocus_psf_blur(src, dst, psf, radius, 0.8, cv::Rect(100, 100, 640, 480));
    benchmark::DoNotOptimize(dst.data);
  }
}

void BM_DefocusBlur(benchmark::State& state) {
  cv::Mat src(480 + 200, 640 + 200, CV_32FC2);
  cv::randu(src, 0.0, 1.0);
  cv::Mat dst;
  const double sigma = static_cast<double>(state.range(0));
  for (auto _ : state) {
    defocus_blur(src, dst, sigma, cv::Rect(100, 100, 640, 480));
    benchmark::DoNotOptimize(dst.data);
  }
}

}  // namespace

BENCHMARK(BM_RenderThreeObjects)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_RenderCheckerboard)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_RenderApproachingObstacle)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_RenderCheckerboardPillbox)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_RenderCheckerboardPillboxGaussian)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_RenderThreeObjectsPillboxGaussian)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_RenderCheckerboardBreathing)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_PillboxBlur)->Arg(1)->Arg(4)->Arg(8)->Arg(32)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_DefocusBlur)->Arg(1)->Arg(4)->Arg(8)->Arg(32)->Unit(benchmark::kMillisecond);
