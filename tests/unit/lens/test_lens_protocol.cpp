// The Lens Driver 4 codec: CRC vectors from the reference, encoders, strict reply checks, status bits, both
// focal-power encodings.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>

#include "lens/crc16.hpp"
#include "lens/lens_protocol.hpp"
#include "lens_error_of.hpp"

namespace focusdepth {
namespace {

LensBytes bytes(std::initializer_list<int> v) {
  LensBytes out;
  for (int b : v) out.push_back(static_cast<std::uint8_t>(b));
  return out;
}

LensBytes ascii(std::string_view s) { return LensBytes(s.begin(), s.end()); }

// A reply as the device frames it: payload, CRC low byte first, CR LF.
LensBytes device_reply(LensBytes payload) {
  LensBytes r = with_crc(std::move(payload));
  r.push_back('\r');
  r.push_back('\n');
  return r;
}

TEST(Crc16Arc, ReferenceVectors) {
  EXPECT_EQ(with_crc(ascii("MwDA")), bytes({'M', 'w', 'D', 'A', 0x54, 0x46}));
  EXPECT_EQ(with_crc(ascii("MwCA")), bytes({'M', 'w', 'C', 'A', 0x56, 0x76}));
  EXPECT_EQ(crc16_arc(bytes({0x50, 0x77, 0x44, 0x41, 0x07, 0xD0, 0x00, 0x00})), 0xFD31);
  EXPECT_EQ(crc16_arc(bytes({0x50, 0x77, 0x54, 0x41, 0x02, 0x30, 0x01, 0x40})), 0x3732);
  EXPECT_EQ(crc16_arc(ascii("123456789")), 0xBB3D);  // the catalogue check value of CRC-16/ARC
}

TEST(LensEncoders, SetFocalPowerEncodesByFirmware) {
  // raw 2000 = 10 dpt on type B..F, 5 dpt on type A ((5 + 5) * 200).
  const LensBytes expected = bytes({0x50, 0x77, 0x44, 0x41, 0x07, 0xD0, 0x00, 0x00, 0x31, 0xFD});
  EXPECT_EQ(set_focal_power_request(10.0, LensFirmware::B).wire, expected);
  EXPECT_EQ(set_focal_power_request(5.0, LensFirmware::A).wire, expected);
  EXPECT_TRUE(set_focal_power_request(5.0, LensFirmware::A).echo.empty()) << "PwDA has no reply";
  EXPECT_EQ(encode_focal_power(-2.5, LensFirmware::C), -500);
  EXPECT_EQ(encode_focal_power(-2.5, LensFirmware::A), 500);
  EXPECT_DOUBLE_EQ(decode_focal_power(4840, LensFirmware::A), 19.2);
  EXPECT_DOUBLE_EQ(decode_focal_power(4840, LensFirmware::E), 24.2);
}

TEST(LensEncoders, TemperatureLimitsMatchTheReference) {
  // upper 35 degC (0x0230 = 560 = 35 * 16), lower 20 degC (0x0140).
  EXPECT_EQ(temperature_limits_request(20.0, 35.0).wire,
            bytes({0x50, 0x77, 0x54, 0x41, 0x02, 0x30, 0x01, 0x40, 0x32, 0x37}));
  LensErrorKind kind{};
  EXPECT_NE(error_of([] { temperature_limits_request(40.0, 35.0); }, &kind).find("below upper"), std::string::npos);
  EXPECT_EQ(kind, LensErrorKind::out_of_range);
}

TEST(LensEncoders, OtherCommandsCarryTheirCrc) {
  EXPECT_EQ(focal_power_mode_request().wire, bytes({'M', 'w', 'C', 'A', 0x56, 0x76}));
  EXPECT_EQ(firmware_version_request().wire.size(), 4u);
  EXPECT_EQ(device_id_request().wire.size(), 12u);
  EXPECT_EQ(read_focal_power_request().wire.size(), 10u);
  for (const LensRequest& r : {firmware_type_request(), serial_number_request(), temperature_request(),
                               query_mode_request(), read_focal_power_request()}) {
    const LensBytes payload(r.wire.begin(), r.wire.end() - 2);
    EXPECT_EQ(with_crc(payload), r.wire) << r.name;
  }
}

TEST(LensEncoders, UnrepresentableValuesAreRefusedNotWrapped) {
  LensErrorKind kind{};
  EXPECT_FALSE(error_of([] { encode_focal_power(200.0, LensFirmware::B); }, &kind).empty());
  EXPECT_EQ(kind, LensErrorKind::out_of_range);
  EXPECT_FALSE(error_of([] { encode_focal_power(std::nan(""), LensFirmware::B); }).empty());
  EXPECT_FALSE(error_of([] { encode_temperature(3000.0); }).empty());
}

// The triangle's swing and frequency commands (an assumption from the public drivers, see triangle_requests()):
// bytes and CRCs computed independently of crc16.cpp. 10 .. 18 dpt at 10 Hz.
TEST(LensEncoders, TriangleRequestsAreByteExactOnBothEncodings) {
  const TriangleRequests a = triangle_requests(10.0, 18.0, 0.1, LensFirmware::A);  // raw (dpt + 5) * 200
  EXPECT_EQ(a.upper.wire, bytes({0x50, 0x77, 0x55, 0x41, 0x11, 0xF8, 0x00, 0x00, 0xB6, 0xFC}));  // 4600
  EXPECT_EQ(a.lower.wire, bytes({0x50, 0x77, 0x4C, 0x41, 0x0B, 0xB8, 0x00, 0x00, 0xB2, 0x39}));  // 3000
  const TriangleRequests b = triangle_requests(10.0, 18.0, 0.1, LensFirmware::B);  // raw dpt * 200
  EXPECT_EQ(b.upper.wire, bytes({0x50, 0x77, 0x55, 0x41, 0x0E, 0x10, 0x00, 0x00, 0x31, 0x1C}));  // 3600
  EXPECT_EQ(b.lower.wire, bytes({0x50, 0x77, 0x4C, 0x41, 0x07, 0xD0, 0x00, 0x00, 0x30, 0xB5}));  // 2000
  for (const TriangleRequests* t : {&a, &b}) {
    EXPECT_EQ(t->frequency_mhz, 10000u);
    EXPECT_EQ(t->frequency.wire, bytes({0x50, 0x77, 0x46, 0x41, 0x00, 0x00, 0x27, 0x10, 0x2A, 0xAE}));
    EXPECT_EQ(t->mode.wire, bytes({0x4D, 0x77, 0x51, 0x41, 0x5A, 0xD6}));
    for (const LensRequest* r : {&t->upper, &t->lower, &t->frequency, &t->mode}) {
      EXPECT_TRUE(r->echo.empty()) << r->name << " is not answered";
    }
  }
  EXPECT_EQ(triangle_requests(10.0, 18.0, 3.0, LensFirmware::B).frequency_mhz, 333u);  // rounded to whole mHz
}

TEST(LensEncoders, BadTriangleParametersAreRefused) {
  LensErrorKind kind{};
  EXPECT_NE(error_of([] { triangle_requests(18.0, 10.0, 0.1, LensFirmware::B); }, &kind).find("must be below"),
            std::string::npos);
  EXPECT_EQ(kind, LensErrorKind::out_of_range);
  EXPECT_NE(error_of([] { triangle_requests(10.0, 18.0, 0.0, LensFirmware::B); }).find("period"), std::string::npos);
  EXPECT_NE(error_of([] { triangle_requests(10.0, 18.0, 1e4, LensFirmware::B); }).find("period"), std::string::npos);
  EXPECT_FALSE(error_of([] { triangle_requests(10.0, 200.0, 0.1, LensFirmware::B); }).empty());  // no int16
}

TEST(LensReplies, GoodRepliesParse) {
  EXPECT_EQ(parse_firmware_type(check_reply(firmware_type_request(), device_reply(ascii("HA")))), LensFirmware::A);
  const auto v = parse_firmware_version(
      check_reply(firmware_version_request(), device_reply(bytes({'V', 1, 9, 0x01, 0x02, 0x00, 0x03}))));
  EXPECT_EQ(v.to_string(), "1.9.258.3");
  EXPECT_EQ(parse_ascii8(check_reply(serial_number_request(), device_reply(ascii("XAB123456")))), "AB123456");
  // MwCA: status 0, max 20 dpt, min 8.3 dpt, type A: (20+5)*200 = 5000 = 0x1388, (8.3+5)*200 = 2660 = 0x0A64.
  const auto range = parse_focal_power_range(
      check_reply(focal_power_mode_request(), device_reply(bytes({'M', 'w', 'C', 'A', 0, 0x13, 0x88, 0x0A, 0x64}))),
      LensFirmware::A);
  EXPECT_EQ(range.status, 0);
  EXPECT_DOUBLE_EQ(range.max_dpt, 20.0);
  EXPECT_DOUBLE_EQ(range.min_dpt, 8.3);
  EXPECT_DOUBLE_EQ(parse_focal_power(check_reply(read_focal_power_request(),
                                                 device_reply(bytes({'P', 'r', 'D', 'A', 0, 0, 0x07, 0xD0}))),
                                     LensFirmware::B),
                   10.0);
  // 0x01E0 = 480 -> 30 degC; negative temperatures are two's complement.
  EXPECT_DOUBLE_EQ(parse_temperature(check_reply(temperature_request(), device_reply(bytes({'T', 'C', 'A', 0x01, 0xE0})))),
                   30.0);
  EXPECT_DOUBLE_EQ(parse_temperature(check_reply(temperature_request(), device_reply(bytes({'T', 'C', 'A', 0xFF, 0xF0})))),
                   -1.0);
  EXPECT_EQ(parse_mode(check_reply(query_mode_request(), device_reply(bytes({'M', 'M', 'A', 5})))),
            LensMode::focal_power);
}

TEST(LensReplies, EveryCorruptionIsItsOwnError) {
  const LensRequest h = firmware_type_request();
  LensBytes good = device_reply(ascii("HA"));
  LensErrorKind kind{};

  LensBytes bad_crc = good;
  bad_crc[2] ^= 0x01;
  EXPECT_NE(error_of([&] { check_reply(h, bad_crc); }, &kind).find("CRC mismatch"), std::string::npos);
  EXPECT_EQ(kind, LensErrorKind::bad_reply);

  EXPECT_NE(error_of([&] { check_reply(h, device_reply(ascii("VA"))); }).find("does not echo 'H'"), std::string::npos);

  EXPECT_NE(error_of([&] { check_reply(h, std::span(good).first(5)); }).find("5 bytes, expected 6"), std::string::npos);

  LensBytes no_crlf = good;
  no_crlf[5] = 'x';
  EXPECT_NE(error_of([&] { check_reply(h, no_crlf); }).find("CR LF"), std::string::npos);

  EXPECT_NE(error_of([&] { parse_firmware_type(check_reply(h, device_reply(ascii("HZ")))); }).find("unknown firmware"),
            std::string::npos);
  EXPECT_NE(error_of([&] { parse_mode(check_reply(query_mode_request(), device_reply(bytes({'M', 'M', 'A', 9})))); })
                .find("unknown mode 9"),
            std::string::npos);
  EXPECT_NE(error_of([&] { parse_ascii8(check_reply(serial_number_request(), device_reply(bytes({'X', 'A', 1, 2, 3, 4, 5, 6, 7})))); })
                .find("not printable"),
            std::string::npos);
  // A range whose minimum exceeds its maximum is a broken reply, not a lens.
  EXPECT_NE(error_of([&] {
              parse_focal_power_range(check_reply(focal_power_mode_request(),
                                                  device_reply(bytes({'M', 'w', 'C', 'A', 0, 0x00, 0x10, 0x10, 0x00}))),
                                      LensFirmware::B);
            }).find("above maximum"),
            std::string::npos);
}

TEST(LensStatus, EachBitIsANamedError) {
  LensErrorKind kind{};
  EXPECT_NE(error_of([] { check_lens_status(kStatusTemperatureOutOfRange, "MwCA"); }, &kind).find("temperature outside"),
            std::string::npos);
  EXPECT_EQ(kind, LensErrorKind::temperature);
  EXPECT_NE(error_of([] { check_lens_status(kStatusPowerOutsideGuaranteed, "MwCA"); }, &kind).find("guaranteed range"),
            std::string::npos);
  EXPECT_EQ(kind, LensErrorKind::out_of_range);
  EXPECT_NE(error_of([] { check_lens_status(kStatusTargetUnreachable, "MwCA"); }, &kind).find("cannot be reached"),
            std::string::npos);
  EXPECT_EQ(kind, LensErrorKind::out_of_range);
  EXPECT_NE(error_of([] { check_lens_status(kStatusNoTemperatureLimits, "MwCA"); }, &kind).find("no temperature limits"),
            std::string::npos);
  EXPECT_EQ(kind, LensErrorKind::device_error);
  // Several bits: all named in one message.
  const std::string both = error_of([] { check_lens_status(kStatusTemperatureOutOfRange | kStatusTargetUnreachable, "PwTA"); });
  EXPECT_NE(both.find("PwTA status: temperature outside"), std::string::npos) << both;
  EXPECT_NE(both.find("cannot be reached"), std::string::npos) << both;
  // Unknown bits alone are tolerated, and described.
  EXPECT_EQ(error_of([] { check_lens_status(0x80, "MwCA"); }), "");
  EXPECT_EQ(describe_lens_status(0x80), "unknown status bits 0x80");
  EXPECT_EQ(describe_lens_status(0), "ok");
}

TEST(LensFirmwareLetters, KnownLettersOnly) {
  for (char c : std::string("ABCEF")) EXPECT_EQ(to_letter(*lens_firmware_from_letter(c)), c);
  EXPECT_FALSE(lens_firmware_from_letter('D'));
  EXPECT_FALSE(lens_firmware_from_letter('a'));
}

}  // namespace
}  // namespace focusdepth
