#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "../error_of.hpp"
#include "config/config_error.hpp"
#include "io/float_tiff.hpp"
#include "io/frame_io.hpp"
#include "io_test_util.hpp"

using namespace focusdepth;
using focusdepth::testing::TempDir;

namespace {
cv::Mat ramp(int type, double scale) {
  cv::Mat m(6, 9, CV_32F);
  for (int r = 0; r < m.rows; ++r)
    for (int c = 0; c < m.cols; ++c) m.at<float>(r, c) = static_cast<float>((r * m.cols + c) * scale);
  cv::Mat out;
  m.convertTo(out, type);
  return out;
}
using test::error_of;
}  // namespace

TEST(LoadFrameGray, EightBitGrayIsReturnedUnchanged) {
  TempDir d;
  const cv::Mat g = ramp(CV_8U, 4.0);
  cv::imwrite(d / "g.png", g);
  const cv::Mat back = load_frame_gray(d / "g.png");
  ASSERT_EQ(back.type(), CV_8UC1);
  EXPECT_EQ(cv::norm(back, g, cv::NORM_INF), 0.0);
}

TEST(LoadFrameGray, SixteenBitStaysSixteenBit) {
  TempDir d;
  const cv::Mat g = ramp(CV_16U, 1000.0);
  cv::imwrite(d / "g16.png", g);
  cv::imwrite(d / "g16.tiff", g);
  for (const char* n : {"g16.png", "g16.tiff"}) {
    const cv::Mat back = load_frame_gray(d / n);
    ASSERT_EQ(back.type(), CV_16UC1) << n;
    EXPECT_EQ(cv::norm(back, g, cv::NORM_INF), 0.0) << n;
  }
}

TEST(LoadFrameGray, ColourBecomesLuminance) {
  TempDir d;
  cv::Mat bgr(5, 7, CV_8UC3);
  cv::randu(bgr, 0, 255);
  cv::imwrite(d / "c.png", bgr);
  cv::Mat expected;
  cv::cvtColor(bgr, expected, cv::COLOR_BGR2GRAY);
  const cv::Mat back = load_frame_gray(d / "c.png");
  ASSERT_EQ(back.type(), CV_8UC1);
  EXPECT_EQ(cv::norm(back, expected, cv::NORM_INF), 0.0);

  cv::Mat bgr16;
  bgr.convertTo(bgr16, CV_16U, 250.0);
  cv::imwrite(d / "c16.png", bgr16);
  EXPECT_EQ(load_frame_gray(d / "c16.png").type(), CV_16UC1);
}

TEST(LoadFrameGray, MissingUnreadableAndUnsupportedFilesNameTheFile) {
  TempDir d;
  EXPECT_NE(error_of([&] { load_frame_gray(d / "none.png"); }).find("none.png: frame file does not exist"),
            std::string::npos);
  focusdepth::testing::write_text(d / "junk.png", "this is not a png");
  EXPECT_NE(error_of([&] { load_frame_gray(d / "junk.png"); }).find("junk.png: cannot decode"), std::string::npos);
  cv::imwrite(d / "f.tiff", ramp(CV_32F, 0.5));
  EXPECT_NE(error_of([&] { load_frame_gray(d / "f.tiff"); }).find("f.tiff: unsupported pixel depth"),
            std::string::npos);
}

TEST(FrameSizeCheck, NamesTheFirstDifferingFrameAndBothSizes) {
  FrameSizeCheck check;
  check.check(cv::Mat(480, 640, CV_8U), "frame_001.png");
  check.check(cv::Mat(480, 640, CV_8U), "frame_002.png");
  const std::string m = error_of([&] { check.check(cv::Mat(240, 320, CV_8U), "frame_003.png"); });
  EXPECT_NE(m.find("frame_003.png"), std::string::npos) << m;
  EXPECT_NE(m.find("320×240"), std::string::npos) << m;
  EXPECT_NE(m.find("640×480"), std::string::npos) << m;
  EXPECT_NE(m.find("frame_001.png"), std::string::npos) << m;
  EXPECT_EQ(*check.size(), cv::Size(640, 480));
}

TEST(FloatTiff, RoundTripKeepsNaNAndValues) {
  TempDir d;
  cv::Mat m = ramp(CV_32F, 0.125);
  m.at<float>(2, 3) = std::numeric_limits<float>::quiet_NaN();
  write_float_tiff(d / "depth.tiff", m);
  const cv::Mat back = read_float_tiff(d / "depth.tiff");
  ASSERT_EQ(back.type(), CV_32FC1);
  ASSERT_EQ(back.size(), m.size());
  EXPECT_TRUE(std::isnan(back.at<float>(2, 3)));
  for (int r = 0; r < m.rows; ++r)
    for (int c = 0; c < m.cols; ++c)
      if (!(r == 2 && c == 3)) {
        EXPECT_EQ(back.at<float>(r, c), m.at<float>(r, c));
      }
  EXPECT_EQ(focusdepth::testing::entries_in(d.path()), 1u);  // no temporary left
}

TEST(FloatTiff, ReadRejectsNonFloatImages) {
  TempDir d;
  cv::imwrite(d / "g.tiff", ramp(CV_8U, 1.0));
  EXPECT_NE(error_of([&] { read_float_tiff(d / "g.tiff"); }).find("g.tiff: expected a 32-bit float"),
            std::string::npos);
  EXPECT_THROW(read_float_tiff(d / "none.tiff"), InputError);
}
