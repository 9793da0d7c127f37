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
  // Packed 10/12-bit formats: the camera's bytes hold the samples without padding bits; decode_frame unpacks them
  // into the same 16-bit container as MONO10/MONO12, so nothing downstream sees the packing. The image is ONE bit
  // stream of width × height pixels, row after row with no row padding (a group may straddle two rows); its last
  // partial byte is zero-padded, so a frame is ceil(width × height × wire_bits_per_pixel / 8) bytes.
  mono10p,  // PFNC Mono10p: bits packed contiguously LSB first, 4 pixels in 5 bytes:
            //   b0 = p0[7:0], b1 = p1[5:0] p0[9:8], b2 = p2[3:0] p1[9:6], b3 = p3[1:0] p2[9:4], b4 = p3[9:2]
  mono12p,  // PFNC Mono12p: the same LSB-first stream, 2 pixels in 3 bytes:
            //   b0 = p0[7:0], b1 = p1[3:0] p0[11:8] (p1 in the high nibble), b2 = p1[11:4]
  mono10_packed,  // GigE Vision Mono10Packed (GVSP 0x010C0004, ARV_PIXEL_FORMAT_MONO_10_PACKED): 2 pixels in 3 bytes,
                  //   b0 = p0[9:2], b1 bits 1..0 = p0[1:0] and bits 5..4 = p1[1:0] (others 0), b2 = p1[9:2]
  mono12_packed,  // GigE Vision Mono12Packed (GVSP 0x010C0006, ARV_PIXEL_FORMAT_MONO_12_PACKED): 2 pixels in 3 bytes,
                  //   b0 = p0[11:4], b1 bits 3..0 = p0[3:0] and bits 7..4 = p1[3:0], b2 = p1[11:4]
  bayer_rg8,  // 2×2 cell R G / G B (GenICam naming: the colours of the first row, left to right)
  bayer_gr8,
  bayer_gb8,
  bayer_bg8,
  mono32f,    // little-endian IEEE float (processed or replayed frames; no camera format)
};

std::span<const PixelEncoding> all_pixel_encodings();

// "MONO8", "MONO10", "MONO10P", "MONO10_PACKED", ..., "BAYER_RG8": the IDL enumerator names (and the `camera.pixel_format` YAML spelling).
std::string_view encoding_name(PixelEncoding e);
// Accepts encoding_name() or the GenICam name ("Mono8", "BayerRG8"); throws InputError naming the unknown value.
PixelEncoding parse_pixel_encoding(std::string_view name);

// "Mono8", "Mono10", "Mono10p", "Mono10Packed", ..., "BayerRG8": what a GenICam camera's PixelFormat feature calls it; "" for mono32f.
std::string_view genicam_pixel_format(PixelEncoding e);
bool is_camera_format(PixelEncoding e);  // has a GenICam name: a camera can be set to it

std::size_t bytes_per_pixel(PixelEncoding e);  // of the decoded image: 2 for the packed formats (their container)
int significant_bits(PixelEncoding e);          // 8, 10, 12, 16 or 32
int wire_bits_per_pixel(PixelEncoding e);       // in the camera's bytes: 8 × bytes_per_pixel, 10 or 12 when packed
bool is_packed(PixelEncoding e);                // wire_bits_per_pixel < 8 × bytes_per_pixel
bool is_bayer(PixelEncoding e);

}  // namespace focusdepth
