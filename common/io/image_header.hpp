#pragma once
// The size an image file claims, read from its header alone, before anything is decoded: a 380 KB PNG can claim
// 20000×20000 pixels and decode to gigabytes. OpenCV has no header-only call, so the formats frames and textures come
// in are read here: PNG (IHDR), TIFF (the first IFD's ImageWidth/ImageLength), JPEG (the SOF segment), BMP and the
// binary/ASCII PNM family (P2, P3, P5, P6).
#include <cstdint>
#include <optional>
#include <span>
#include <string>

namespace focusdepth {

struct ImageHeader {
  std::string format;  // "PNG", "TIFF", "JPEG", "BMP", "PNM"
  std::uint64_t width = 0, height = 0;
  std::uint64_t pixels() const { return width * height; }
};

// nullopt: not one of those formats, or a header too short or inconsistent to give a size.
std::optional<ImageHeader> read_image_header(std::span<const std::uint8_t> bytes);

}  // namespace focusdepth
