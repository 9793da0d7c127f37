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

#include "config/number_text.hpp"
#include "lens/emulated_lens.hpp"
#include "program/standard_options.hpp"

namespace {

volatile std::sig_atomic_t g_stop = 0;
volatile std::sig_atomic_t g_toggle_silence = 0;
volatile std::sig_atomic_t g_toggle_plug = 0;

const char* kUsage =
    "usage: lens_emulator [--firmware A|B|C|E|F] [--min-dpt D] [--max-dpt D] [--temperature C]\n"
    "                     [--settle-ms MS] [--serial ID] [--bad-crc-every N] [--silent-after N] [--link PATH]\n"
    "Prints the emulated device's path on the first line of stdout (PATH with --link, a symlink to the pty).\n"
    "SIGUSR1 toggles silence; SIGUSR2 unplugs / re-plugs the device.\n";

double to_double(const std::string& key, const std::string& v) {
  const std::optional<double> d = focusdepth::parse_number(v);
  if (!d) throw std::invalid_argument(key + ": '" + v + "' is not a number");
  return *d;
}

int to_int(const std::string& key, const std::string& v) {
  const double d = to_double(key, v);
  if (d != static_cast<int>(d)) throw std::invalid_argument(key + ": '" + v + "' is not an integer");
  return static_cast<int>(d);
}

struct Options {
  focusdepth::EmulatedLensConfig lens;
  std::string link;  // a symlink kept pointing at the current pty ("" = none)
};

Options parse(int argc, char** argv) {
  using focusdepth::EmulatedLensConfig;
  Options o;
  EmulatedLensConfig& c = o.lens;
  for (int i = 1; i < argc; ++i) {
    const std::string key = argv[i];
    if (i + 1 >= argc) throw std::invalid_argument(key + ": needs a value (or is unknown)");
    const std::string v = argv[++i];
    if (key == "--firmware") {
      const auto fw = v.size() == 1 ? focusdepth::lens_firmware_from_letter(v[0]) : std::nullopt;
      if (!fw) throw std::invalid_argument("--firmware: '" + v + "' is not one of A, B, C, E, F");
      c.firmware = *fw;
    } else if (key == "--min-dpt") {
      c.min_dpt = to_double(key, v);
    } else if (key == "--max-dpt") {
      c.max_dpt = to_double(key, v);
    } else if (key == "--temperature") {
      c.temperature_c = to_double(key, v);
    } else if (key == "--settle-ms") {
      const double ms = to_double(key, v);
      if (ms < 0) throw std::invalid_argument("--settle-ms: must be >= 0");
      c.settle = std::chrono::microseconds(static_cast<long>(ms * 1000));
    } else if (key == "--serial") {
      if (v.empty() || v.size() > 8) throw std::invalid_argument("--serial: 1 to 8 characters");
      c.serial = v;
    } else if (key == "--bad-crc-every") {
      c.bad_crc_every = to_int(key, v);
      if (c.bad_crc_every < 0) throw std::invalid_argument("--bad-crc-every: must be >= 0");
    } else if (key == "--link") {
      if (v.empty()) throw std::invalid_argument("--link: needs a path");
      o.link = v;
    } else if (key == "--silent-after") {
      c.silent_after = to_int(key, v);
      if (c.silent_after < 0) throw std::invalid_argument("--silent-after: must be >= 0");
    } else {
      throw std::invalid_argument("unknown option " + key);
    }
  }
  if (!(c.min_dpt < c.max_dpt)) throw std::invalid_argument("--min-dpt must be below --max-dpt");
  // The range must be encodable for the chosen firmware, as the device's replies carry it.
  focusdepth::encode_focal_power(c.min_dpt, c.firmware);
  focusdepth::encode_focal_power(c.max_dpt, c.firmware);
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

}  // namespace

int main(int argc, char** argv) {
  if (const auto code = focusdepth::answer_standard_option("lens_emulator", argc, argv, kUsage)) return *code;
  Options options;
  try {
    options = parse(argc, argv);
  } catch (const std::exception& e) {
    std::cerr << "lens_emulator: " << e.what() << "\n" << kUsage;
    return 2;
  }
  const focusdepth::EmulatedLensConfig& config = options.lens;

  Pty pty;
  if (!pty.open(options.link)) {
    std::cerr << "lens_emulator: cannot create the pty" << (options.link.empty() ? "" : " or " + options.link) << ": "
              << std::strerror(errno) << "\n";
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
    try {
      optics_out.emplace(path);
      optics_out->publish(lens.optical_state());
    } catch (const std::exception& e) {
      std::cerr << "lens_emulator: " << e.what() << "\n";
      return 1;
    }
  }
  std::cerr << "lens_emulator: firmware " << focusdepth::to_letter(config.firmware) << ", " << config.min_dpt
            << ".." << config.max_dpt << " dpt, serving on " << pty.name << std::endl;
  std::uint8_t buf[512];
  while (!g_stop) {
    if (g_toggle_silence) {
      g_toggle_silence = 0;
      lens.set_silent(!lens.silent());
      std::cerr << "lens_emulator: " << (lens.silent() ? "silent" : "answering") << std::endl;
    }
    if (g_toggle_plug) {
      g_toggle_plug = 0;
      if (pty.is_open()) {
        pty.close(options.link);
        std::cerr << "lens_emulator: unplugged" << std::endl;
      } else if (pty.open(options.link)) {
        std::cerr << "lens_emulator: plugged in on " << pty.name << std::endl;
      } else {
        std::cerr << "lens_emulator: re-plug failed: " << std::strerror(errno) << std::endl;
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
  std::cerr << "lens_emulator: " << lens.commands() << " commands, " << lens.bad_crcs() << " bad CRC dropped, "
            << lens.discarded_bytes() << " bytes discarded" << std::endl;
  pty.close(options.link);
  return 0;
}
