// lens_emulator: an Optotune Lens Driver 4 on a pseudo-terminal, for running lens_control and the demo without
// hardware. Prints the device path (the pty's slave side) as its first stdout line, then serves the protocol
// (common/lens/emulated_lens.hpp, the triangle mode included) until SIGINT/SIGTERM. SIGUSR1 toggles silence (a
// hung device); SIGUSR2 pulls and re-plugs the cable (the pty goes away, then a new one appears; --link PATH keeps
// a stable name for it, as /dev/serial/by-id does for a real Lens Driver).
#include <fcntl.h>
#include <poll.h>
#include <pty.h>
#include <termios.h>
#include <unistd.h>

#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <iostream>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>

#include "lens/emulated_lens.hpp"
#include "program/log.hpp"
#include "program/program_main.hpp"

namespace {

volatile std::sig_atomic_t g_stop = 0;
volatile std::sig_atomic_t g_toggle_silence = 0;
volatile std::sig_atomic_t g_toggle_plug = 0;

const char* kUsage =
    "usage: lens_emulator [--firmware A|B|C|E|F] [--min-dpt D] [--max-dpt D] [--temperature C]\n"
    "                     [--settle-ms MS] [--serial ID] [--bad-crc-every N] [--silent-after N] [--link PATH]\n"
    "Prints the emulated device's path on the first line of stdout (PATH with --link, a symlink to the pty).\n"
    "SIGUSR1 toggles silence; SIGUSR2 unplugs / re-plugs the device.\n";

struct Options {
  focusdepth::EmulatedLensConfig lens;
  std::string link;  // a symlink kept pointing at the current pty ("" = none)
};

const std::vector<focusdepth::OptionSpec> kOptions = {
    {"--firmware", true},      {"--min-dpt", true},      {"--max-dpt", true},
    {"--temperature", true},   {"--settle-ms", true},    {"--serial", true},
    {"--bad-crc-every", true}, {"--silent-after", true}, {"--link", true}};

Options parse(const focusdepth::CommandLine& cl) {
  using focusdepth::UsageError;
  cl.expect_positional(0, "");
  Options o;
  focusdepth::EmulatedLensConfig& c = o.lens;
  if (const auto v = cl.value("--firmware")) {
    const auto fw = v->size() == 1 ? focusdepth::lens_firmware_from_letter((*v)[0]) : std::nullopt;
    if (!fw) throw UsageError("--firmware: '" + *v + "' is not one of A, B, C, E, F");
    c.firmware = *fw;
  }
  c.min_dpt = cl.double_value("--min-dpt", c.min_dpt);
  c.max_dpt = cl.double_value("--max-dpt", c.max_dpt);
  c.temperature_c = cl.double_value("--temperature", c.temperature_c);
  if (cl.value("--settle-ms"))
    c.settle = std::chrono::microseconds(static_cast<long>(cl.double_value("--settle-ms", 0, 0, 60000) * 1000));
  c.serial = cl.value_or("--serial", c.serial);
  if (c.serial.empty() || c.serial.size() > 8) throw UsageError("--serial: 1 to 8 characters");
  c.bad_crc_every = cl.int_value("--bad-crc-every", c.bad_crc_every, 0);
  c.silent_after = cl.int_value("--silent-after", c.silent_after, 0);
  o.link = cl.value_or("--link", "");
  if (cl.value("--link") && o.link.empty()) throw UsageError("--link: needs a path");
  if (!(c.min_dpt < c.max_dpt)) throw UsageError("--min-dpt must be below --max-dpt");
  try {  // the range must be encodable for the chosen firmware, as the device's replies carry it
    focusdepth::encode_focal_power(c.min_dpt, c.firmware);
    focusdepth::encode_focal_power(c.max_dpt, c.firmware);
  } catch (const std::exception& e) {
    throw UsageError(std::string("--min-dpt/--max-dpt: ") + e.what());
  }
  return o;
}

// The device side of one "cable": a raw pty whose slave this process keeps open (with no slave open, reads on the
// master fail with EIO), named by the --link symlink if there is one (replaced atomically on re-plug).
struct Pty {
  int master = -1, slave = -1;
  std::string name;

