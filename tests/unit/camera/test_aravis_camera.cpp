// AravisCamera against Aravis' in-process fake camera ("Fake_1"): no network, no device. Only the Fake interface is
// enabled, so opening never runs GigE Vision discovery (which would broadcast on every interface).
#include "camera/aravis_camera.hpp"

#include <arv.h>
#include <gtest/gtest.h>

#include <thread>

namespace focusdepth {
namespace {

class AravisCameraFake : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    for (unsigned i = 0; i < arv_get_n_interfaces(); ++i) arv_disable_interface(arv_get_interface_id(i));
    arv_enable_interface("Fake");
  }
  static CameraSettings fake_settings() {
    CameraSettings s;
    s.device = "Fake_1";
    s.width = 320;
    s.height = 240;
    s.trigger = TriggerMode::free_run;  // the in-process fake ignores software triggers (docs/platform-notes.md)
    s.frame_rate_hz = 100.0;
    s.buffer_count = 4;
    s.exposure_us = 20000;  // the fake scales its pattern by 1 + gain + log10(exposure / 10 ms): 1 ms would be black
    return s;
  }
};

TEST_F(AravisCameraFake, StreamsFramesOfTheConfiguredSizeWithConsecutiveIds) {
  AravisCamera camera(fake_settings());
  const CameraInfo info = camera.info();
  EXPECT_EQ(info.width, 320);
  EXPECT_EQ(info.height, 240);
  EXPECT_EQ(info.pixel_format, "Mono8");
  camera.start();
  std::vector<GrabbedFrame> frames;
  for (int i = 0; i < 5; ++i) {
    auto f = camera.grab(std::chrono::milliseconds(2000));
    ASSERT_TRUE(f) << "frame " << i << " did not arrive";
    frames.push_back(std::move(*f));
  }
  for (const GrabbedFrame& f : frames) {
    EXPECT_EQ(f.width, 320u);
    EXPECT_EQ(f.height, 240u);
    // The fake reports a data size of 0; the driver must still deliver width × height bytes.
    ASSERT_EQ(f.pixels.size(), 320u * 240u);
    cv::Mat img = f.image();
    EXPECT_EQ(img.size(), cv::Size(320, 240));
  }
  // The fake's pattern is not constant: a blank frame would mean the bytes were never copied.
  double lo = 0, hi = 0;
  cv::minMaxLoc(frames[0].image(), &lo, &hi);
  EXPECT_LT(lo, hi);
  const StreamCounters c = camera.counters();
  EXPECT_EQ(c.grabbed, 5u);
  EXPECT_GE(c.completed, 5u);
  EXPECT_EQ(c.timeouts, 0u);
  EXPECT_EQ(c.incomplete, 0u);
  EXPECT_EQ(c.dropped, frames.back().frame_id - frames.front().frame_id - 4);  // the id span beyond 5 frames
  camera.stop();
  EXPECT_FALSE(camera.running());
  EXPECT_GE(camera.counters().completed, 5u);  // the stream's statistics outlive the stream
}

TEST_F(AravisCameraFake, GrabWithoutFramesTimesOutAndIsCounted) {
  CameraSettings s = fake_settings();
  s.frame_rate_hz = 1.0;  // one frame a second: a 20 ms grab right after the first frame finds none
  AravisCamera camera(s);
  camera.start();
  ASSERT_TRUE(camera.grab(std::chrono::milliseconds(3000)));
  EXPECT_FALSE(camera.grab(std::chrono::milliseconds(20)));
  EXPECT_EQ(camera.counters().timeouts, 1u);
}

TEST_F(AravisCameraFake, FlushedFramesAreNotCountedAsDropped) {
  CameraSettings s = fake_settings();
  s.frame_rate_hz = 50.0;
  AravisCamera camera(s);
  camera.start();
  ASSERT_TRUE(camera.grab(std::chrono::milliseconds(2000)));
  // Let frames pile up in the queue, throw them away, then take the next one.
  std::this_thread::sleep_for(std::chrono::milliseconds(60));  // ~3 frames: fewer than the 4 buffers
  const int flushed = camera.flush();
  EXPECT_GE(flushed, 1);
  const auto next = camera.grab(std::chrono::milliseconds(2000));
  ASSERT_TRUE(next);
  const StreamCounters c = camera.counters();
  EXPECT_EQ(c.flushed, static_cast<std::uint64_t>(flushed));
  EXPECT_EQ(next->dropped_before, 0u);  // the flushed ids were seen
  EXPECT_EQ(c.dropped, 0u);
}

TEST_F(AravisCameraFake, GrabBeforeStartIsAnError) {
  AravisCamera camera(fake_settings());
  EXPECT_THROW(camera.grab(std::chrono::milliseconds(10)), CameraError);
}

TEST_F(AravisCameraFake, UnknownDeviceNamesTheDevice) {
  CameraSettings s = fake_settings();
  s.device = "NoSuchCamera";
  try {
    AravisCamera camera(s);
    FAIL() << "opened a camera that does not exist";
  } catch (const CameraError& e) {
    EXPECT_NE(std::string(e.what()).find("camera NoSuchCamera"), std::string::npos) << e.what();
    EXPECT_EQ(e.exit_status(), kExitDeviceFault);  // the device is missing: not the configuration's fault
  }
}

TEST_F(AravisCameraFake, UnsupportedRegionIsRejected) {
  CameraSettings s = fake_settings();
  s.width = 16384;  // beyond the fake's 2048-pixel sensor
  try {
    AravisCamera camera(s);
    FAIL() << "a region beyond the sensor was taken";
  } catch (const CameraError& e) {
    EXPECT_EQ(e.kind(), CameraError::Kind::refused) << e.what();
    EXPECT_EQ(e.exit_status(), kExitBadInput);  // what the configuration asks of this camera, not a fault
  }
}

TEST_F(AravisCameraFake, AFeatureValueTheCameraLacksIsARefusalNotAFault) {
  CameraSettings s = fake_settings();
  s.pixel_format = PixelEncoding::mono12;  // the fake offers Mono8, Mono16 and Bayer: GenICam says "not an entry"
  try {
    AravisCamera camera(s);
    FAIL() << "the fake took Mono12";
  } catch (const CameraError& e) {
    EXPECT_EQ(e.exit_status(), kExitBadInput) << e.what();
  }
}

}  // namespace
}  // namespace focusdepth
