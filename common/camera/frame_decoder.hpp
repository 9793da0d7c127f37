#pragma once
// Validation and decoding of raw frame bytes (a FocalFrame's pixels, a camera buffer) into a single-channel image.
// Every consumer of frame bytes goes through decode_frame, so a malformed frame is rejected the same way everywhere.
#include <cstddef>
#include <cstdint>
#include <opencv2/core.hpp>

#include "camera/pixel_encoding.hpp"

namespace focusdepth {

// Larger sides are not a camera we know of: they are a corrupted header, rejected before any size arithmetic.
inline constexpr std::uint32_t kMaxFrameSide = 16384;

// ceil(width × height × wire_bits_per_pixel / 8): width × height × bytes-per-pixel unless packed; throws InputError on a zero or oversized dimension.
std::size_t frame_size_bytes(PixelEncoding encoding, std::uint32_t width, std::uint32_t height);

// MONO8 → CV_8U, MONO10/12/16 → CV_16U and MONO32F → CV_32F are VIEWS of `data` (no copy: keep the bytes alive while
// the Mat is used; clone() to keep it; a misaligned buffer is copied). MONO10/12 samples above their bit depth and
// non-finite MONO32F samples are rejected. The packed MONO10P/MONO12P/MONO10_PACKED/MONO12_PACKED → a new CV_16UC1
// image, the same samples as MONO10/MONO12 (layouts: pixel_encoding.hpp). BAYER_xx8 → a CV_8U luminance image
// (a new buffer) from OpenCV's bilinear demosaic; Bayer frames need even width and height (whole 2×2 cells).
// Throws InputError naming what is wrong: size ≠ frame_size_bytes (short or long), zero size, null data, zero or huge
// dimensions, an encoding value outside the enum.
cv::Mat decode_frame(PixelEncoding encoding, std::uint32_t width, std::uint32_t height, const std::uint8_t* data,
                     std::size_t size);

// The encoding that carries a decoded image as is: CV_8UC1 → MONO8, CV_16UC1 → MONO16, CV_32FC1 → MONO32F.
// This is how a MONO10/12 (packed or not) or Bayer camera frame is passed on (as its 16-bit container, or as luminance).
// Throws InputError for any other type.
PixelEncoding encoding_of_image(const cv::Mat& image);

}  // namespace focusdepth