  bool open(const std::string& link) {
    char path[256];
    if (openpty(&master, &slave, path, nullptr, nullptr) != 0) return false;
    name = path;
    termios tio{};
    tcgetattr(master, &tio);
    cfmakeraw(&tio);
    tcsetattr(master, TCSANOW, &tio);
    if (!link.empty()) {
      const std::string staged = link + ".new";
      ::unlink(staged.c_str());
      if (::symlink(path, staged.c_str()) != 0 || ::rename(staged.c_str(), link.c_str()) != 0) return false;
    }
    return true;
  }
  // Unplugged: the host's open port sees a hang-up, and the name is gone.
  void close(const std::string& link) {
    if (!link.empty()) ::unlink(link.c_str());
    if (slave >= 0) ::close(slave);
    if (master >= 0) ::close(master);
    master = slave = -1;
  }
  bool is_open() const { return master >= 0; }
};

int serve(const Options& options) {
  const focusdepth::EmulatedLensConfig& config = options.lens;

  Pty pty;
  if (!pty.open(options.link)) {
    focusdepth::log_error("lens_emulator: cannot create the pty", (options.link.empty() ? "" : " or " + options.link),
                          ": ", std::strerror(errno));
    return 1;
  }
  std::printf("%s\n", options.link.empty() ? pty.name.c_str() : options.link.c_str());
  std::fflush(stdout);

  struct sigaction sa {};
  sa.sa_handler = [](int) { g_stop = 1; };
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
  sa.sa_handler = [](int) { g_toggle_silence = 1; };
  sigaction(SIGUSR1, &sa, nullptr);
  sa.sa_handler = [](int) { g_toggle_plug = 1; };
  sigaction(SIGUSR2, &sa, nullptr);
  std::signal(SIGPIPE, SIG_IGN);

  focusdepth::EmulatedLens lens(config);
  // The simulated camera on this host reads the lens's power here (emulated_lens_optics.hpp), when asked to.
  std::optional<focusdepth::EmulatedLensOpticsWriter> optics_out;
  if (const char* path = std::getenv(focusdepth::kEmulatedLensOpticsEnv); path && *path) {
    optics_out.emplace(path);  // or an Error naming the file
    optics_out->publish(lens.optical_state());
  }
  focusdepth::log_info("lens_emulator: firmware ", focusdepth::to_letter(config.firmware), ", ", config.min_dpt, "..",
                       config.max_dpt, " dpt, serving on ", pty.name);
  std::uint8_t buf[512];
  while (!g_stop) {
    if (g_toggle_silence) {
      g_toggle_silence = 0;
      lens.set_silent(!lens.silent());
      focusdepth::log_info("lens_emulator: ", (lens.silent() ? "silent" : "answering"));
    }
    if (g_toggle_plug) {
      g_toggle_plug = 0;
      if (pty.is_open()) {
        pty.close(options.link);
        focusdepth::log_info("lens_emulator: unplugged");
      } else if (pty.open(options.link)) {
        focusdepth::log_info("lens_emulator: plugged in on ", pty.name);
      } else {
        focusdepth::log_error("lens_emulator: re-plug failed: ", std::strerror(errno));
      }
    }
    if (!pty.is_open()) {
      poll(nullptr, 0, 20);
      continue;
    }
    pollfd p{pty.master, POLLIN, 0};
    const int r = poll(&p, 1, 50);
    if (r <= 0) continue;
    const ssize_t n = read(pty.master, buf, sizeof buf);
    if (n <= 0) continue;
    const focusdepth::LensBytes reply = lens.receive(std::span(buf, static_cast<std::size_t>(n)));
    if (optics_out) optics_out->publish(lens.optical_state());  // before the reply: the host acts on the reply
    std::size_t done = 0;
    while (done < reply.size()) {
      const ssize_t w = write(pty.master, reply.data() + done, reply.size() - done);
      if (w <= 0) break;
      done += static_cast<std::size_t>(w);
    }
  }
  focusdepth::log_info("lens_emulator: ", lens.commands(), " commands, ", lens.bad_crcs(), " bad CRC dropped, ",
                       lens.discarded_bytes(), " bytes discarded");
  pty.close(options.link);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  return focusdepth::run_program("lens_emulator", argc, argv, kUsage, kOptions,
                                 [](const focusdepth::CommandLine& cl) { return serve(parse(cl)); });
}
