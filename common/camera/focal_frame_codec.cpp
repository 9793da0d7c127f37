#include "camera/focal_frame_codec.hpp"

#include <focusdepth.h>

#include <array>
#include <cstring>
#include <string>
#include <utility>

#include "camera/frame_decoder.hpp"
#include "config/config_error.hpp"

namespace focusdepth {
namespace {

// Name to name: ours on the left, the IDL's enumerator on the right. Nothing else relies on either's numbering.
constexpr std::array<std::pair<PixelEncoding, msg::PixelEncoding>, 3> kWire{{
    {PixelEncoding::mono8, msg::MONO8},
    {PixelEncoding::mono16, msg::MONO16},
    {PixelEncoding::mono32f, msg::MONO32F},
}};

// FocalFrame.pixels is sequence<octet, N>; fastddsgen 2.3 keeps N only in the serialized-size computation, so it is
// restated here from the IDL and checked against the type's maximum serialized size in the tests.
constexpr std::size_t kMaxPixelBytes = 1310720;

std::string where(const msg::FocalFrame& f) {
  return "FocalFrame sweep " + std::to_string(f.sweep_id()) + " plane " + std::to_string(f.plane_index());
}

}  // namespace

std::size_t focal_frame_max_bytes() { return kMaxPixelBytes; }

std::uint8_t wire_encoding(PixelEncoding e) {
  for (const auto& [ours, theirs] : kWire) {
    if (ours == e) return static_cast<std::uint8_t>(theirs);
  }
  throw InputError("pixel encoding " + std::string(encoding_name(e)) + " has no FocalFrame encoding in the IDL");
}

PixelEncoding from_wire_encoding(std::uint8_t value) {
  for (const auto& [ours, theirs] : kWire) {
    if (static_cast<std::uint8_t>(theirs) == value) return ours;
  }
  throw InputError("FocalFrame encoding value " + std::to_string(value) + " is not a PixelEncoding of the IDL");
}

cv::Mat decode_focal_frame(const msg::FocalFrame& frame) {
  try {
    const auto& px = frame.pixels();
    return decode_frame(from_wire_encoding(frame.encoding()), frame.width(), frame.height(), px.data(), px.size());
  } catch (const InputError& e) {
    throw InputError(where(frame) + ": " + e.what());
  }
}

void set_focal_frame_pixels(msg::FocalFrame& frame, const cv::Mat& image) {
  const PixelEncoding e = encoding_of_image(image);
  const std::size_t bytes = image.total() * image.elemSize();
  if (bytes > kMaxPixelBytes) {
    throw InputError(where(frame) + ": a " + std::to_string(image.cols) + "x" + std::to_string(image.rows) + " " +
                     std::string(encoding_name(e)) + " image is " + std::to_string(bytes) +
                     " bytes, over the IDL's bound of " + std::to_string(kMaxPixelBytes));
  }
  frame.width(static_cast<std::uint32_t>(image.cols));
  frame.height(static_cast<std::uint32_t>(image.rows));
  frame.encoding(wire_encoding(e));
  std::vector<std::uint8_t>& px = frame.pixels();
  px.resize(bytes);
  if (image.isContinuous()) {
    std::memcpy(px.data(), image.data, bytes);
  } else {
    const std::size_t row = static_cast<std::size_t>(image.cols) * image.elemSize();
    for (int y = 0; y < image.rows; ++y) std::memcpy(px.data() + y * row, image.ptr(y), row);
  }
}

}  // namespace focusdepth
