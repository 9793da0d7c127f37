#include "camera/frame_decoder.hpp"

#include <gtest/gtest.h>

#include <limits>
#include <opencv2/imgproc.hpp>
#include <vector>

#include "config/config_error.hpp"

namespace focusdepth {
namespace {

std::vector<std::uint8_t> ramp(std::size_t n) {
  std::vector<std::uint8_t> v(n);
  for (std::size_t i = 0; i < n; ++i) v[i] = static_cast<std::uint8_t>(i * 7);
  return v;
}

TEST(PixelEncoding, NamesRoundTripAndSizes) {
  for (PixelEncoding e : all_pixel_encodings()) {
    EXPECT_EQ(parse_pixel_encoding(encoding_name(e)), e);
    if (is_camera_format(e)) {
      EXPECT_EQ(parse_pixel_encoding(genicam_pixel_format(e)), e);
    }
  }
  EXPECT_FALSE(is_camera_format(PixelEncoding::mono32f));
  EXPECT_THROW(parse_pixel_encoding(""), InputError);
  EXPECT_EQ(bytes_per_pixel(PixelEncoding::mono8), 1u);
  EXPECT_EQ(bytes_per_pixel(PixelEncoding::mono12), 2u);
  EXPECT_EQ(significant_bits(PixelEncoding::mono10), 10);
  EXPECT_TRUE(is_bayer(PixelEncoding::bayer_gb8));
  EXPECT_FALSE(is_bayer(PixelEncoding::mono16));
  EXPECT_THROW(parse_pixel_encoding("RGB8"), InputError);
}

TEST(FrameDecoder, Mono8IsAViewOfTheBytes) {
  auto bytes = ramp(4 * 3);
  cv::Mat m = decode_frame(PixelEncoding::mono8, 4, 3, bytes.data(), bytes.size());
  ASSERT_EQ(m.type(), CV_8UC1);
  EXPECT_EQ(m.cols, 4);
  EXPECT_EQ(m.rows, 3);
  EXPECT_EQ(m.data, bytes.data());
  EXPECT_EQ(m.at<std::uint8_t>(2, 1), bytes[2 * 4 + 1]);
}

TEST(FrameDecoder, Mono16IsLittleEndian) {
  std::vector<std::uint8_t> bytes = {0x34, 0x12, 0xff, 0xff};
  cv::Mat m = decode_frame(PixelEncoding::mono16, 2, 1, bytes.data(), bytes.size());
  ASSERT_EQ(m.type(), CV_16UC1);
  EXPECT_EQ(m.at<std::uint16_t>(0, 0), 0x1234);
  EXPECT_EQ(m.at<std::uint16_t>(0, 1), 0xffff);
}

TEST(FrameDecoder, Mono16AtAnOddAddressIsCopied) {
  std::vector<std::uint8_t> storage = {0, 0x01, 0x02, 0x03, 0x04};
  cv::Mat m = decode_frame(PixelEncoding::mono16, 2, 1, storage.data() + 1, 4);
  EXPECT_EQ(m.at<std::uint16_t>(0, 0), 0x0201);
  EXPECT_EQ(m.at<std::uint16_t>(0, 1), 0x0403);
}

TEST(FrameDecoder, Mono10And12RejectSamplesAboveTheirBitDepth) {
  std::vector<std::uint8_t> ok10 = {0xff, 0x03, 0x00, 0x00};  // 1023
  EXPECT_EQ(decode_frame(PixelEncoding::mono10, 2, 1, ok10.data(), 4).at<std::uint16_t>(0, 0), 1023);
  std::vector<std::uint8_t> bad10 = {0x00, 0x00, 0x00, 0x04};  // 1024 at x=1
  try {
    decode_frame(PixelEncoding::mono10, 2, 1, bad10.data(), 4);
    FAIL() << "no throw";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("MONO10 sample 1024 at (x=1, y=0) exceeds 10 bits"), std::string::npos)
        << e.what();
  }
  std::vector<std::uint8_t> ok12 = {0xff, 0x0f};
  EXPECT_EQ(decode_frame(PixelEncoding::mono12, 1, 1, ok12.data(), 2).at<std::uint16_t>(0, 0), 4095);
  std::vector<std::uint8_t> bad12 = {0x00, 0x10};
  EXPECT_THROW(decode_frame(PixelEncoding::mono12, 1, 1, bad12.data(), 2), InputError);
}

TEST(FrameDecoder, Mono32fIsAFloatViewAndRejectsNonFinite) {
  std::vector<float> values = {0.5f, 2.0f, -1.0f, 1e6f};
  const auto* bytes = reinterpret_cast<const std::uint8_t*>(values.data());
  cv::Mat m = decode_frame(PixelEncoding::mono32f, 2, 2, bytes, 16);
  ASSERT_EQ(m.type(), CV_32FC1);
  EXPECT_FLOAT_EQ(m.at<float>(1, 1), 1e6f);
  values[2] = std::numeric_limits<float>::quiet_NaN();
  try {
    decode_frame(PixelEncoding::mono32f, 2, 2, bytes, 16);
    FAIL() << "NaN accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), "frame: MONO32F sample at (x=0, y=1) is not finite");
  }
}

TEST(FrameDecoder, EncodingOfImageCarriesDecodedFramesOn) {
  EXPECT_EQ(encoding_of_image(cv::Mat(2, 2, CV_8UC1)), PixelEncoding::mono8);
  EXPECT_EQ(encoding_of_image(cv::Mat(2, 2, CV_16UC1)), PixelEncoding::mono16);
  EXPECT_EQ(encoding_of_image(cv::Mat(2, 2, CV_32FC1)), PixelEncoding::mono32f);
  EXPECT_THROW(encoding_of_image(cv::Mat(2, 2, CV_8UC3)), InputError);
  // A MONO12 frame travels on as its 16-bit container.
  std::vector<std::uint8_t> bytes = {0xff, 0x0f, 0x01, 0x00};
  EXPECT_EQ(encoding_of_image(decode_frame(PixelEncoding::mono12, 2, 1, bytes.data(), 4)), PixelEncoding::mono16);
}

std::string error_of(PixelEncoding e, std::uint32_t w, std::uint32_t h, const std::uint8_t* d, std::size_t n) {
  try {
    decode_frame(e, w, h, d, n);
  } catch (const InputError& err) {
    return err.what();
  }
  return "";
}

TEST(FrameDecoder, SizeMismatchNamesBothSizes) {
  auto bytes = ramp(100);
  EXPECT_EQ(error_of(PixelEncoding::mono8, 10, 9, bytes.data(), bytes.size()),
            "frame: 100 bytes of pixels, but 10x9 MONO8 needs 90");
  EXPECT_EQ(error_of(PixelEncoding::mono16, 10, 10, bytes.data(), bytes.size()),
            "frame: 100 bytes of pixels, but 10x10 MONO16 needs 200");
}

TEST(FrameDecoder, ZeroSizeAndNullDataAreRejected) {
  auto bytes = ramp(4);
  EXPECT_NE(error_of(PixelEncoding::mono8, 2, 2, bytes.data(), 0).find("no pixel data (0 bytes)"), std::string::npos);
  EXPECT_NE(error_of(PixelEncoding::mono8, 2, 2, nullptr, 4).find("no pixel data"), std::string::npos);
}

TEST(FrameDecoder, ZeroAndHugeDimensionsAreRejected) {
  auto bytes = ramp(4);
  EXPECT_EQ(error_of(PixelEncoding::mono8, 0, 4, bytes.data(), 4), "frame: zero dimension 0x4");
  EXPECT_EQ(error_of(PixelEncoding::mono8, 4, 0, bytes.data(), 4), "frame: zero dimension 4x0");
  // 2^32-1 squared would overflow 32-bit arithmetic into a plausible size; it must be caught first.
  EXPECT_NE(error_of(PixelEncoding::mono8, 0xffffffffu, 0xffffffffu, bytes.data(), 4).find("exceeds 16384"),
            std::string::npos);
  EXPECT_NE(error_of(PixelEncoding::mono8, 16385, 1, bytes.data(), 4).find("exceeds 16384"), std::string::npos);
}

TEST(FrameDecoder, UnknownEncodingValueIsRejected) {
  auto bytes = ramp(4);
  EXPECT_NE(error_of(static_cast<PixelEncoding>(99), 2, 2, bytes.data(), 4).find("unknown enumerator value 99"),
            std::string::npos);
}

TEST(FrameDecoder, BayerNeedsWholeCells) {
  auto bytes = ramp(3 * 2);
  EXPECT_NE(error_of(PixelEncoding::bayer_rg8, 3, 2, bytes.data(), 6).find("needs even dimensions"), std::string::npos);
}

// A uniform colour mosaicked in each GenICam layout must decode to that colour's luminance: a swapped R/B mapping
// would give a clearly different grey.
TEST(FrameDecoder, BayerLayoutsDecodeToTheColoursLuminance) {
  const int r = 200, g = 100, b = 40;
  const double luma = 0.299 * r + 0.587 * g + 0.114 * b;          // 124.4
  const double swapped = 0.299 * b + 0.587 * g + 0.114 * r;       // 93.5
  struct Case {
    PixelEncoding e;
    int first_row[2];
    int second_row[2];
  };
  const Case cases[] = {{PixelEncoding::bayer_rg8, {r, g}, {g, b}},
                        {PixelEncoding::bayer_gr8, {g, r}, {b, g}},
                        {PixelEncoding::bayer_gb8, {g, b}, {r, g}},
                        {PixelEncoding::bayer_bg8, {b, g}, {g, r}}};
  for (const Case& c : cases) {
    const int w = 16, h = 12;
    std::vector<std::uint8_t> mosaic(w * h);
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x)
        mosaic[y * w + x] = static_cast<std::uint8_t>(y % 2 == 0 ? c.first_row[x % 2] : c.second_row[x % 2]);
    cv::Mat gray = decode_frame(c.e, w, h, mosaic.data(), mosaic.size());
    ASSERT_EQ(gray.type(), CV_8UC1);
    ASSERT_EQ(gray.size(), cv::Size(w, h));
    const double centre = cv::mean(gray(cv::Rect(4, 4, 8, 4)))[0];
    EXPECT_NEAR(centre, luma, 2.0) << encoding_name(c.e) << " (swapped R/B would give " << swapped << ")";
  }
}

