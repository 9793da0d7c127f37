#pragma once
// FocalFrame pixels ↔ images: the one place that maps the IDL's PixelEncoding (sent as an octet in
// FocalFrame.encoding) to ours, by enumerator name, and the one way every consumer decodes a received frame.
// The IDL carries MONO8, MONO16 and MONO32F; a MONO10/12 camera frame travels as its 16-bit container and a Bayer
// frame as its luminance (see encoding_of_image).
#include <cstdint>
#include <opencv2/core.hpp>

#include "camera/pixel_encoding.hpp"

namespace focusdepth {
namespace msg {
class FocalFrame;
}

// Throws InputError when the IDL has no enumerator of that name.
std::uint8_t wire_encoding(PixelEncoding e);
// Throws InputError naming a value the IDL does not define.
PixelEncoding from_wire_encoding(std::uint8_t value);

// decode_frame of a received sample (a view into its pixels: keep the sample alive while using the Mat).
// Throws InputError naming the sweep and plane when the sample is malformed.
cv::Mat decode_focal_frame(const msg::FocalFrame& frame);

// Sets width, height, encoding and pixels of `frame` from a single-channel 8-bit, 16-bit or float image.
// Throws InputError when the image does not fit the IDL's pixel bound.
void set_focal_frame_pixels(msg::FocalFrame& frame, const cv::Mat& image);

// The IDL's bound on FocalFrame.pixels, in bytes.
std::size_t focal_frame_max_bytes();

}  // namespace focusdepth
