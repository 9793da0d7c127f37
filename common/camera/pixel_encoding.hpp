#pragma once
// The pixel layouts a FocalFrame may carry. The names are spelled exactly like the IDL's encoding enumerators and
// GenICam's PFNC names, so every mapping (IDL, Aravis, YAML) goes through a name, never through a number.
#include <cstddef>
#include <span>
#include <string>
#include <string_view>

namespace focusdepth {

enum class PixelEncoding {
  mono8,
  mono10,     // 10 significant bits, unpacked into a little-endian 16-bit container
  mono12,     // 12 significant bits, unpacked into a little-endian 16-bit container
  mono16,
  bayer_rg8,  // 2×2 cell R G / G B (GenICam naming: the colours of the first row, left to right)
  bayer_gr8,
  bayer_gb8,
  bayer_bg8,
  mono32f,    // little-endian IEEE float (processed or replayed frames; no camera format)
};

std::span<const PixelEncoding> all_pixel_encodings();

// "MONO8", "MONO10", ..., "BAYER_RG8": the IDL enumerator names (and the `camera.pixel_format` YAML spelling).
std::string_view encoding_name(PixelEncoding e);
// Accepts encoding_name() or the GenICam name ("Mono8", "BayerRG8"); throws InputError naming the unknown value.
PixelEncoding parse_pixel_encoding(std::string_view name);

// "Mono8", "Mono10", ..., "BayerRG8": what a GenICam camera's PixelFormat feature calls it; "" for mono32f.
std::string_view genicam_pixel_format(PixelEncoding e);
bool is_camera_format(PixelEncoding e);  // has a GenICam name: a camera can be set to it

std::size_t bytes_per_pixel(PixelEncoding e);
int significant_bits(PixelEncoding e);  // 8, 10, 12, 16 or 32
bool is_bayer(PixelEncoding e);

}  // namespace focusdepth
