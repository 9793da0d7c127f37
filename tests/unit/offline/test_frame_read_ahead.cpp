// FrameReadAhead: `focusdepth depth`'s decode-ahead thread.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <stdexcept>
#include <string>
#include <thread>

#include "config/config_error.hpp"
#include "offline/frame_read_ahead.hpp"

using namespace focusdepth;

namespace {

// Frames whose single pixel is the plane number; load counts the loads begun and fails at plane bad (0 = never).
struct CountingFrames {
  std::atomic<int> loads{0};
  int bad = 0;
  FrameSource source() {
    return {[this](int plane) {
              ++loads;
              if (plane == bad) throw InputError("frame_" + std::to_string(plane) + ".png: cannot decode");
              return cv::Mat(1, 1, CV_8U, cv::Scalar(plane));
            },
            [](int plane) { return "frame_" + std::to_string(plane) + ".png"; }};
  }
};

}  // namespace

TEST(FrameReadAhead, GivesEveryFrameInPlaneOrderAndHoldsAtMostAhead) {
  CountingFrames frames;
  const FrameSource wrapped = frames.source();
  FrameReadAhead ahead(wrapped, 12, 2);
  const FrameSource source = ahead.source();
  EXPECT_EQ(source.name(3), "frame_3.png");
  for (int plane = 1; plane <= 12; ++plane) {
    // Give the loader time to run ahead as far as it may: taken plane − 1 frames, 2 held.
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
    EXPECT_LE(frames.loads.load(), std::min(12, plane - 1 + 2)) << "plane " << plane;
    EXPECT_EQ(source.load(plane).at<std::uint8_t>(0, 0), plane);
  }
  EXPECT_EQ(frames.loads.load(), 12);
  EXPECT_THROW(source.load(13), std::logic_error);
}

TEST(FrameReadAhead, ABadFrameIsReportedAtItsPlaneAndNothingAfterItIsLoaded) {
  CountingFrames frames;
  frames.bad = 4;
  const FrameSource wrapped = frames.source();
  FrameReadAhead ahead(wrapped, 10, 2);
  const FrameSource source = ahead.source();
  for (int plane = 1; plane <= 3; ++plane) EXPECT_EQ(source.load(plane).at<std::uint8_t>(0, 0), plane);
  try {
    source.load(4);
    FAIL() << "plane 4 should throw";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "frame_4.png: cannot decode");
  }
  EXPECT_EQ(frames.loads.load(), 4);
  EXPECT_THROW(source.load(5), std::logic_error);  // past the failure: an error, not a wait for ever
}

TEST(FrameReadAhead, PlanesOutOfOrderAreRefusedAndAnAbandonedRunStops) {
  CountingFrames frames;
  const FrameSource wrapped = frames.source();
  {
    FrameReadAhead ahead(wrapped, 100, 2);
    EXPECT_THROW(ahead.source().load(2), std::logic_error);
    EXPECT_EQ(ahead.source().load(1).at<std::uint8_t>(0, 0), 1);
  }  // destroyed with 99 planes untaken: the loader stops instead of loading them
  EXPECT_LE(frames.loads.load(), 4);
}
