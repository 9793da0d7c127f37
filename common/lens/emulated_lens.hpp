#pragma once
// A model of the Lens Driver 4 on the device side of the protocol: bytes from the host in, reply bytes out. It
// keeps the state that matters to a session (temperature limits set, focal-power mode, target and applied focal
// power with a settle time, temperature) and can misbehave on purpose for tests. tools/lens_emulator serves it
// on a pseudo-terminal; unit tests drive LensDriver against it directly.
//
// The triangle (signal-generator) mode: PwUA / PwLA / PwFA store the swing and frequency (taking effect at the next
// MwQA); MwQA starts the waveform at the lower swing, rising, at that instant, and PrDA then reads the waveform's
// power now (the drive, no lens lag). Our choice of the device's behaviour on bad parameters (the reference is
// silent): MwQA with no temperature limits, a swing not set, lower >= upper, either outside [min_dpt, max_dpt] or
// frequency 0 is ignored — the device stays in its mode, which MMA shows — and nothing is answered either way.
// MwCA leaves the triangle for focal-power mode, holding the power the waveform had.
#include <chrono>
#include <cstdint>
#include <functional>
#include <optional>
#include <span>
#include <string>

#include "lens/emulated_lens_optics.hpp"
#include "lens/lens_protocol.hpp"
#include "lens/triangle_sweep.hpp"

namespace focusdepth {

struct EmulatedLensConfig {
  LensFirmware firmware = LensFirmware::A;
  double min_dpt = 8.3;          // EL-10-30-C: focal lengths 120 mm .. 50 mm
  double max_dpt = 20.0;
  double temperature_c = 30.0;
  std::chrono::microseconds settle{5000};  // thesis: 5 ms per plane
  std::string serial = "EMU00001";
  FirmwareVersion version{1, 9, 1, 0};
  // Fault injection.
  int bad_crc_every = 0;         // corrupt the CRC of every Nth reply (0: never)
  int silent_after = -1;         // answer nothing (and do nothing) after this many commands (-1: never)
};

class EmulatedLens {
 public:
  using Clock = std::chrono::steady_clock;

  explicit EmulatedLens(EmulatedLensConfig config, std::function<Clock::time_point()> now = Clock::now);

  // Takes bytes the host wrote (any split: partial commands wait for the rest) and returns what the device sends.
  LensBytes receive(std::span<const std::uint8_t> bytes);

  void set_silent(bool silent) { silent_ = silent; }  // like a hung device: reads go unanswered
  bool silent() const { return silent_ || (config_.silent_after >= 0 && commands_ >= config_.silent_after); }
  void set_temperature_c(double c) { config_.temperature_c = c; }

  double applied_power_dpt() const;  // what the lens is at now (the old value until the settle time passed)
  EmulatedLensOptics optical_state() const;  // the same as state, for the simulated camera (emulated_lens_optics.hpp)
  bool focal_power_mode() const { return focal_power_mode_; }
  // The waveform running now (nullopt outside triangle mode); its origin is in seconds of Clock's epoch.
  const std::optional<TriangleSweep>& triangle() const { return triangle_; }
  static double seconds(Clock::time_point t);
  int commands() const { return commands_; }       // well-formed commands taken
  int bad_crcs() const { return bad_crcs_; }       // commands dropped for a bad CRC (no reply, like the device)
  int discarded_bytes() const { return discarded_; }  // bytes that started no known command
  const EmulatedLensConfig& config() const { return config_; }

 private:
  LensBytes handle(const LensBytes& command);  // one complete command with a good CRC
  LensBytes reply(std::string_view echo, const LensBytes& data);
  LensBytes focal_range_reply(std::string_view echo);
  std::uint8_t status() const;

  EmulatedLensConfig config_;
  std::function<Clock::time_point()> now_;
  LensBytes pending_;
  bool silent_ = false;
  int commands_ = 0, replies_ = 0, bad_crcs_ = 0, discarded_ = 0;
  std::optional<std::pair<double, double>> limits_c_;  // lower, upper
  bool focal_power_mode_ = false;
  double previous_dpt_ = 0, target_dpt_ = 0;
  Clock::time_point set_at_{};
  std::optional<double> swing_upper_dpt_, swing_lower_dpt_;
  std::uint32_t frequency_mhz_ = 0;
  std::optional<TriangleSweep> triangle_;
  bool start_triangle();  // MwQA: false (and no change) on bad parameters
};

}  // namespace focusdepth