TEST(FrameDecoder, FrameSizeBytes) {
  EXPECT_EQ(frame_size_bytes(PixelEncoding::mono8, 640, 480), 307200u);
  EXPECT_EQ(frame_size_bytes(PixelEncoding::mono12, 640, 480), 614400u);
  EXPECT_THROW(frame_size_bytes(PixelEncoding::mono8, 0, 480), InputError);
}

// Packed formats, from byte fixtures packed by hand after the layouts in pixel_encoding.hpp (PFNC; GigE Vision).
std::vector<std::uint16_t> decoded(PixelEncoding e, std::uint32_t w, std::uint32_t h, const std::vector<std::uint8_t>& b) {
  const cv::Mat m = decode_frame(e, w, h, b.data(), b.size());
  EXPECT_EQ(m.type(), CV_16UC1);
  EXPECT_EQ(m.size(), cv::Size(static_cast<int>(w), static_cast<int>(h)));
  return {m.begin<std::uint16_t>(), m.end<std::uint16_t>()};
}

TEST(PixelEncoding, PackedFormatsAreNamedAndSized) {
  EXPECT_EQ(parse_pixel_encoding("MONO10P"), PixelEncoding::mono10p);
  EXPECT_EQ(parse_pixel_encoding("Mono12p"), PixelEncoding::mono12p);
  EXPECT_EQ(parse_pixel_encoding("MONO10_PACKED"), PixelEncoding::mono10_packed);
  EXPECT_EQ(parse_pixel_encoding("Mono12Packed"), PixelEncoding::mono12_packed);
  EXPECT_EQ(genicam_pixel_format(PixelEncoding::mono10_packed), "Mono10Packed");
  EXPECT_TRUE(is_packed(PixelEncoding::mono10_packed));
  EXPECT_FALSE(is_packed(PixelEncoding::mono10));
  EXPECT_EQ(wire_bits_per_pixel(PixelEncoding::mono10p), 10);
  EXPECT_EQ(wire_bits_per_pixel(PixelEncoding::mono10_packed), 12);  // 2 pixels in 3 bytes
  EXPECT_EQ(significant_bits(PixelEncoding::mono10_packed), 10);
  EXPECT_EQ(frame_size_bytes(PixelEncoding::mono10p, 640, 480), 384000u);
  EXPECT_EQ(frame_size_bytes(PixelEncoding::mono12p, 640, 480), 460800u);
  EXPECT_EQ(frame_size_bytes(PixelEncoding::mono10p, 5, 1), 7u);        // 50 bits
  EXPECT_EQ(frame_size_bytes(PixelEncoding::mono12_packed, 3, 1), 5u);  // a pair and a lone pixel's 2 bytes
  EXPECT_EQ(frame_size_bytes(PixelEncoding::mono12p, 3, 2), 9u);        // no row padding: 6 pixels, 72 bits
}

