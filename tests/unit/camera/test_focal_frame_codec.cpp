#include "camera/focal_frame_codec.hpp"

#include <focusdepth.h>
#include <gtest/gtest.h>

#include "camera/frame_decoder.hpp"
#include "config/config_error.hpp"

namespace focusdepth {
namespace {

TEST(FocalFrameCodec, EncodingsMapToTheIdlEnumeratorsOfTheSameName) {
  EXPECT_EQ(wire_encoding(PixelEncoding::mono8), static_cast<std::uint8_t>(msg::MONO8));
  EXPECT_EQ(wire_encoding(PixelEncoding::mono16), static_cast<std::uint8_t>(msg::MONO16));
  EXPECT_EQ(wire_encoding(PixelEncoding::mono32f), static_cast<std::uint8_t>(msg::MONO32F));
  for (std::uint8_t v : {std::uint8_t(msg::MONO8), std::uint8_t(msg::MONO16), std::uint8_t(msg::MONO32F)}) {
    EXPECT_EQ(wire_encoding(from_wire_encoding(v)), v);
  }
  EXPECT_THROW(wire_encoding(PixelEncoding::bayer_rg8), InputError);
  EXPECT_THROW(from_wire_encoding(200), InputError);
}

TEST(FocalFrameCodec, ImagesRoundTripThroughASample) {
  cv::Mat img16(3, 5, CV_16UC1);
  cv::randu(img16, 0, 65535);
  msg::FocalFrame f;
  set_focal_frame_pixels(f, img16);
  EXPECT_EQ(f.width(), 5u);
  EXPECT_EQ(f.height(), 3u);
  EXPECT_EQ(f.pixels().size(), 30u);
  cv::Mat back = decode_focal_frame(f);
  ASSERT_EQ(back.type(), CV_16UC1);
  EXPECT_EQ(cv::norm(back, img16, cv::NORM_INF), 0.0);
  // A non-continuous ROI is packed row by row.
  cv::Mat big(10, 10, CV_8UC1);
  cv::randu(big, 0, 255);
  cv::Mat roi = big(cv::Rect(2, 3, 4, 5));
  set_focal_frame_pixels(f, roi);
  EXPECT_EQ(cv::norm(decode_focal_frame(f), roi, cv::NORM_INF), 0.0);
}

TEST(FocalFrameCodec, MalformedSamplesNameSweepAndPlane) {
  msg::FocalFrame f;
  f.sweep_id(7);
  f.plane_index(12);
  f.width(640);
  f.height(480);
  f.encoding(static_cast<std::uint8_t>(msg::MONO8));
  f.pixels(std::vector<std::uint8_t>(1000));
  try {
    decode_focal_frame(f);
    FAIL() << "accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()),
              "FocalFrame sweep 7 plane 12: frame: 1000 bytes of pixels, but 640x480 MONO8 needs 307200");
  }
  f.encoding(9);
  EXPECT_THROW(decode_focal_frame(f), InputError);
}

TEST(FocalFrameCodec, ImagesOverTheIdlBoundAreRefused) {
  msg::FocalFrame f;
  EXPECT_THROW(set_focal_frame_pixels(f, cv::Mat(1024, 1281, CV_8UC1, cv::Scalar(0))), InputError);
  EXPECT_NO_THROW(set_focal_frame_pixels(f, cv::Mat(1024, 1280, CV_8UC1, cv::Scalar(0))));
  // The restated bound agrees with the generated type: the maximum sample is the pixels plus a small header.
  const std::size_t max_sample = msg::FocalFrame::getMaxCdrSerializedSize();
  EXPECT_GT(max_sample, focal_frame_max_bytes());
  EXPECT_LT(max_sample, focal_frame_max_bytes() + 256);
  EXPECT_THROW(set_focal_frame_pixels(f, cv::Mat(2, 2, CV_8UC3)), InputError);
}

}  // namespace
}  // namespace focusdepth
