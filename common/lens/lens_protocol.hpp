#pragma once
// The Optotune Lens Driver 4 serial protocol (shared/reference/optotune-lens-driver-4.md): command encoders and
// strict reply parsers. Pure bytes in, bytes out; no I/O. A command is payload + CRC-16/ARC (low byte first); a
// reply that carries data is the command's letters (echo) + data + CRC + "\r\n".
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "lens/lens_error.hpp"

namespace focusdepth {

using LensBytes = std::vector<std::uint8_t>;

// The `H` reply's letter. Type A encodes focal power with an offset (raw = (dpt + 5) * 200), the others without.
enum class LensFirmware : char { A = 'A', B = 'B', C = 'C', E = 'E', F = 'F' };
std::optional<LensFirmware> lens_firmware_from_letter(char letter);
char to_letter(LensFirmware firmware);

std::int16_t encode_focal_power(double power_dpt, LensFirmware firmware);  // LensError out_of_range if no int16
double decode_focal_power(std::int16_t raw, LensFirmware firmware);
std::int16_t encode_temperature(double celsius);                            // x16 (0.0625 degC per count)
double decode_temperature(std::int16_t raw);

// Status byte of the MwCA and PwTA replies. Bit positions are our reading of the public drivers (the reference
// lists the conditions, not the bits): verify on hardware. Unknown bits are kept and reported, not fatal.
enum LensStatusBit : std::uint8_t {
  kStatusTemperatureOutOfRange = 0x01,   // lens temperature outside the user's limits
  kStatusPowerOutsideGuaranteed = 0x02,  // focal power outside the guaranteed range at these temperatures
  kStatusTargetUnreachable = 0x04,       // the target focal power cannot be reached
  kStatusNoTemperatureLimits = 0x08,     // focal-power mode needs temperature limits (PwTA) first
};
constexpr std::uint8_t kKnownStatusBits = 0x0F;
// Throws LensError naming every known bit set (kind temperature for the temperature bit, out_of_range for the
// focal-power bits, device_error for missing limits); unknown bits alone do not throw.
void check_lens_status(std::uint8_t status, std::string_view command);
std::string describe_lens_status(std::uint8_t status);  // "temperature outside user range, ..." or "ok"

// One exchange: what goes on the wire and what shape the reply has.
struct LensRequest {
  std::string name;         // for messages: "PwDA", "H", ...
  LensBytes wire;           // payload + CRC (the handshake has no CRC)
  std::string echo;         // the letters the reply starts with; empty = the device sends no reply
  std::size_t data_length = 0;  // reply bytes between the echo and the CRC
  std::size_t reply_length() const { return echo.empty() ? 0 : echo.size() + data_length + 4; }
};

inline constexpr std::string_view kHandshake = "Start";
inline constexpr std::string_view kHandshakeReply = "Ready\r\n";

LensBytes with_crc(LensBytes payload);

LensRequest firmware_type_request();                    // H
LensRequest firmware_version_request();                 // V 00
LensRequest device_id_request();                        // IR + 8 x 00
LensRequest serial_number_request();                    // X
LensRequest focal_power_mode_request();                 // MwCA
LensRequest query_mode_request();                       // MMA
LensRequest set_focal_power_request(double power_dpt, LensFirmware firmware);  // PwDA raw 00 00: no reply
LensRequest read_focal_power_request();                 // PrDA 00 00 00 00
LensRequest temperature_request();                      // TCA
LensRequest temperature_limits_request(double lower_c, double upper_c);  // PwTA upper*16 lower*16

// The signal generator's triangle (continuous sweep). ASSUMPTION, not in the reference (which gives only MwQA and
// MMA answer 3): the swing and frequency commands follow the public Lens Driver 4 drivers —
//   PwUA + i16 BE upper + 00 00,  PwLA + i16 BE lower + 00 00  (focal power encoded as for PwDA, by firmware type)
//   PwFA + u32 BE frequency in mHz
// each + CRC, and neither they nor MwQA are answered (the driver verifies the mode with MMA). All of it is built in
// triangle_requests() alone, so a correction from hardware is one edit there.
struct TriangleRequests {
  LensRequest upper, lower, frequency, mode;  // sent in this order
  std::uint32_t frequency_mhz = 0;            // what PwFA carries (the period rounded to the protocol's mHz)
};
// period_s > 0 and low_dpt < high_dpt, else LensError(out_of_range); a frequency that rounds to 0 mHz or does
// not fit u32 is refused too.
TriangleRequests triangle_requests(double low_dpt, double high_dpt, double period_s, LensFirmware firmware);
inline constexpr std::string_view kTriangleSwingUpper = "PwUA", kTriangleSwingLower = "PwLA",
                                  kTriangleFrequency = "PwFA", kTriangleMode = "MwQA";
std::uint32_t read_u32_be(std::span<const std::uint8_t> data, std::size_t at);

// Checks a complete reply against its request (length, echo, CRC, "\r\n") and returns its data bytes.
// Throws LensError(bad_reply) saying which check failed.
LensBytes check_reply(const LensRequest& request, std::span<const std::uint8_t> reply);

struct FirmwareVersion {
  int major = 0, minor = 0, build = 0, revision = 0;
  std::string to_string() const;  // "major.minor.build.revision"
};
struct FocalPowerRange {
  std::uint8_t status = 0;
  double max_dpt = 0, min_dpt = 0;
};
enum class LensMode { current = 1, sine = 2, triangle = 3, rectangle = 4, focal_power = 5, analog = 6, position = 7 };

// Parsers of checked data (check_reply's result); each throws LensError(bad_reply) on a value out of the protocol.
LensFirmware parse_firmware_type(std::span<const std::uint8_t> data);
FirmwareVersion parse_firmware_version(std::span<const std::uint8_t> data);
std::string parse_ascii8(std::span<const std::uint8_t> data);   // serial number / device id
FocalPowerRange parse_focal_power_range(std::span<const std::uint8_t> data, LensFirmware firmware);  // MwCA, PwTA
LensMode parse_mode(std::span<const std::uint8_t> data);
double parse_focal_power(std::span<const std::uint8_t> data, LensFirmware firmware);  // PrDA
double parse_temperature(std::span<const std::uint8_t> data);                         // TCA

// Big-endian 16-bit fields, as the protocol sends them.
std::int16_t read_i16_be(std::span<const std::uint8_t> data, std::size_t at);
void append_i16_be(LensBytes& out, std::int16_t value);

// "50 77 44 41" — for messages about bytes.
std::string hex_bytes(std::span<const std::uint8_t> bytes);

}  // namespace focusdepth