TEST(FrameDecoder, Mono10pUnpacksFourPixelsFromFiveBytes) {
  // 0, 1023, 0x155, 0x2aa | 0x301: one whole 5-byte group and a lone pixel in 2 more bytes (width 5).
  const std::vector<std::uint8_t> bytes = {0x00, 0xfc, 0x5f, 0x95, 0xaa, 0x01, 0x03};
  EXPECT_EQ(decoded(PixelEncoding::mono10p, 5, 1, bytes), (std::vector<std::uint16_t>{0, 1023, 0x155, 0x2aa, 0x301}));
}

TEST(FrameDecoder, Mono12pUnpacksTwoPixelsFromThreeBytes) {
  // 0, 4095 | 0xabc (width 3: the lone pixel's 12 bits in 2 bytes).
  const std::vector<std::uint8_t> bytes = {0x00, 0xf0, 0xff, 0xbc, 0x0a};
  EXPECT_EQ(decoded(PixelEncoding::mono12p, 3, 1, bytes), (std::vector<std::uint16_t>{0, 4095, 0xabc}));
}

TEST(FrameDecoder, GigEMono12PackedHasTheHighBitsInTheOuterBytes) {
  // 0, 4095 | 0xabc: b0 = p0[11:4], b1 = p1[3:0] p0[3:0], b2 = p1[11:4]; the lone pixel is b0, b1.
  const std::vector<std::uint8_t> bytes = {0x00, 0xf0, 0xff, 0xab, 0x0c};
  EXPECT_EQ(decoded(PixelEncoding::mono12_packed, 3, 1, bytes), (std::vector<std::uint16_t>{0, 4095, 0xabc}));
  // The same bytes read as PFNC Mono12p are other values: the two layouts are not confused.
  EXPECT_NE(decoded(PixelEncoding::mono12p, 3, 1, bytes), (std::vector<std::uint16_t>{0, 4095, 0xabc}));
}

