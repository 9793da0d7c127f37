// focusdepth lens --device PATH|auto info|set DPT|get|sweep FROM TO STEPS|triangle LOW HIGH PERIOD_MS: talk to an Optotune Lens Driver 4 (or
// lens_emulator) directly, without lens_control: what is connected, and does it go where it is told.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>
#include <optional>
#include <thread>

#include "focusdepth/command.hpp"
#include "program/command_line.hpp"
#include "program/number_text.hpp"
#include "lens/lens_discovery.hpp"
#include "lens/lens_driver.hpp"
#include "lens/lens_error.hpp"
#include "lens/lens_session.hpp"
#include "lens/triangle_sweep.hpp"

namespace focusdepth {
namespace {

const char* const kUsage =
    "usage: focusdepth lens [--device PATH|usb[:SERIAL]|auto] [options] info | set DPT | get | sweep FROM TO STEPS\n"
    "                      | triangle LOW HIGH PERIOD_MS\n"
    "Opens a Lens Driver 4 session (handshake, firmware, serial, temperature limits, focal-power mode), then:\n"
    "  info                 firmware type and version, serial, temperature, mode, focal-power range, limits\n"
    "  set DPT              sets DPT diopters, waits the settle time, reads back; prints the applied value and time\n"
    "  get                  reads the focal power\n"
    "  sweep FROM TO STEPS  STEPS planes evenly from FROM to TO diopters, each set and read back as `set` does\n"
    "  triangle LOW HIGH PERIOD_MS\n"
    "                       starts the signal generator's triangle LOW -> HIGH -> LOW diopters every PERIOD_MS\n"
    "                       (continuous sweep), prints what was applied and --samples read-backs over one period\n"
    "                       with their times and the waveform's value then; the lens keeps running the triangle\n"
    "                       (any other action's session returns it to focal-power mode)\n\n"
    "options:\n"
    "  --device D            a serial device (/dev/ttyACM0, /dev/serial/by-id/..., lens_emulator's pty), usb,\n"
    "                        usb:SERIAL (libusb, 03eb:2018), or auto (by-id Optotune, ttyACM*, then USB; default)\n"
    "  --firmware T          auto | A | B | C | E | F: the type expected (default auto: the device's word)\n"
    "  --temperature-lower C lower temperature limit sent before focal-power mode (default 20)\n"
    "  --temperature-upper C upper temperature limit (default 60)\n"
    "  --settle-ms MS        wait after each set before the read-back (default 5, the thesis's per-plane time)\n"
    "  --timeout-ms MS       reply timeout per exchange (default 100)\n"
    "  --attempts N          tries per exchange before an error (default 3)\n"
    "  --samples N           triangle: read-backs over one period (default 9)\n";

LensSessionOptions config_from(const CommandLine& cl) {
  LensSessionOptions c;
  c.device = cl.value_or("--device", "auto");
  const std::string fw = cl.choice("--firmware", {"auto", "A", "B", "C", "E", "F"}, "auto");
  if (fw != "auto") c.firmware = lens_firmware_from_letter(fw[0]);
  c.temperature_lower_c = cl.double_value("--temperature-lower", c.temperature_lower_c, -40.0, 120.0);
  c.temperature_upper_c = cl.double_value("--temperature-upper", c.temperature_upper_c, -40.0, 120.0);
  if (!(c.temperature_lower_c < c.temperature_upper_c))
    throw UsageError("--temperature-lower must be below --temperature-upper");
  c.settle_time_s = cl.double_value("--settle-ms", 5.0, 0.0, 1000.0) / 1000.0;
  c.reply_timeout_s = cl.double_value("--timeout-ms", 100.0, 1.0, 5000.0) / 1000.0;
  c.attempts = cl.int_value("--attempts", c.attempts, 1, 10);
  return c;
}

double dpt_argument(const std::string& name, const std::string& text) {
  std::size_t used = 0;
  double v = 0;
  try {
    v = std::stod(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used == 0 || used != text.size() || !std::isfinite(v))
    throw UsageError(name + ": '" + text + "' is not a focal power in diopters");
  return v;
}

const char* mode_name(LensMode m) {
  switch (m) {
    case LensMode::current: return "current";
    case LensMode::sine: return "sine";
    case LensMode::triangle: return "triangle";
    case LensMode::rectangle: return "rectangle";
    case LensMode::focal_power: return "focal power";
    case LensMode::analog: return "analog";
    case LensMode::position: return "position";
  }
  return "?";
}

double ms_since(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t).count();
}

int run_info(const LensSessionOptions& c) {
  const auto transport = open_lens_transport(c.device);
  LensDriver driver(*transport, c.driver_options());
  const auto t0 = std::chrono::steady_clock::now();
  const LensInfo info = driver.open();
  const double open_ms = ms_since(t0);
  const double temperature = driver.read_temperature_c();
  const LensMode mode = driver.read_mode();
  std::printf("lens %s (session opened in %.1f ms)\n", transport->describe().c_str(), open_ms);
  std::printf("  firmware      type %c, version %s\n", to_letter(info.firmware), info.version.to_string().c_str());
  std::printf("  serial        %s\n", info.serial.c_str());
  std::printf("  temperature   %.2f degC (limits %.1f..%.1f degC)\n", temperature, c.temperature_lower_c,
              c.temperature_upper_c);
  std::printf("  mode          %s\n", mode_name(mode));
  std::printf("  focal power   %.3f..%.3f dpt (status: %s)\n", info.range.min_dpt, info.range.max_dpt,
              describe_lens_status(info.range.status).c_str());
  return 0;
}

int run_get(const LensSessionOptions& c) {
  const auto transport = open_lens_transport(c.device);
  LensDriver driver(*transport, c.driver_options());
  driver.open();
  const auto t0 = std::chrono::steady_clock::now();
  const double dpt = driver.read_focal_power();
  std::printf("focal power %.3f dpt (read in %.1f ms)\n", dpt, ms_since(t0));
  return 0;
}

// Applies each target through lens_control's own set → settle → read-back; the first failure ends the run.
int run_apply(const LensSessionOptions& c, const std::vector<double>& targets) {
  LensSession core(c, [](const std::string& device) { return open_lens_transport(device); });
  if (!core.connect()) throw LensError(core.last_error_kind(), core.last_error());
  const LensInfo& info = *core.info();
  std::printf("lens %s: firmware %c, serial %s, focal power %.3f..%.3f dpt\n", c.device.c_str(),
              to_letter(info.firmware), info.serial.c_str(), info.range.min_dpt, info.range.max_dpt);
  for (std::size_t i = 0; i < targets.size(); ++i) {
    const auto t0 = std::chrono::steady_clock::now();
    const LensApplyResult r = core.apply(targets[i]);
    const double took_ms = ms_since(t0);
    if (r.error) throw LensError(*r.error, r.message);
    std::printf("plane %zu/%zu  target %8.3f dpt  applied %8.3f dpt  settled in %6.2f ms  (command %6.2f ms)\n",
                i + 1, targets.size(), r.target_dpt, r.applied_dpt, r.settle_time_s * 1000.0, took_ms);
    std::fflush(stdout);
  }
  return 0;
}

// Starts the triangle and samples it: origin of the waveform = the moment the mode was confirmed (MwQA is not
// answered), so "waveform" is our estimate of the drive, good to the few ms of the MMA exchange.
int run_triangle(const LensSessionOptions& c, double low, double high, double period_ms, int samples) {
  const auto transport = open_lens_transport(c.device);
  LensDriver driver(*transport, c.driver_options());
  const LensInfo info = driver.open();
  const auto t0 = std::chrono::steady_clock::now();
  const LensDriver::TriangleApplied a = driver.start_triangle(low, high, period_ms / 1000.0);
  const auto origin = std::chrono::steady_clock::now();
  std::printf("lens %s: firmware %c, serial %s, focal power %.3f..%.3f dpt\n", transport->describe().c_str(),
              to_letter(info.firmware), info.serial.c_str(), info.range.min_dpt, info.range.max_dpt);
  std::printf("triangle %.3f..%.3f dpt, period %.3f ms (%u mHz), mode %s (started in %.1f ms)\n", a.low_dpt,
              a.high_dpt, a.period_s * 1000.0, static_cast<unsigned>(a.frequency_mhz), mode_name(driver.read_mode()),
              std::chrono::duration<double, std::milli>(origin - t0).count());
  const TriangleSweep wave(a.low_dpt, a.high_dpt, a.period_s, 0.0);
  for (int i = 0; i < samples; ++i) {
    const auto due = origin + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                  std::chrono::duration<double>(a.period_s * i / std::max(1, samples - 1)));
    std::this_thread::sleep_until(due);
    const double t_ms = ms_since(origin);
    const double dpt = driver.read_focal_power();
    // How long the exchange took: the lens read its power somewhere in it (a loaded host stretches it).
    const double read_ms = ms_since(origin) - t_ms;
    std::printf("sample %d/%d  t %8.2f ms  read %8.3f dpt  waveform %8.3f dpt  (read took %.2f ms)\n", i + 1, samples,
                t_ms, dpt, wave.power_at(t_ms / 1000.0), read_ms);
    std::fflush(stdout);
  }
  return 0;
}

int run(const std::vector<std::string>& args) {
  const CommandLine cl(args, {{"--device", true},
                              {"--firmware", true},
                              {"--temperature-lower", true},
                              {"--temperature-upper", true},
                              {"--settle-ms", true},
                              {"--timeout-ms", true},
                              {"--attempts", true},
                              {"--samples", true}});
  const LensSessionOptions config = config_from(cl);
  const auto& p = cl.positional();
  if (p.empty()) throw UsageError("missing action: info, set DPT, get or sweep FROM TO STEPS");
  const std::string& action = p[0];
  if (action == "info") {
    cl.expect_positional(1, "info");
    return run_info(config);
  }
  if (action == "get") {
    cl.expect_positional(1, "get");
    return run_get(config);
  }
  if (action == "set") {
    cl.expect_positional(2, "set DPT");
    return run_apply(config, {dpt_argument("set", p[1])});
  }
  if (action == "sweep") {
    cl.expect_positional(4, "sweep FROM TO STEPS");
    const double from = dpt_argument("sweep FROM", p[1]), to = dpt_argument("sweep TO", p[2]);
    std::size_t used = 0;
    int steps = 0;
    try {
      steps = std::stoi(p[3], &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used != p[3].size() || steps < 2 || steps > 10000)
      throw UsageError("sweep STEPS: '" + p[3] + "' is not a whole number of planes in 2..10000");
    std::vector<double> targets;
    for (int i = 0; i < steps; ++i) targets.push_back(from + (to - from) * i / (steps - 1));
    return run_apply(config, targets);
  }
  if (action == "triangle") {
    cl.expect_positional(4, "triangle LOW HIGH PERIOD_MS");
    const double low = dpt_argument("triangle LOW", p[1]), high = dpt_argument("triangle HIGH", p[2]);
    const std::optional<double> period_ms = parse_number(p[3]);
    if (!period_ms || !(*period_ms >= 1.0 && *period_ms <= 1e6))
      throw UsageError("triangle PERIOD_MS: '" + p[3] + "' is not a period in 1..1000000 ms");
    if (!(low < high)) throw UsageError("triangle: LOW " + p[1] + " must be below HIGH " + p[2]);
    return run_triangle(config, low, high, *period_ms, cl.int_value("--samples", 9, 2, 1000));
  }
  throw UsageError("unknown action '" + action + "' (info, set, get, sweep, triangle)");
}

const RegisterCommand kRegister{
    {"lens", "talk to an Optotune Lens Driver 4: info, set/get focal power, a stepped sweep, a triangle", kUsage, run}};

}  // namespace
}  // namespace focusdepth
