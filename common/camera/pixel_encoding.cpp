#include "camera/pixel_encoding.hpp"

#include <array>

#include "config/config_error.hpp"

namespace focusdepth {
namespace {

struct EncodingInfo {
  PixelEncoding encoding;
  std::string_view name;
  std::string_view genicam;
  std::size_t bytes;  // decoded
  int bits;
  int wire_bits;
  bool bayer;
};

// The one table every conversion reads.
// GigE Vision's packed formats spend 12 bits on a 10-bit pixel (2 in 3 bytes); PFNC's "p" formats spend 10.
constexpr std::array<EncodingInfo, 13> kEncodings{{
    {PixelEncoding::mono8, "MONO8", "Mono8", 1, 8, 8, false},
    {PixelEncoding::mono10, "MONO10", "Mono10", 2, 10, 16, false},
    {PixelEncoding::mono12, "MONO12", "Mono12", 2, 12, 16, false},
    {PixelEncoding::mono16, "MONO16", "Mono16", 2, 16, 16, false},
    {PixelEncoding::mono10p, "MONO10P", "Mono10p", 2, 10, 10, false},
    {PixelEncoding::mono12p, "MONO12P", "Mono12p", 2, 12, 12, false},
    {PixelEncoding::mono10_packed, "MONO10_PACKED", "Mono10Packed", 2, 10, 12, false},
    {PixelEncoding::mono12_packed, "MONO12_PACKED", "Mono12Packed", 2, 12, 12, false},
    {PixelEncoding::bayer_rg8, "BAYER_RG8", "BayerRG8", 1, 8, 8, true},
    {PixelEncoding::bayer_gr8, "BAYER_GR8", "BayerGR8", 1, 8, 8, true},
    {PixelEncoding::bayer_gb8, "BAYER_GB8", "BayerGB8", 1, 8, 8, true},
    {PixelEncoding::bayer_bg8, "BAYER_BG8", "BayerBG8", 1, 8, 8, true},
    {PixelEncoding::mono32f, "MONO32F", "", 4, 32, 32, false},
}};

constexpr std::array<PixelEncoding, kEncodings.size()> kAll = [] {
  std::array<PixelEncoding, kEncodings.size()> all{};
  for (std::size_t i = 0; i < kEncodings.size(); ++i) all[i] = kEncodings[i].encoding;
  return all;
}();

const EncodingInfo& info(PixelEncoding e) {
  for (const auto& i : kEncodings) {
    if (i.encoding == e) return i;
  }
  throw InputError("pixel encoding: unknown enumerator value " + std::to_string(static_cast<int>(e)));
}

}  // namespace

std::span<const PixelEncoding> all_pixel_encodings() { return kAll; }

std::string_view encoding_name(PixelEncoding e) { return info(e).name; }
std::string_view genicam_pixel_format(PixelEncoding e) { return info(e).genicam; }
std::size_t bytes_per_pixel(PixelEncoding e) { return info(e).bytes; }
int significant_bits(PixelEncoding e) { return info(e).bits; }
int wire_bits_per_pixel(PixelEncoding e) { return info(e).wire_bits; }
bool is_packed(PixelEncoding e) { return info(e).wire_bits < 8 * static_cast<int>(info(e).bytes); }
bool is_bayer(PixelEncoding e) { return info(e).bayer; }
bool is_camera_format(PixelEncoding e) { return !info(e).genicam.empty(); }

PixelEncoding parse_pixel_encoding(std::string_view name) {
  for (const auto& i : kEncodings) {
    if (name == i.name || (!i.genicam.empty() && name == i.genicam)) return i.encoding;
  }
  std::string known;
  for (const auto& i : kEncodings) known += (known.empty() ? "" : ", ") + std::string(i.name);
  throw InputError("pixel encoding '" + std::string(name) + "' is unknown (expected one of " + known + ")");
}

}  // namespace focusdepth
