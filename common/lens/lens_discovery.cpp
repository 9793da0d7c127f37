#include "lens/lens_discovery.hpp"

#include <algorithm>
#include <fstream>
#include <system_error>

#include "lens/lens_error.hpp"
#include "lens/serial_transport.hpp"
#include "lens/usb_transport.hpp"

namespace focusdepth {
namespace {

namespace fs = std::filesystem;

std::vector<fs::path> sorted_entries(const fs::path& dir, const std::string& must_contain) {
  std::vector<fs::path> out;
  std::error_code ec;
  for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec))
    if (it->path().filename().string().find(must_contain) != std::string::npos) out.push_back(it->path());
  std::sort(out.begin(), out.end());
  return out;
}

std::string read_word(const fs::path& file) {
  std::ifstream in(file);
  std::string word;
  in >> word;
  return word;
}

// sysfs: /sys/class/tty/ttyACM0/device is the USB interface; its parent holds idVendor/idProduct. A tty sysfs does
// not describe (no file) is given the benefit of the doubt; one that names another device is not a lens.
bool may_be_lens_tty(const fs::path& sys_tty, const std::string& name) {
  const fs::path usb_device = sys_tty / name / "device" / "..";
  const std::string vendor = read_word(usb_device / "idVendor"), product = read_word(usb_device / "idProduct");
  if (vendor.empty() || product.empty()) return true;
  return vendor == "03eb" && product == "2018";
}

}  // namespace

std::vector<std::string> find_serial_lens_candidates(const LensSearchPaths& paths) {
  std::vector<std::string> out;
  std::vector<fs::path> targets;  // what the by-id links point to
  for (const auto& link : sorted_entries(paths.dev / "serial" / "by-id", "Optotune")) {
    out.push_back(link.string());
    std::error_code ec;
    const fs::path target = fs::canonical(link, ec);
    if (!ec) targets.push_back(target);
  }
  for (const auto& tty : sorted_entries(paths.dev, "ttyACM")) {
    std::error_code ec;
    const fs::path canonical = fs::canonical(tty, ec);
    if (!ec && std::find(targets.begin(), targets.end(), canonical) != targets.end()) continue;
    if (may_be_lens_tty(paths.sys_tty, tty.filename().string())) out.push_back(tty.string());
  }
  return out;
}

std::unique_ptr<LensTransport> open_lens_transport(const std::string& device, const LensSearchPaths& paths) {
  if (device == "usb") return std::make_unique<UsbTransport>();
  if (device.rfind("usb:", 0) == 0) {
    if (device.size() == 4) throw LensError(LensErrorKind::not_connected, "lens device 'usb:' names no serial number");
    return std::make_unique<UsbTransport>(device.substr(4));
  }
  if (device != "auto") return std::make_unique<SerialTransport>(device);

  std::string tried;
  for (const auto& candidate : find_serial_lens_candidates(paths)) {
    try {
      return std::make_unique<SerialTransport>(candidate);
    } catch (const LensError& e) {
      tried += std::string("; ") + e.what();
    }
  }
  if (paths.usb) {
    try {
      return std::make_unique<UsbTransport>();
    } catch (const LensError& e) {
      tried += std::string("; ") + e.what();
    }
  }
  throw LensError(LensErrorKind::not_connected,
                  "lens device auto: no lens found (looked in " + (paths.dev / "serial/by-id").string() + "/*Optotune*, " +
                      (paths.dev / "ttyACM*").string() + (paths.usb ? ", USB 03eb:2018" : "") + ")" + tried);
}

}  // namespace focusdepth