TEST(FrameDecoder, GigEMono10PackedHasTheLowBitsInBits1to0And5to4) {
  // 0, 1023 | 0x2a5; b1's bits 3..2 and 7..6 are unused and ignored.
  const std::vector<std::uint8_t> bytes = {0x00, 0xfc, 0xff, 0xa9, 0x0d};
  EXPECT_EQ(decoded(PixelEncoding::mono10_packed, 3, 1, bytes), (std::vector<std::uint16_t>{0, 1023, 0x2a5}));
}

// Rows are not padded: in a 3x2 Mono12p frame the second 3-byte group holds the last pixel of row 0 and the first
// of row 1; in a 3x3 Mono10p frame the 5-byte groups straddle rows likewise.
TEST(FrameDecoder, PackedGroupsStraddleRows) {
  const std::vector<std::uint8_t> p12 = {0x01, 0x20, 0x00, 0x03, 0x40, 0x00, 0x05, 0x60, 0x00};  // 1..6
  const cv::Mat m12 = decode_frame(PixelEncoding::mono12p, 3, 2, p12.data(), p12.size());
  EXPECT_EQ(m12.at<std::uint16_t>(0, 2), 3);
  EXPECT_EQ(m12.at<std::uint16_t>(1, 0), 4);
  EXPECT_EQ(m12.at<std::uint16_t>(1, 2), 6);
  // Mono10p 3x3 = 9 pixels, 90 bits, 12 bytes; all 1023 but pixel (x=0, y=1), the 4th, which is 0 (bits 30..39).
  std::vector<std::uint8_t> p10(12, 0xff);
  p10[3] = 0x3f;  // bits 30, 31 clear
  p10[4] = 0x00;  // bits 32..39 clear
  p10[11] = 0x03; // bits 88, 89 are the last pixel's; the rest of the byte is padding
  const cv::Mat m10 = decode_frame(PixelEncoding::mono10p, 3, 3, p10.data(), p10.size());
  EXPECT_EQ(m10.at<std::uint16_t>(0, 2), 1023);
  EXPECT_EQ(m10.at<std::uint16_t>(1, 0), 0);
  EXPECT_EQ(m10.at<std::uint16_t>(1, 1), 1023);
  EXPECT_EQ(m10.at<std::uint16_t>(2, 2), 1023);
}

TEST(FrameDecoder, PackedFrameOfWrongSizeNamesFormatAndSizes) {
  const std::vector<std::uint8_t> bytes(8, 0);
  EXPECT_EQ(error_of(PixelEncoding::mono12p, 3, 1, bytes.data(), 4),
            "frame: 4 bytes of pixels, but 3x1 MONO12P needs 5");
  EXPECT_EQ(error_of(PixelEncoding::mono12p, 3, 1, bytes.data(), 6),
            "frame: 6 bytes of pixels, but 3x1 MONO12P needs 5");
  EXPECT_EQ(error_of(PixelEncoding::mono10p, 5, 1, bytes.data(), 8),
            "frame: 8 bytes of pixels, but 5x1 MONO10P needs 7");
  // An unpacked-sized buffer (2 bytes a pixel) is not mistaken for a packed frame.
  EXPECT_EQ(error_of(PixelEncoding::mono10_packed, 2, 2, bytes.data(), 8),
            "frame: 8 bytes of pixels, but 2x2 MONO10_PACKED needs 6");
  EXPECT_EQ(error_of(PixelEncoding::mono12_packed, 2, 1, bytes.data(), 2),
            "frame: 2 bytes of pixels, but 2x1 MONO12_PACKED needs 3");
}

TEST(FrameDecoder, PackedFrameIsCarriedOnAsItsSixteenBitContainer) {
  const std::vector<std::uint8_t> bytes = {0x00, 0xf0, 0xff};
  EXPECT_EQ(encoding_of_image(decode_frame(PixelEncoding::mono12p, 2, 1, bytes.data(), 3)), PixelEncoding::mono16);
}

}  // namespace
}  // namespace focusdepth
