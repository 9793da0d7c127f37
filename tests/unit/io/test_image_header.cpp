// Image headers read before decoding, and the pixel cap load_frame_gray applies with them: a small file that claims
// a huge image is refused, naming the file, before anything is allocated for its pixels.
#include <gtest/gtest.h>

#include <fstream>
#include <iterator>
#include <opencv2/imgcodecs.hpp>

#include "config/config_error.hpp"
#include "io/frame_io.hpp"
#include "io/image_header.hpp"
#include "io_test_util.hpp"

using namespace focusdepth;
using focusdepth::testing::TempDir;

namespace {

std::vector<std::uint8_t> bytes_of(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

std::uint32_t crc32(const std::uint8_t* p, std::size_t n) {
  std::uint32_t c = 0xFFFFFFFFu;
  for (std::size_t i = 0; i < n; ++i) {
    c ^= p[i];
    for (int k = 0; k < 8; ++k) c = (c & 1) ? (c >> 1) ^ 0xEDB88320u : c >> 1;
  }
  return ~c;
}

void put_be32(std::vector<std::uint8_t>& b, std::size_t at, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) b[at + i] = static_cast<std::uint8_t>(v >> (24 - 8 * i));
}

}  // namespace

TEST(ImageHeader, ReadsTheSizeOfEveryFormatFramesComeIn) {
  TempDir d;
  cv::Mat grey(37, 53, CV_8U, cv::Scalar(100)), colour(37, 53, CV_8UC3, cv::Scalar(1, 2, 3));
  cv::Mat grey16(37, 53, CV_16U, cv::Scalar(1000));
  const std::vector<std::pair<std::string, cv::Mat>> files{
      {"g.png", grey}, {"g16.png", grey16}, {"g.tiff", grey}, {"g16.tiff", grey16}, {"c.tiff", colour},
      {"c.jpg", colour}, {"g.jpg", grey}, {"g.bmp", grey}, {"c.bmp", colour}, {"g.pgm", grey}, {"c.ppm", colour}};
  for (const auto& [name, image] : files) {
    ASSERT_TRUE(cv::imwrite(d / name, image)) << name;
    const auto h = read_image_header(bytes_of(d / name));
    ASSERT_TRUE(h.has_value()) << name;
    EXPECT_EQ(h->width, 53u) << name;
    EXPECT_EQ(h->height, 37u) << name;
  }
  EXPECT_FALSE(read_image_header(std::vector<std::uint8_t>{'n', 'o', 'p', 'e'}).has_value());
  EXPECT_FALSE(read_image_header(std::vector<std::uint8_t>{}).has_value());
}

// The audit's case: a PNG whose IHDR says 20000×20000 (decoded: gigabytes, and exit 1) is refused by its header,
// an InputError naming the file (exit 2 in the tools).
TEST(LoadFrameGray, HugeClaimedSizeIsRefusedBeforeDecoding) {
  TempDir d;
  ASSERT_TRUE(cv::imwrite(d / "small.png", cv::Mat(4, 4, CV_8U, cv::Scalar(7))));
  std::vector<std::uint8_t> png = bytes_of(d / "small.png");
  put_be32(png, 16, 20000);
  put_be32(png, 20, 20000);
  put_be32(png, 29, crc32(png.data() + 12, 17));  // a well-formed IHDR chunk
  std::ofstream(d / "huge.png", std::ios::binary).write(reinterpret_cast<const char*>(png.data()),
                                                        static_cast<std::streamsize>(png.size()));
  try {
    load_frame_gray(d / "huge.png");
    FAIL() << "a 20000×20000 frame was decoded";
  } catch (const InputError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("huge.png: PNG header claims 20000×20000 pixels"), std::string::npos) << m;
    EXPECT_NE(m.find(std::to_string(kDefaultMaxFramePixels)), std::string::npos) << m;
  }
  // A lower cap refuses what the default takes, a higher one nothing it takes.
  EXPECT_THROW(load_frame_gray(d / "small.png", 15), InputError);
  EXPECT_EQ(load_frame_gray(d / "small.png", 16).total(), 16u);
}

TEST(LoadFrameGray, FourKFramesFitTheDefaultCap) {
  TempDir d;
  ASSERT_TRUE(cv::imwrite(d / "4k.png", cv::Mat(2160, 4096, CV_16U, cv::Scalar(300))));
  const cv::Mat back = load_frame_gray(d / "4k.png");
  EXPECT_EQ(back.size(), cv::Size(4096, 2160));
  EXPECT_EQ(back.type(), CV_16UC1);
}
