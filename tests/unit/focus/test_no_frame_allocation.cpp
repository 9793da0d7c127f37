// The focus measure allocates nothing per frame once its scratch is sized (a 751 frames/s camera leaves no time for
// the allocator, and a worker that allocates per frame fragments its heap). Counted by replacing the global
// operator new of this test binary: cv::Mat's buffers are counted too, as every allocation of a cv::Mat creates its
// UMatData with operator new.
#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include <atomic>
#include <cstdlib>
#include <new>
#include <string>

#include "focus/focus_measure.hpp"
#include "focus/simd_path.hpp"

namespace {
std::atomic<long> g_allocations{0};
}

void* operator new(std::size_t n) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(n == 0 ? 1 : n)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n) { return operator new(n); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }

namespace focusdepth {
namespace {

cv::Mat frame(int seed, int depth) {
  cv::RNG rng(seed);
  cv::Mat noise(120, 160, CV_32F), img;
  rng.fill(noise, cv::RNG::UNIFORM, 0.0, 255.0);
  cv::GaussianBlur(noise, img, cv::Size(0, 0), 1.0);
  img.convertTo(img, depth);
  return img;
}

// As services/focus_measure runs it: one measure, one output Mat reused, frame after frame (different content).
long allocations_per_frames(const FocusMeasureParams& p, int depth) {
  const cv::Mat frames[] = {frame(1, depth), frame(2, depth), frame(3, depth)};
  auto measure = make_focus_measure(p);
  cv::Mat fm;
  measure->compute(frames[0], fm);  // the first frame sizes the scratch
  const long before = g_allocations.load();
  for (int i = 1; i < 10; ++i) measure->compute(frames[i % 3], fm);
  return g_allocations.load() - before;
}

TEST(FocusMeasure, AllocatesNothingPerFrameAfterTheFirst) {
  // The counter must see allocations at all, or zero below would prove nothing.
  const long probe = g_allocations.load();
  auto first = make_focus_measure(FocusMeasureParams{});
  cv::Mat fm;
  first->compute(frame(1, CV_8U), fm);
  ASSERT_GT(g_allocations.load() - probe, 0);

  for (SimdPath path : {SimdPath::baseline, SimdPath::avx2}) {
    force_simd_path(path);
    // Not teng: cv::Sobel builds its filter engine on the heap at every call (26 allocations a VGA frame).
    for (FocusMeasureKind kind : {FocusMeasureKind::vwc, FocusMeasureKind::lapm, FocusMeasureKind::glva})
      for (int stride : {1, 2, 3})
        for (int depth : {CV_8U, CV_16U, CV_32F}) {
          FocusMeasureParams p;
          p.kind = kind;
          p.stride = stride;
          SCOPED_TRACE(focus_measure_kind_name(kind) + " stride " + std::to_string(stride) + " depth " +
                       std::to_string(depth) + " " + simd_path_name(active_simd_path()));
          EXPECT_EQ(allocations_per_frames(p, depth), 0);
        }
    FocusMeasureParams levels1;
    levels1.levels = 1;
    EXPECT_EQ(allocations_per_frames(levels1, CV_8U), 0);
    FocusMeasureParams sparse;  // a sparse sweep's levels 3-4
    sparse.first_level = 3;
    sparse.window = 32;
    EXPECT_EQ(allocations_per_frames(sparse, CV_8U), 0);
  }
  force_simd_path(std::nullopt);
}

}  // namespace
}  // namespace focusdepth
