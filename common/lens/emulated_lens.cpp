#include "lens/emulated_lens.hpp"

#include <algorithm>
#include <array>

#include "lens/crc16.hpp"

namespace focusdepth {
namespace {

struct CommandShape {
  std::string_view prefix;
  std::size_t payload;  // bytes before the CRC, prefix included
};

// Every command the model knows, with its payload length (reference table).
constexpr std::array<CommandShape, 15> kCommands{{{"H", 1},
                                                  {kTriangleSwingUpper, 8},
                                                  {kTriangleSwingLower, 8},
                                                  {kTriangleFrequency, 8},
                                                  {kTriangleMode, 4},
                                                  {"V", 2},
                                                  {"X", 1},
                                                  {"IR", 10},
                                                  {"MwCA", 4},
                                                  {"MwDA", 4},
                                                  {"MMA", 3},
                                                  {"PwDA", 8},
                                                  {"PrDA", 8},
                                                  {"TCA", 3},
                                                  {"PwTA", 8}}};

bool starts_with(const LensBytes& b, std::string_view p) {
  return b.size() >= p.size() && std::equal(p.begin(), p.end(), b.begin());
}

// True if `b` could still grow into `p` (b is a prefix of p).
bool could_become(const LensBytes& b, std::string_view p) {
  return b.size() < p.size() && std::equal(b.begin(), b.end(), p.begin());
}

}  // namespace

EmulatedLens::EmulatedLens(EmulatedLensConfig config, std::function<Clock::time_point()> now)
    : config_(std::move(config)), now_(std::move(now)) {
  previous_dpt_ = target_dpt_ = std::clamp(0.0, config_.min_dpt, config_.max_dpt);
  set_at_ = now_();
}

double EmulatedLens::seconds(Clock::time_point t) {
  return std::chrono::duration<double>(t.time_since_epoch()).count();
}

double EmulatedLens::applied_power_dpt() const {
  if (triangle_) return triangle_->power_at(seconds(now_()));
  return optical_state().power_at(now_());  // one settle rule for the device and the camera that watches it
}

EmulatedLensOptics EmulatedLens::optical_state() const {
  EmulatedLensOptics o;
  o.previous_dpt = previous_dpt_;
  o.target_dpt = target_dpt_;
  o.set_at = set_at_;
  o.settle = config_.settle;
  o.waveform = triangle_.has_value();
  return o;
}

bool EmulatedLens::start_triangle() {
  if (!limits_c_ || !swing_upper_dpt_ || !swing_lower_dpt_ || frequency_mhz_ == 0) return false;
  const double lo = *swing_lower_dpt_, hi = *swing_upper_dpt_;
  if (!(lo < hi && lo >= config_.min_dpt && hi <= config_.max_dpt)) return false;
  triangle_.emplace(lo, hi, 1000.0 / frequency_mhz_, seconds(now_()));
  focal_power_mode_ = false;
  return true;
}

std::uint8_t EmulatedLens::status() const {
  std::uint8_t s = 0;
  if (!limits_c_) return kStatusNoTemperatureLimits;
  if (config_.temperature_c < limits_c_->first || config_.temperature_c > limits_c_->second) {
    s |= kStatusTemperatureOutOfRange;
  }
  return s;
}

LensBytes EmulatedLens::reply(std::string_view echo, const LensBytes& data) {
  LensBytes out(echo.begin(), echo.end());
  out.insert(out.end(), data.begin(), data.end());
  out = with_crc(std::move(out));
  ++replies_;
  if (config_.bad_crc_every > 0 && replies_ % config_.bad_crc_every == 0) out[out.size() - 1] ^= 0x5A;
  out.push_back('\r');
  out.push_back('\n');
  return out;
}

LensBytes EmulatedLens::focal_range_reply(std::string_view echo) {
  LensBytes data{status()};
  append_i16_be(data, encode_focal_power(config_.max_dpt, config_.firmware));
  append_i16_be(data, encode_focal_power(config_.min_dpt, config_.firmware));
  return reply(echo, data);
}

LensBytes EmulatedLens::handle(const LensBytes& c) {
  if (starts_with(c, "H")) return reply("H", {static_cast<std::uint8_t>(to_letter(config_.firmware))});
  if (starts_with(c, "V")) {
    LensBytes d{static_cast<std::uint8_t>(config_.version.major), static_cast<std::uint8_t>(config_.version.minor)};
    append_i16_be(d, static_cast<std::int16_t>(config_.version.build));
    append_i16_be(d, static_cast<std::int16_t>(config_.version.revision));
    return reply("V", d);
  }
  if (starts_with(c, "X") || starts_with(c, "IR")) {
    LensBytes d(8, 0);
    std::copy_n(config_.serial.begin(), std::min<std::size_t>(8, config_.serial.size()), d.begin());
    return reply(starts_with(c, "X") ? "X" : "IR", d);
  }
  if (starts_with(c, "PwTA")) {
    limits_c_ = {decode_temperature(read_i16_be(c, 6)), decode_temperature(read_i16_be(c, 4))};
    return focal_range_reply("PwTA");
  }
  if (starts_with(c, kTriangleSwingUpper) || starts_with(c, kTriangleSwingLower)) {
    const double dpt = decode_focal_power(read_i16_be(c, 4), config_.firmware);
    (starts_with(c, kTriangleSwingUpper) ? swing_upper_dpt_ : swing_lower_dpt_) = dpt;
    return {};
  }
  if (starts_with(c, kTriangleFrequency)) {
    frequency_mhz_ = read_u32_be(c, 4);
    return {};
  }
  if (starts_with(c, kTriangleMode)) {
    start_triangle();
    return {};
  }
  if (starts_with(c, "MwCA")) {
    if (triangle_) {  // hold where the waveform is
      previous_dpt_ = target_dpt_ = applied_power_dpt();
      set_at_ = now_();
      triangle_.reset();
    }
    const LensBytes r = focal_range_reply("MwCA");
    focal_power_mode_ = limits_c_.has_value();  // the device refuses the mode without limits (status says why)
    return r;
  }
  if (starts_with(c, "MwDA")) {
    focal_power_mode_ = false;
    triangle_.reset();
    return reply("MwDA", {});
  }
  if (starts_with(c, "MMA")) {
    const LensMode mode = triangle_ ? LensMode::triangle : focal_power_mode_ ? LensMode::focal_power : LensMode::current;
    return reply("MMA", {static_cast<std::uint8_t>(mode)});
  }
  if (starts_with(c, "PwDA")) {
    const double dpt = decode_focal_power(read_i16_be(c, 4), config_.firmware);
    // Outside focal-power mode or outside the range the device keeps its focal power: a read-back shows it.
    if (focal_power_mode_ && dpt >= config_.min_dpt && dpt <= config_.max_dpt) {
      previous_dpt_ = applied_power_dpt();
      target_dpt_ = dpt;
      set_at_ = now_();
    }
    return {};
  }
  if (starts_with(c, "PrDA")) {
    LensBytes d{0, 0};
    append_i16_be(d, encode_focal_power(applied_power_dpt(), config_.firmware));
    return reply("PrDA", d);
  }
  if (starts_with(c, "TCA")) {
    LensBytes d;
    append_i16_be(d, encode_temperature(config_.temperature_c));
    return reply("TCA", d);
  }
  return {};
}

LensBytes EmulatedLens::receive(std::span<const std::uint8_t> bytes) {
  pending_.insert(pending_.end(), bytes.begin(), bytes.end());
  LensBytes out;
  while (!pending_.empty()) {
    if (starts_with(pending_, kHandshake)) {
      pending_.erase(pending_.begin(), pending_.begin() + static_cast<std::ptrdiff_t>(kHandshake.size()));
      if (!silent()) out.insert(out.end(), kHandshakeReply.begin(), kHandshakeReply.end());
      continue;
    }
    const CommandShape* shape = nullptr;
    bool incomplete = could_become(pending_, kHandshake);
    for (const auto& s : kCommands) {
      if (starts_with(pending_, s.prefix)) {
        shape = &s;
        break;
      }
      incomplete = incomplete || could_become(pending_, s.prefix);
    }
    if (shape == nullptr) {
      if (incomplete) break;  // wait for more bytes
      pending_.erase(pending_.begin());
      ++discarded_;
      continue;
    }
    const std::size_t total = shape->payload + 2;
    if (pending_.size() < total) break;
    const LensBytes command(pending_.begin(), pending_.begin() + static_cast<std::ptrdiff_t>(shape->payload));
    const std::uint16_t crc = crc16_arc(command);
    const bool crc_ok = pending_[shape->payload] == (crc & 0xFF) && pending_[shape->payload + 1] == (crc >> 8);
    pending_.erase(pending_.begin(), pending_.begin() + static_cast<std::ptrdiff_t>(total));
    if (!crc_ok) {
      ++bad_crcs_;
      continue;
    }
    if (silent()) continue;
    ++commands_;
    const LensBytes r = handle(command);
    out.insert(out.end(), r.begin(), r.end());
  }
  return out;
}

}  // namespace focusdepth
