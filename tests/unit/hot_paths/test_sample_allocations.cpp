// The received samples' side of the hot paths: a FocalFrame decoded in place (a view into the sample's pixels) and a
// FocusMeasure turned into the PlaneMeasure depth_fit's node recycles (its map buffer reused) allocate nothing.
#include <gtest/gtest.h>

#include <cstdint>

#include <focusdepth.h>

#include <opencv2/core.hpp>

#include "camera/focal_frame_codec.hpp"
#include "counting_allocator.hpp"
#include "depth_fit/depth_fit_inputs.hpp"

namespace focusdepth {
namespace {

using testing::CountAllocations;

TEST(SampleAllocations, FocalFrameDecodesInPlace) {
  cv::Mat image(480, 640, CV_8U);
  cv::randu(image, 0, 255);
  msg::FocalFrame frame;
  set_focal_frame_pixels(frame, image);
  frame.sweep_id(12);
  frame.plane_index(30);
  const CountAllocations count;
  for (int k = 0; k < 24; ++k) {
    const cv::Mat decoded = decode_focal_frame(frame);
    ASSERT_EQ(decoded.data, frame.pixels().data());
  }
  EXPECT_EQ(count.count(), 0u);
}

TEST(SampleAllocations, FocusMeasureIntoARecycledPlaneMeasure) {
  msg::FocusMeasure m;
  m.sweep_id(12);
  m.width(320);
  m.height(240);
  m.stride(2);
  m.values().assign(320 * 240, 0.5f);
  PlaneMeasure pm;
  plane_measure_from_sample(m, pm);  // the first takes a buffer
  const uchar* buffer = pm.fm.data;
  const CountAllocations count;
  for (std::uint32_t plane = 1; plane <= 24; ++plane) {
    m.plane_index(plane);
    m.values()[plane] = static_cast<float>(plane);
    plane_measure_from_sample(m, pm);
    ASSERT_EQ(pm.plane_index, static_cast<int>(plane));
    ASSERT_EQ(pm.fm.at<float>(0, static_cast<int>(plane)), static_cast<float>(plane));
  }
  EXPECT_EQ(count.count(), 0u);
  EXPECT_EQ(pm.fm.data, buffer) << "the map was reallocated";
  EXPECT_EQ(pm.fm.size(), cv::Size(320, 240));
}

}  // namespace
}  // namespace focusdepth
