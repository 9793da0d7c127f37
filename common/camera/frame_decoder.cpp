#include "camera/frame_decoder.hpp"

#include <bit>
#include <cmath>
#include <cstring>
#include <opencv2/imgproc.hpp>
#include <string>

#include "config/config_error.hpp"

namespace focusdepth {
namespace {

// OpenCV names a Bayer pattern by the 2×2 cell starting at the second row and column; GenICam by the first cell.
int opencv_bayer_to_gray(PixelEncoding e) {
  switch (e) {
    case PixelEncoding::bayer_rg8: return cv::COLOR_BayerBG2GRAY;
    case PixelEncoding::bayer_gr8: return cv::COLOR_BayerGB2GRAY;
    case PixelEncoding::bayer_gb8: return cv::COLOR_BayerGR2GRAY;
    case PixelEncoding::bayer_bg8: return cv::COLOR_BayerRG2GRAY;
    default: break;
  }
  throw InputError("frame: encoding " + std::string(encoding_name(e)) + " is not a Bayer pattern");
}

void check_bit_depth(const cv::Mat& image, PixelEncoding e) {
  const int bits = significant_bits(e);
  if (bits >= 16) return;
  double max_value = 0;
  cv::Point where;
  cv::minMaxLoc(image, nullptr, &max_value, nullptr, &where);
  if (max_value >= static_cast<double>(1u << bits)) {
    throw InputError("frame: " + std::string(encoding_name(e)) + " sample " + std::to_string(static_cast<int>(max_value)) +
                     " at (x=" + std::to_string(where.x) + ", y=" + std::to_string(where.y) + ") exceeds " +
                     std::to_string(bits) + " bits");
  }
}

void check_finite(const cv::Mat& image) {
  for (int y = 0; y < image.rows; ++y) {
    const float* row = image.ptr<float>(y);
    for (int x = 0; x < image.cols; ++x) {
      if (!std::isfinite(row[x])) {
        throw InputError("frame: MONO32F sample at (x=" + std::to_string(x) + ", y=" + std::to_string(y) +
                         ") is not finite");
      }
    }
  }
}

// PFNC MonoNp: pixel i is bits [i·N, i·N + N) of the little-endian bit stream. For N = 10 or 12 a pixel starts at
// bit 0, 2, 4 or 6 of a byte and so always spans exactly two bytes, both inside a frame of ceil(n·N/8) bytes.
void unpack_lsb_first(const std::uint8_t* data, int bits, std::uint16_t* out, std::size_t pixels) {
  const unsigned mask = (1u << bits) - 1u;
  for (std::size_t i = 0; i < pixels; ++i) {
    const std::size_t bit = i * static_cast<std::size_t>(bits);
    const std::uint8_t* b = data + bit / 8;
    out[i] = static_cast<std::uint16_t>(((b[0] | (b[1] << 8)) >> (bit % 8)) & mask);
  }
}

// GigE Vision MonoNPacked: per 3 bytes, b0 and b2 hold the high 8 bits of p0 and p1, b1 their low N-8 bits in its low
// and high nibble. An odd last pixel has its b0 and b1 only.
void unpack_gige_packed(const std::uint8_t* data, int bits, std::uint16_t* out, std::size_t pixels) {
  const int low = bits - 8;
  const unsigned mask = (1u << low) - 1u;
  for (std::size_t i = 0; i < pixels; i += 2) {
    const std::uint8_t* b = data + i / 2 * 3;
    out[i] = static_cast<std::uint16_t>((b[0] << low) | (b[1] & mask));
    if (i + 1 < pixels) out[i + 1] = static_cast<std::uint16_t>((b[2] << low) | ((b[1] >> 4) & mask));
  }
}

cv::Mat unpack(PixelEncoding e, int rows, int cols, const std::uint8_t* data) {
  cv::Mat image(rows, cols, CV_16UC1);  // continuous: the frame's pixels are one bit stream, rows not padded
  const std::size_t pixels = static_cast<std::size_t>(rows) * static_cast<std::size_t>(cols);
  auto* out = image.ptr<std::uint16_t>();
  const int bits = significant_bits(e);
  if (e == PixelEncoding::mono10p || e == PixelEncoding::mono12p) {
    unpack_lsb_first(data, bits, out, pixels);
  } else {
    unpack_gige_packed(data, bits, out, pixels);
  }
  return image;
}

}  // namespace

PixelEncoding encoding_of_image(const cv::Mat& image) {
  switch (image.type()) {
    case CV_8UC1: return PixelEncoding::mono8;
    case CV_16UC1: return PixelEncoding::mono16;
    case CV_32FC1: return PixelEncoding::mono32f;
    default: break;
  }
  throw InputError("frame: no pixel encoding carries an image of OpenCV type " + std::to_string(image.type()) +
                   " (single-channel 8-bit, 16-bit or float only)");
}

std::size_t frame_size_bytes(PixelEncoding encoding, std::uint32_t width, std::uint32_t height) {
  const int wire_bits = wire_bits_per_pixel(encoding);  // throws on a value outside the enum
  if (width == 0 || height == 0) {
    throw InputError("frame: zero dimension " + std::to_string(width) + "x" + std::to_string(height));
  }
  if (width > kMaxFrameSide || height > kMaxFrameSide) {
    throw InputError("frame: dimension " + std::to_string(width) + "x" + std::to_string(height) + " exceeds " +
                     std::to_string(kMaxFrameSide) + " pixels a side");
  }
  const std::size_t bits = static_cast<std::size_t>(width) * height * static_cast<std::size_t>(wire_bits);
  return (bits + 7) / 8;  // a packed frame's last byte may be partly padding
}

cv::Mat decode_frame(PixelEncoding encoding, std::uint32_t width, std::uint32_t height, const std::uint8_t* data,
                     std::size_t size) {
  const std::size_t expected = frame_size_bytes(encoding, width, height);
  if (size == 0 || data == nullptr) {
    throw InputError("frame: no pixel data (" + std::to_string(size) + " bytes) for a " + std::to_string(width) + "x" +
                     std::to_string(height) + " " + std::string(encoding_name(encoding)) + " frame");
  }
  if (size != expected) {
    throw InputError("frame: " + std::to_string(size) + " bytes of pixels, but " + std::to_string(width) + "x" +
                     std::to_string(height) + " " + std::string(encoding_name(encoding)) + " needs " +
                     std::to_string(expected));
  }
  const int rows = static_cast<int>(height);
  const int cols = static_cast<int>(width);
  auto* pixels = const_cast<std::uint8_t*>(data);  // the views are only read; cv::Mat has no const view type
  if (is_bayer(encoding)) {
    if (width % 2 != 0 || height % 2 != 0) {
      throw InputError("frame: " + std::string(encoding_name(encoding)) + " needs even dimensions, got " +
                       std::to_string(width) + "x" + std::to_string(height));
    }
    cv::Mat gray;
    cv::cvtColor(cv::Mat(rows, cols, CV_8UC1, pixels), gray, opencv_bayer_to_gray(encoding));
    return gray;
  }
  if (is_packed(encoding)) return unpack(encoding, rows, cols, data);  // a sample cannot exceed its bits
  const std::size_t bpp = bytes_per_pixel(encoding);
  if (bpp == 1) return cv::Mat(rows, cols, CV_8UC1, pixels);
  // Wider samples are little-endian on the wire (GenICam PFNC, CDR octets) and in this host's memory.
  static_assert(std::endian::native == std::endian::little, "frame decoding assumes a little-endian host");
  const int type = bpp == 2 ? CV_16UC1 : CV_32FC1;
  cv::Mat image(rows, cols, type, pixels);
  if (reinterpret_cast<std::uintptr_t>(data) % bpp != 0) {
    image = cv::Mat(rows, cols, type);  // a misaligned address: copy rather than read misaligned samples
    std::memcpy(image.data, data, size);
  }
  if (type == CV_32FC1) {
    check_finite(image);
  } else {
    check_bit_depth(image, encoding);
  }
  return image;
}

}  // namespace focusdepth
