#include "lens/usb_transport.hpp"

#include <libusb.h>

#include <algorithm>
#include <cstdio>
#include <memory>

#include "lens/lens_error.hpp"

namespace focusdepth {
namespace {

constexpr std::uint8_t kCdcControlClass = 0x02;
constexpr std::uint8_t kCdcDataClass = 0x0A;
constexpr std::uint8_t kSetLineCoding = 0x20;        // CDC PSTN 6.3.10
constexpr std::uint8_t kSetControlLineState = 0x22;  // CDC PSTN 6.3.12: DTR | RTS, the "port open" signal
constexpr unsigned kControlTimeoutMs = 1000;
constexpr unsigned kWriteTimeoutMs = 1000;

[[noreturn]] void throw_usb(const std::string& what, int error) {
  throw LensError(LensErrorKind::not_connected,
                  "lens usb " + what + (error != 0 ? std::string(": ") + libusb_strerror(error) : std::string()));
}

struct ContextDeleter {
  void operator()(libusb_context* c) const { libusb_exit(c); }
};
using ContextPtr = std::unique_ptr<libusb_context, ContextDeleter>;

ContextPtr make_context() {
  libusb_context* ctx = nullptr;
  if (const int r = libusb_init(&ctx); r != 0) throw_usb("cannot start libusb", r);
  return ContextPtr(ctx);
}

struct DeviceList {
  libusb_device** devices = nullptr;
  ssize_t count = 0;
  explicit DeviceList(libusb_context* ctx) {
    count = libusb_get_device_list(ctx, &devices);
    if (count < 0) throw_usb("cannot list devices", static_cast<int>(count));
  }
  ~DeviceList() { libusb_free_device_list(devices, 1); }
  DeviceList(const DeviceList&) = delete;
  DeviceList& operator=(const DeviceList&) = delete;
};

bool is_lens_driver(libusb_device* device) {
  libusb_device_descriptor d{};
  return libusb_get_device_descriptor(device, &d) == 0 && d.idVendor == UsbTransport::kVendorId &&
         d.idProduct == UsbTransport::kProductId;
}

// The serial string needs the device open (a GET_DESCRIPTOR control transfer); empty when there is none.
std::string read_serial(libusb_device* device, libusb_device_handle* handle) {
  libusb_device_descriptor d{};
  if (libusb_get_device_descriptor(device, &d) != 0 || d.iSerialNumber == 0) return {};
  unsigned char text[128] = {};
  const int n = libusb_get_string_descriptor_ascii(handle, d.iSerialNumber, text, sizeof text);
  return n > 0 ? std::string(reinterpret_cast<const char*>(text), static_cast<std::size_t>(n)) : std::string();
}

UsbLensId id_of(libusb_device* device, std::string serial) {
  return {libusb_get_bus_number(device), libusb_get_device_address(device), std::move(serial)};
}

}  // namespace

std::string UsbLensId::to_string() const {
  char text[32];
  std::snprintf(text, sizeof text, "usb %03d/%03d", bus, address);
  return std::string(text) + (serial.empty() ? "" : " serial " + serial);
}

std::vector<UsbLensId> UsbTransport::list() {
  const ContextPtr ctx = make_context();
  const DeviceList list(ctx.get());
  std::vector<UsbLensId> found;
  for (ssize_t i = 0; i < list.count; ++i) {
    libusb_device* device = list.devices[i];
    if (!is_lens_driver(device)) continue;
    std::string serial;
    libusb_device_handle* handle = nullptr;
    if (libusb_open(device, &handle) == 0) {
      serial = read_serial(device, handle);
      libusb_close(handle);
    }
    found.push_back(id_of(device, serial));
  }
  return found;
}

UsbTransport::UsbTransport(const std::string& serial) {
  ContextPtr ctx = make_context();
  const std::string wanted = serial.empty() ? std::string("03eb:2018") : "03eb:2018 serial " + serial;
  {
    const DeviceList list(ctx.get());
    int last_error = 0;
    std::vector<std::string> others;  // serial numbers seen, for the message when the wanted one is missing
    for (ssize_t i = 0; i < list.count && !handle_; ++i) {
      libusb_device* device = list.devices[i];
      if (!is_lens_driver(device)) continue;
      libusb_device_handle* handle = nullptr;
      if (const int r = libusb_open(device, &handle); r != 0) {
        last_error = r;
        continue;
      }
      std::string s = read_serial(device, handle);
      if (!serial.empty() && s != serial) {
        others.push_back(s.empty() ? "(none)" : s);
        libusb_close(handle);
        continue;
      }
      handle_ = handle;
      id_ = id_of(device, std::move(s));
    }
    if (!handle_) {
      std::string why = "no device " + wanted;
      if (!others.empty()) {
        why += " (found serial";
        for (const auto& o : others) why += " " + o;
        why += ")";
      }
      if (last_error != 0) why += ", one could not be opened";
      throw_usb(why, last_error);
    }
  }
  context_ = ctx.release();
  try {
    claim_interfaces();
    set_line_coding();
  } catch (...) {
    close();
    throw;
  }
}

UsbTransport::~UsbTransport() { close(); }

void UsbTransport::close() {
  if (handle_) {
    for (const int i : claimed_) libusb_release_interface(handle_, i);
    for (const int i : detached_) libusb_attach_kernel_driver(handle_, i);  // give /dev/ttyACM* back
    libusb_close(handle_);
    handle_ = nullptr;
  }
  if (context_) {
    libusb_exit(context_);
    context_ = nullptr;
  }
}

bool UsbTransport::link_up() const {
  if (gone_ || handle_ == nullptr) return false;
  // The kernel drops the device's sysfs entry (named by bus and port chain, e.g. 1-4.2) when it leaves the bus, and
  // a device plugged into the same port gets another address: read `devnum` there. Sends nothing to the lens.
  std::uint8_t ports[8];
  const int depth = libusb_get_port_numbers(libusb_get_device(handle_), ports, sizeof ports);
  if (depth <= 0) return true;  // a root hub itself, or the chain is unknown: only a failed transfer tells
  std::string name = std::to_string(id_.bus) + "-";
  for (int i = 0; i < depth; ++i) {
    if (i > 0) name += '.';
    name += std::to_string(ports[i]);
  }
  std::FILE* f = std::fopen(("/sys/bus/usb/devices/" + name + "/devnum").c_str(), "r");
  int devnum = -1;
  if (f != nullptr) {
    if (std::fscanf(f, "%d", &devnum) != 1) devnum = -1;
    std::fclose(f);
  }
  if (devnum != id_.address) gone_ = true;
  return !gone_;
}

void UsbTransport::fail(const std::string& what, int libusb_error) const {
  if (libusb_error == LIBUSB_ERROR_NO_DEVICE) gone_ = true;
  const std::string how = libusb_error == LIBUSB_ERROR_NO_DEVICE ? "device unplugged" : libusb_strerror(libusb_error);
  throw LensError(LensErrorKind::not_connected, "lens " + describe() + ": " + what + ": " + how);
}

void UsbTransport::claim_interfaces() {
  libusb_config_descriptor* config = nullptr;
  if (const int r = libusb_get_active_config_descriptor(libusb_get_device(handle_), &config); r != 0)
    fail("cannot read the configuration descriptor", r);
  const std::unique_ptr<libusb_config_descriptor, void (*)(libusb_config_descriptor*)> guard(
      config, libusb_free_config_descriptor);
  for (int i = 0; i < config->bNumInterfaces; ++i) {
    if (config->interface[i].num_altsetting < 1) continue;
    const libusb_interface_descriptor& alt = config->interface[i].altsetting[0];
    if (alt.bInterfaceClass == kCdcControlClass && control_interface_ < 0) control_interface_ = alt.bInterfaceNumber;
    if (alt.bInterfaceClass != kCdcDataClass || data_interface_ >= 0) continue;
    std::uint8_t in = 0, out = 0;
    int in_size = 0;
    for (int e = 0; e < alt.bNumEndpoints; ++e) {
      const libusb_endpoint_descriptor& ep = alt.endpoint[e];
      if ((ep.bmAttributes & LIBUSB_TRANSFER_TYPE_MASK) != LIBUSB_ENDPOINT_TRANSFER_TYPE_BULK) continue;
      if (ep.bEndpointAddress & LIBUSB_ENDPOINT_IN) {
        in = ep.bEndpointAddress;
        in_size = ep.wMaxPacketSize;
      } else {
        out = ep.bEndpointAddress;
      }
    }
    if (in && out) {
      data_interface_ = alt.bInterfaceNumber;
      in_endpoint_ = in;
      out_endpoint_ = out;
      if (in_size > 0) in_packet_size_ = in_size;
    }
  }
  if (data_interface_ < 0)
    throw LensError(LensErrorKind::not_connected,
                    "lens " + describe() + ": no CDC data interface with bulk IN and OUT endpoints");
  // cdc_acm holds both interfaces of the function; the control one also receives the line-coding request.
  for (const int i : {control_interface_, data_interface_}) {
    if (i < 0) continue;
    const int active = libusb_kernel_driver_active(handle_, i);
    if (active == 1) {
      if (const int r = libusb_detach_kernel_driver(handle_, i); r != 0)
        fail("cannot detach the kernel driver from interface " + std::to_string(i), r);
      detached_.push_back(i);
    } else if (active < 0 && active != LIBUSB_ERROR_NOT_SUPPORTED) {
      fail("cannot query the kernel driver of interface " + std::to_string(i), active);
    }
    if (const int r = libusb_claim_interface(handle_, i); r != 0)
      fail("cannot claim interface " + std::to_string(i) + " (in use by another program?)", r);
    claimed_.push_back(i);
  }
}

void UsbTransport::set_line_coding() {
  // Without a control interface there is nobody to tell the line coding to; the data pipe still works.
  if (control_interface_ < 0) return;
  const auto index = static_cast<std::uint16_t>(control_interface_);
  // dwDTERate (LE), bCharFormat 0 = 1 stop bit, bParityType 0 = none, bDataBits 8.
  unsigned char coding[7] = {static_cast<unsigned char>(kBaudRate & 0xFF),
                             static_cast<unsigned char>((kBaudRate >> 8) & 0xFF),
                             static_cast<unsigned char>((kBaudRate >> 16) & 0xFF),
                             static_cast<unsigned char>((kBaudRate >> 24) & 0xFF), 0, 0, 8};
  constexpr std::uint8_t out_class_interface = 0x21;  // host to device, class request, recipient interface
  int r = libusb_control_transfer(handle_, out_class_interface, kSetLineCoding, 0, index, coding, sizeof coding,
                                  kControlTimeoutMs);
  if (r != static_cast<int>(sizeof coding)) fail("SET_LINE_CODING 115200 8N1 failed", r < 0 ? r : LIBUSB_ERROR_IO);
  r = libusb_control_transfer(handle_, out_class_interface, kSetControlLineState, 0x0003, index, nullptr, 0,
                              kControlTimeoutMs);
  if (r < 0) fail("SET_CONTROL_LINE_STATE failed", r);
}

void UsbTransport::write(std::span<const std::uint8_t> bytes) {
  std::size_t done = 0;
  while (done < bytes.size()) {
    int sent = 0;
    const int r = libusb_bulk_transfer(handle_, out_endpoint_, const_cast<unsigned char*>(bytes.data() + done),
                                       static_cast<int>(bytes.size() - done), &sent, kWriteTimeoutMs);
    done += static_cast<std::size_t>(std::max(sent, 0));
    if (r == LIBUSB_ERROR_TIMEOUT && sent > 0) continue;  // part went; the rest gets another full timeout
    if (r != 0) fail("write failed after " + std::to_string(done) + " of " + std::to_string(bytes.size()) + " bytes", r);
  }
}

std::size_t UsbTransport::read(std::span<std::uint8_t> out, std::chrono::milliseconds timeout) {
  const auto end = std::chrono::steady_clock::now() + timeout;
  std::size_t got = 0;
  // An IN transfer must ask for whole packets (asking for less overflows), so surplus bytes wait in pending_.
  std::vector<std::uint8_t> packet(static_cast<std::size_t>(in_packet_size_) * 8);
  while (true) {
    const std::size_t take = std::min(pending_.size(), out.size() - got);
    std::copy_n(pending_.begin(), take, out.begin() + static_cast<std::ptrdiff_t>(got));
    pending_.erase(pending_.begin(), pending_.begin() + static_cast<std::ptrdiff_t>(take));
    got += take;
    if (got == out.size()) break;
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(end - std::chrono::steady_clock::now());
    if (left.count() <= 0) break;
    int n = 0;
    // libusb takes 0 as "wait forever"; the loop above already left when no time is left.
    const int r = libusb_bulk_transfer(handle_, in_endpoint_, packet.data(), static_cast<int>(packet.size()), &n,
                                       static_cast<unsigned>(left.count()));
    pending_.insert(pending_.end(), packet.begin(), packet.begin() + std::max(n, 0));
    if (r == LIBUSB_ERROR_TIMEOUT) continue;  // whatever came is in pending_; the deadline check ends the loop
    if (r != 0) fail("read failed", r);
  }
  return got;
}

void UsbTransport::discard_input() {
  pending_.clear();
  // Bytes still on their way (a late reply) are drained for a moment, like SerialTransport does.
  std::uint8_t scratch[64];
  while (read(scratch, std::chrono::milliseconds(2)) > 0) {
  }
  pending_.clear();
}

}  // namespace focusdepth
