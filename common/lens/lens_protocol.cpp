#include "lens/lens_protocol.hpp"

#include <cmath>
#include <cstdio>
#include <limits>

#include "lens/crc16.hpp"

namespace focusdepth {
namespace {

constexpr double kPowerScale = 200.0;   // raw counts per diopter
constexpr double kTypeAOffsetDpt = 5.0; // type A: raw = (dpt + 5) * 200
constexpr double kTemperatureScale = 16.0;

LensRequest request(std::string name, std::string_view payload, std::string echo, std::size_t data_length) {
  LensRequest r;
  r.name = std::move(name);
  r.wire = with_crc(LensBytes(payload.begin(), payload.end()));
  r.echo = std::move(echo);
  r.data_length = data_length;
  return r;
}

void expect_length(std::span<const std::uint8_t> data, std::size_t n, const char* what) {
  if (data.size() != n) {
    throw LensError(LensErrorKind::bad_reply, std::string(what) + " reply: " + std::to_string(data.size()) +
                                                  " data bytes, expected " + std::to_string(n));
  }
}

std::int16_t to_i16(double value, const std::string& what) {
  const double r = std::round(value);
  if (!std::isfinite(r) || r < std::numeric_limits<std::int16_t>::min() || r > std::numeric_limits<std::int16_t>::max()) {
    throw LensError(LensErrorKind::out_of_range, what + " does not fit the protocol's 16-bit field");
  }
  return static_cast<std::int16_t>(r);
}

}  // namespace

const char* to_string(LensErrorKind kind) {
  switch (kind) {
    case LensErrorKind::timeout: return "timeout";
    case LensErrorKind::bad_reply: return "bad reply";
    case LensErrorKind::out_of_range: return "out of range";
    case LensErrorKind::temperature: return "temperature";
    case LensErrorKind::not_connected: return "not connected";
    case LensErrorKind::device_error: return "device error";
  }
  return "unknown";
}

std::optional<LensFirmware> lens_firmware_from_letter(char letter) {
  switch (letter) {
    case 'A': return LensFirmware::A;
    case 'B': return LensFirmware::B;
    case 'C': return LensFirmware::C;
    case 'E': return LensFirmware::E;
    case 'F': return LensFirmware::F;
    default: return std::nullopt;
  }
}

char to_letter(LensFirmware firmware) { return static_cast<char>(firmware); }

std::int16_t encode_focal_power(double power_dpt, LensFirmware firmware) {
  const double offset = firmware == LensFirmware::A ? kTypeAOffsetDpt : 0.0;
  return to_i16((power_dpt + offset) * kPowerScale, "focal power " + std::to_string(power_dpt) + " dpt");
}

double decode_focal_power(std::int16_t raw, LensFirmware firmware) {
  const double offset = firmware == LensFirmware::A ? kTypeAOffsetDpt : 0.0;
  return raw / kPowerScale - offset;
}

std::int16_t encode_temperature(double celsius) {
  return to_i16(celsius * kTemperatureScale, "temperature " + std::to_string(celsius) + " degC");
}

double decode_temperature(std::int16_t raw) { return raw / kTemperatureScale; }

std::string describe_lens_status(std::uint8_t status) {
  std::string out;
  auto add = [&](const std::string& s) {
    if (!out.empty()) out.append(", ");
    out.append(s);
  };
  if (status & kStatusTemperatureOutOfRange) add("temperature outside the user range");
  if (status & kStatusPowerOutsideGuaranteed) add("focal power outside the guaranteed range");
  if (status & kStatusTargetUnreachable) add("target focal power cannot be reached");
  if (status & kStatusNoTemperatureLimits) add("no temperature limits set");
  if (status & ~kKnownStatusBits) {
    char buf[8];
    std::snprintf(buf, sizeof buf, "0x%02X", static_cast<unsigned>(status & ~kKnownStatusBits));
    add(std::string("unknown status bits ") + buf);
  }
  return out.empty() ? "ok" : out;
}

void check_lens_status(std::uint8_t status, std::string_view command) {
  const std::uint8_t known = status & kKnownStatusBits;
  if (known == 0) return;
  LensErrorKind kind = LensErrorKind::device_error;
  if (known & kStatusTemperatureOutOfRange) {
    kind = LensErrorKind::temperature;
  } else if (known & (kStatusPowerOutsideGuaranteed | kStatusTargetUnreachable)) {
    kind = LensErrorKind::out_of_range;
  }
  throw LensError(kind, std::string(command) + " status: " + describe_lens_status(status));
}

LensBytes with_crc(LensBytes payload) {
  const std::uint16_t crc = crc16_arc(payload);
  payload.push_back(static_cast<std::uint8_t>(crc & 0xFF));
  payload.push_back(static_cast<std::uint8_t>(crc >> 8));
  return payload;
}

std::int16_t read_i16_be(std::span<const std::uint8_t> data, std::size_t at) {
  return static_cast<std::int16_t>(static_cast<std::uint16_t>(data[at] << 8 | data[at + 1]));
}

void append_i16_be(LensBytes& out, std::int16_t value) {
  const auto u = static_cast<std::uint16_t>(value);
  out.push_back(static_cast<std::uint8_t>(u >> 8));
  out.push_back(static_cast<std::uint8_t>(u & 0xFF));
}

std::string hex_bytes(std::span<const std::uint8_t> bytes) {
  std::string out;
  char buf[4];
  for (std::uint8_t b : bytes) {
    std::snprintf(buf, sizeof buf, "%02X", static_cast<unsigned>(b));
    if (!out.empty()) out.push_back(' ');
    out.append(buf);
  }
  return out;
}

LensRequest firmware_type_request() { return request("H", "H", "H", 1); }
LensRequest firmware_version_request() { return request("V", std::string_view("V\0", 2), "V", 6); }
LensRequest device_id_request() { return request("IR", std::string_view("IR\0\0\0\0\0\0\0\0", 10), "IR", 8); }
LensRequest serial_number_request() { return request("X", "X", "X", 8); }
LensRequest focal_power_mode_request() { return request("MwCA", "MwCA", "MwCA", 5); }
LensRequest query_mode_request() { return request("MMA", "MMA", "MMA", 1); }
LensRequest read_focal_power_request() { return request("PrDA", std::string_view("PrDA\0\0\0\0", 8), "PrDA", 4); }
LensRequest temperature_request() { return request("TCA", "TCA", "TCA", 2); }

LensRequest set_focal_power_request(double power_dpt, LensFirmware firmware) {
  LensBytes payload{'P', 'w', 'D', 'A'};
  append_i16_be(payload, encode_focal_power(power_dpt, firmware));
  payload.push_back(0);
  payload.push_back(0);
  LensRequest r;
  r.name = "PwDA";
  r.wire = with_crc(std::move(payload));
  return r;
}

LensRequest temperature_limits_request(double lower_c, double upper_c) {
  if (!(lower_c < upper_c)) {
    throw LensError(LensErrorKind::out_of_range, "temperature limits: lower " + std::to_string(lower_c) +
                                                     " degC must be below upper " + std::to_string(upper_c));
  }
  LensBytes payload{'P', 'w', 'T', 'A'};
  append_i16_be(payload, encode_temperature(upper_c));
  append_i16_be(payload, encode_temperature(lower_c));
  LensRequest r;
  r.name = "PwTA";
  r.wire = with_crc(std::move(payload));
  r.echo = "PwTA";
  r.data_length = 5;
  return r;
}

namespace {

LensRequest swing_request(std::string_view name, double power_dpt, LensFirmware firmware) {
  LensBytes payload(name.begin(), name.end());
  append_i16_be(payload, encode_focal_power(power_dpt, firmware));
  payload.push_back(0);
  payload.push_back(0);
  LensRequest r;
  r.name = std::string(name);
  r.wire = with_crc(std::move(payload));
  return r;
}

}  // namespace

std::uint32_t read_u32_be(std::span<const std::uint8_t> data, std::size_t at) {
  return static_cast<std::uint32_t>(data[at]) << 24 | static_cast<std::uint32_t>(data[at + 1]) << 16 |
         static_cast<std::uint32_t>(data[at + 2]) << 8 | static_cast<std::uint32_t>(data[at + 3]);
}

TriangleRequests triangle_requests(double low_dpt, double high_dpt, double period_s, LensFirmware firmware) {
  if (!(std::isfinite(low_dpt) && std::isfinite(high_dpt) && low_dpt < high_dpt)) {
    throw LensError(LensErrorKind::out_of_range, "triangle: low " + std::to_string(low_dpt) +
                                                     " dpt must be below high " + std::to_string(high_dpt) + " dpt");
  }
  const double mhz = std::isfinite(period_s) && period_s > 0 ? std::round(1000.0 / period_s) : 0.0;
  if (!(mhz >= 1.0 && mhz <= std::numeric_limits<std::uint32_t>::max())) {
    throw LensError(LensErrorKind::out_of_range, "triangle: period " + std::to_string(period_s) +
                                                     " s gives no frequency the protocol can carry (1 mHz .. 4.29 MHz)");
  }
  TriangleRequests t;
  t.upper = swing_request(kTriangleSwingUpper, high_dpt, firmware);
  t.lower = swing_request(kTriangleSwingLower, low_dpt, firmware);
  t.frequency_mhz = static_cast<std::uint32_t>(mhz);
  LensBytes payload(kTriangleFrequency.begin(), kTriangleFrequency.end());
  for (int shift = 24; shift >= 0; shift -= 8) payload.push_back(static_cast<std::uint8_t>(t.frequency_mhz >> shift));
  t.frequency.name = std::string(kTriangleFrequency);
  t.frequency.wire = with_crc(std::move(payload));
  t.mode = request(std::string(kTriangleMode), kTriangleMode, "", 0);
  return t;
}

LensBytes check_reply(const LensRequest& req, std::span<const std::uint8_t> reply) {
  const std::string what = req.name + " reply [" + hex_bytes(reply) + "]";
  if (reply.size() != req.reply_length()) {
    throw LensError(LensErrorKind::bad_reply, what + ": " + std::to_string(reply.size()) + " bytes, expected " +
                                                  std::to_string(req.reply_length()));
  }
  const std::size_t body = req.echo.size() + req.data_length;
  if (!std::equal(req.echo.begin(), req.echo.end(), reply.begin())) {
    throw LensError(LensErrorKind::bad_reply, what + ": does not echo '" + req.echo + "'");
  }
  const std::uint16_t crc = crc16_arc(reply.first(body));
  if (reply[body] != (crc & 0xFF) || reply[body + 1] != (crc >> 8)) {
    throw LensError(LensErrorKind::bad_reply, what + ": CRC mismatch");
  }
  if (reply[body + 2] != '\r' || reply[body + 3] != '\n') {
    throw LensError(LensErrorKind::bad_reply, what + ": not terminated by CR LF");
  }
  return LensBytes(reply.begin() + static_cast<std::ptrdiff_t>(req.echo.size()),
                   reply.begin() + static_cast<std::ptrdiff_t>(body));
}

LensFirmware parse_firmware_type(std::span<const std::uint8_t> data) {
  expect_length(data, 1, "H");
  const auto fw = lens_firmware_from_letter(static_cast<char>(data[0]));
  if (!fw) {
    throw LensError(LensErrorKind::bad_reply, "H reply: unknown firmware type [" + hex_bytes(data) + "]");
  }
  return *fw;
}

FirmwareVersion parse_firmware_version(std::span<const std::uint8_t> data) {
  expect_length(data, 6, "V");
  return FirmwareVersion{data[0], data[1], static_cast<std::uint16_t>(read_i16_be(data, 2)),
                         static_cast<std::uint16_t>(read_i16_be(data, 4))};
}

std::string FirmwareVersion::to_string() const {
  return std::to_string(major) + "." + std::to_string(minor) + "." + std::to_string(build) + "." +
         std::to_string(revision);
}

std::string parse_ascii8(std::span<const std::uint8_t> data) {
  expect_length(data, 8, "X/IR");
  std::string s;
  for (std::uint8_t c : data) {
    if (c == 0) break;  // shorter ids are zero-padded
    if (c < 0x20 || c > 0x7E) {
      throw LensError(LensErrorKind::bad_reply, "X/IR reply: not printable ASCII [" + hex_bytes(data) + "]");
    }
    s.push_back(static_cast<char>(c));
  }
  return s;
}

FocalPowerRange parse_focal_power_range(std::span<const std::uint8_t> data, LensFirmware firmware) {
  expect_length(data, 5, "MwCA/PwTA");
  FocalPowerRange r;
  r.status = data[0];
  r.max_dpt = decode_focal_power(read_i16_be(data, 1), firmware);
  r.min_dpt = decode_focal_power(read_i16_be(data, 3), firmware);
  if (r.min_dpt > r.max_dpt) {
    throw LensError(LensErrorKind::bad_reply, "MwCA/PwTA reply: minimum focal power " + std::to_string(r.min_dpt) +
                                                  " above maximum " + std::to_string(r.max_dpt));
  }
  return r;
}

LensMode parse_mode(std::span<const std::uint8_t> data) {
  expect_length(data, 1, "MMA");
  if (data[0] < 1 || data[0] > 7) {
    throw LensError(LensErrorKind::bad_reply, "MMA reply: unknown mode " + std::to_string(data[0]));
  }
  return static_cast<LensMode>(data[0]);
}

double parse_focal_power(std::span<const std::uint8_t> data, LensFirmware firmware) {
  expect_length(data, 4, "PrDA");
  return decode_focal_power(read_i16_be(data, 2), firmware);
}

double parse_temperature(std::span<const std::uint8_t> data) {
  expect_length(data, 2, "TCA");
  return decode_temperature(read_i16_be(data, 0));
}

}  // namespace focusdepth
