// Every frame touched once, nothing allocated per frame: after a warm-up, the hot paths of the pipeline allocate
// nothing for each further frame (counted by counting_allocator.cpp, which sees malloc and operator new).
//  - focus_measure: the received bytes decoded (decode_frame: a view for MONO8/MONO16) and the VWC focus measure of
//    a 640×480 frame (levels 1+2, stride 2, the deployment's) into the worker's reused map;
//  - depth_fit: each plane of a sweep folded by DepthFitCore::on_measure (Heisenberg, planes in order), between the
//    sweep's first plane (which makes its estimator) and its last (which finishes the map); and each plane of a
//    model fit's sweep received into a buffer the core handed back (SweepResult::spare_maps) and handed over to it.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "camera/frame_decoder.hpp"
#include "counting_allocator.hpp"
#include "depth_fit/depth_fit_core.hpp"
#include "focus_measure/focus_measure_core.hpp"

namespace focusdepth {
namespace {

using testing::CountAllocations;

constexpr int kWarmUp = 3;
constexpr int kFrames = 24;

// Frames of different texture each (the measure must not get away with a cached answer).
std::vector<cv::Mat> textured_frames(int type, int count) {
  std::vector<cv::Mat> frames;
  cv::RNG rng(12345);
  for (int k = 0; k < count; ++k) {
    cv::Mat f(480, 640, type);
    rng.fill(f, cv::RNG::UNIFORM, 0, type == CV_8U ? 255 : 4095);
    frames.push_back(f);
  }
  return frames;
}

TEST(CountingAllocator, SeesOperatorNewAndOpenCvBuffers) {
  CountAllocations vector_count;
  std::vector<int> v(1000, 1);
  EXPECT_GE(vector_count.count(), 1u);
  CountAllocations mat_count;
  cv::Mat m(100, 100, CV_32F);
  EXPECT_GE(mat_count.count(), 1u);
  EXPECT_EQ(v[999] + static_cast<int>(m.total()), 10001);
}

void expect_decode_and_measure_allocate_nothing(PixelEncoding encoding, int type) {
  const std::vector<cv::Mat> frames = textured_frames(type, 4);
  FocusWorkerCore core{FocusMeasureParams{}};
  cv::Mat fm;  // the worker's map, reused frame after frame
  const std::string label = "sweep 1 plane 1";
  const auto measure = [&](int k) {
    const cv::Mat& f = frames[static_cast<std::size_t>(k) % frames.size()];
    const cv::Mat image = decode_frame(encoding, 640, 480, f.data, f.total() * f.elemSize());
    ASSERT_EQ(image.data, f.data) << "decode_frame copied the frame";
    ASSERT_FALSE(core.process(image, label, fm).has_value());
  };
  for (int k = 0; k < kWarmUp; ++k) measure(k);
  const CountAllocations count;
  for (int k = 0; k < kFrames; ++k) measure(k);
  const std::size_t allocations = count.count();
  EXPECT_EQ(allocations, 0u) << allocations << " allocations in " << kFrames << " frames after the warm-up";
  EXPECT_EQ(core.counters().processed, static_cast<std::uint64_t>(kWarmUp + kFrames));
  EXPECT_EQ(fm.size(), cv::Size(320, 240));
}

TEST(HotPathAllocations, DecodeAndVwcOfMono8FrameAllocateNothing) {
  expect_decode_and_measure_allocate_nothing(PixelEncoding::mono8, CV_8U);
}

TEST(HotPathAllocations, DecodeAndVwcOfMono16FrameAllocateNothing) {
  expect_decode_and_measure_allocate_nothing(PixelEncoding::mono16, CV_16U);
}

// One sweep of `planes` 320×240 maps through the core; returns the allocations of planes 2..planes−1.
std::size_t fold_sweep(DepthFitCore& core, std::uint32_t id, const std::vector<cv::Mat>& maps) {
  const int planes = static_cast<int>(maps.size());
  std::vector<double> distances;
  for (int i = 0; i < planes; ++i) distances.push_back(1.0 + 0.5 * i);
  const auto now = DepthFitCore::Clock::now();
  EXPECT_TRUE(core.on_sweep_info(SweepPlanInfo{id, planes, distances}, now).empty());
  PlaneMeasure m;
  m.sweep_id = id;
  m.stride = 2;
  std::size_t middle = 0;
  for (int p = 1; p <= planes; ++p) {
    m.plane_index = p;
    m.fm = maps[static_cast<std::size_t>(p - 1)];
    m.frame_stamp_ns = static_cast<std::uint64_t>(p);
    const bool counted = p > 1 && p < planes;
    const CountAllocations count;
    std::vector<SweepResult> out = core.on_measure(m, now);
    if (counted) middle += count.count();
    EXPECT_EQ(out.size(), p == planes ? 1u : 0u) << "plane " << p;
    if (!out.empty()) {
      EXPECT_TRUE(out.front().complete);
    }
  }
  return middle;
}

TEST(HotPathAllocations, DepthFitFoldsEachPlaneWithoutAllocating) {
  std::vector<cv::Mat> maps;
  cv::RNG rng(7);
  for (int p = 0; p < 30; ++p) {
    cv::Mat fm(240, 320, CV_32F);
    rng.fill(fm, cv::RNG::UNIFORM, 0.0, 1.0);
    maps.push_back(fm);
  }
  DepthFitConfig config;
  config.method = DepthMethod::heisenberg;
  DepthFitCore core(config);
  fold_sweep(core, 1, maps);  // warm-up
  for (std::uint32_t id = 2; id <= 4; ++id) {
    const std::size_t allocations = fold_sweep(core, id, maps);
    EXPECT_EQ(allocations, 0u) << "sweep " << id << ": " << allocations << " allocations in planes 2..29";
  }
  EXPECT_EQ(core.counters().sweeps_complete, 4u);
}

// The model fit keeps every map of its sweep: handed over (on_measure of an rvalue), the buffer itself is kept, not
// a copy, and comes back in SweepResult::spare_maps when the sweep finishes, for the next sweep's measures to be
// received into (as the node does with plane_measure_from_sample): no allocation per plane once warm.
TEST(HotPathAllocations, DepthFitModelKeepsEachHandedOverMapWithoutAllocating) {
  constexpr int kPlanes = 30;
  std::vector<cv::Mat> maps;
  cv::RNG rng(7);
  for (int p = 0; p < kPlanes; ++p) {
    cv::Mat fm(240, 320, CV_32F);
    rng.fill(fm, cv::RNG::UNIFORM, 0.0, 1.0);
    maps.push_back(fm);
  }
  DepthFitConfig config;
  config.method = DepthMethod::model;
  config.optics = OpticsParams{};
  DepthFitCore core(config);
  std::vector<double> distances;
  for (int i = 0; i < kPlanes; ++i) distances.push_back(1.0 + 0.5 * i);
  const auto now = DepthFitCore::Clock::now();
  std::vector<cv::Mat> spare;
  for (std::uint32_t id = 1; id <= 3; ++id) {
    ASSERT_TRUE(core.on_sweep_info(SweepPlanInfo{id, kPlanes, distances}, now).empty());
    std::vector<const void*> handed;
    handed.reserve(kPlanes);
    std::size_t middle = 0;
    for (int p = 1; p <= kPlanes; ++p) {
      const bool counted = id > 1 && p > 1 && p < kPlanes;
      const CountAllocations count;
      PlaneMeasure m;
      m.sweep_id = id;
      m.plane_index = p;
      m.stride = 2;
      if (!spare.empty()) {
        m.fm = std::move(spare.back());
        spare.pop_back();
      }
      maps[static_cast<std::size_t>(p - 1)].copyTo(m.fm);  // "received" into the recycled buffer
      handed.push_back(m.fm.data);
      std::vector<SweepResult> out = core.on_measure(std::move(m), now);
      if (counted) middle += count.count();
      ASSERT_EQ(out.size(), p == kPlanes ? 1u : 0u) << "plane " << p;
      if (!out.empty()) {
        EXPECT_TRUE(out.front().complete);
        spare = std::move(out.front().spare_maps);
      }
    }
    if (id > 1) {
      EXPECT_EQ(middle, 0u) << "sweep " << id << ": " << middle << " allocations in planes 2..29";
    }
    std::vector<const void*> back;
    for (const cv::Mat& b : spare) back.push_back(b.data);
    std::sort(handed.begin(), handed.end());
    std::sort(back.begin(), back.end());
    EXPECT_EQ(back, handed) << "sweep " << id << ": the maps handed back are not the buffers handed over";
  }
  EXPECT_EQ(core.counters().sweeps_complete, 3u);
  EXPECT_EQ(core.counters().sweeps_by_method[static_cast<int>(DepthMethod::model)], 3u);
}

}  // namespace
}  // namespace focusdepth
