#include "usb_lens_testbed.hpp"

#include <linux/usbdevice_fs.h>
#include <sys/ioctl.h>
#include <umockdev.h>

#include <algorithm>
#include <cerrno>
#include <cstddef>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <deque>
#include <map>
#include <stdexcept>

namespace focusdepth {
namespace {

// Device descriptor: USB 2.0, class CDC, EP0 64 bytes, 03eb:2018, strings 1 manufacturer 2 product 3 serial.
const char* const kDeviceDescriptor = "12010002020000" "40" "EB031820" "0001" "010203" "01";
// Configuration: two interfaces; 0 = CDC ACM control (header, call management, ACM, union functional
// descriptors, interrupt IN 0x83), 1 = CDC data (bulk OUT 0x02, bulk IN 0x81, 64-byte packets).
const char* const kConfigDescriptor =
    "0902430002010080" "32"
    "090400000102020100" "0524001001" "0524010001" "04240206" "0524060001" "0705830308" "00FF"
    "0904010002" "0A0000" "00" "07050202400000" "07058102400000";

constexpr std::uint8_t kOutEndpoint = 0x02, kInEndpoint = 0x81;

struct Urb {
  UMockdevIoctlData* urb = nullptr;     // the client's struct usbdevfs_urb (our copy, synced back on completion)
  UMockdevIoctlData* buffer = nullptr;  // its data buffer (nullptr for zero-length transfers)
  usbdevfs_urb fields() const {
    usbdevfs_urb u{};
    std::memcpy(&u, urb->data, sizeof u);
    return u;
  }
};

// Writes back status and actual_length (the buffer pointer in our copy stays as umockdev resolved it).
void finish_urb(const Urb& u, int status, int actual_length) {
  usbdevfs_urb f = u.fields();
  f.status = status;
  f.actual_length = actual_length;
  umockdev_ioctl_data_update(u.urb, 0, reinterpret_cast<guint8*>(&f), sizeof f);
}

void release(Urb& u) {
  if (u.buffer) g_object_unref(u.buffer);
  if (u.urb) g_object_unref(u.urb);
  u = {};
}

// A UTF-16LE string descriptor.
std::vector<std::uint8_t> string_descriptor(const std::string& text) {
  std::vector<std::uint8_t> d{static_cast<std::uint8_t>(2 + 2 * text.size()), 0x03};
  for (const char c : text) {
    d.push_back(static_cast<std::uint8_t>(c));
    d.push_back(0);
  }
  return d;
}

}  // namespace

struct UsbLensTestbed::Impl {
  Impl(EmulatedLensConfig config, std::string serial_number) : lens(std::move(config)), serial(std::move(serial_number)) {}

  mutable std::mutex mutex;
  EmulatedLens lens;
  std::string serial;
  UMockdevTestbed* testbed = nullptr;
  UMockdevIoctlBase* handler = nullptr;
  std::string syspath, devnode, description;
  bool unplugged = false;
  std::map<int, bool> kernel_driver{{0, true}, {1, true}};  // cdc_acm bound to both interfaces at plug-in
  std::deque<std::uint8_t> outbox;   // lens replies no IN transfer has taken yet
  std::deque<Urb> pending_in;        // submitted bulk IN transfers waiting for bytes
  std::deque<Urb> reapable;          // completed transfers, in completion order
  UsbLensTestbedRecord rec;

  void fill_pending_in() {
    while (!pending_in.empty() && !outbox.empty()) {
      Urb u = pending_in.front();
      pending_in.pop_front();
      const int want = u.fields().buffer_length;
      const int n = std::min(want, static_cast<int>(outbox.size()));
      std::vector<std::uint8_t> bytes(outbox.begin(), outbox.begin() + n);
      outbox.erase(outbox.begin(), outbox.begin() + n);
      umockdev_ioctl_data_update(u.buffer, 0, bytes.data(), n);
      finish_urb(u, 0, n);
      reapable.push_back(u);
    }
  }

  // A control transfer: 8 setup bytes then the data stage, both in the URB's buffer.
  int control(const Urb& u) {
    if (!u.buffer || u.buffer->data_len < 8) return -EINVAL;
    const std::uint8_t* s = u.buffer->data;
    const int request_type = s[0], request = s[1];
    const int value = s[2] | (s[3] << 8), index = s[4] | (s[5] << 8), length = s[6] | (s[7] << 8);
    if (request_type == 0x80 && request == 0x06 && (value >> 8) == 0x03) {  // GET_DESCRIPTOR(STRING)
      const int which = value & 0xFF;
      std::vector<std::uint8_t> d = which == 0   ? std::vector<std::uint8_t>{4, 3, 0x09, 0x04}  // en-US
                                    : which == 1 ? string_descriptor("Optotune")
                                    : which == 2 ? string_descriptor("Optotune LD")
                                    : which == 3 ? string_descriptor(serial)
                                                 : std::vector<std::uint8_t>{};
      if (d.empty()) return -EPIPE;  // a stall, like a device without that string
      const int n = std::min(length, static_cast<int>(d.size()));
      umockdev_ioctl_data_update(u.buffer, 8, d.data(), n);
      return n;
    }
    if (request_type == 0x21 && request == 0x20 && length == 7) {  // SET_LINE_CODING
      rec.line_coding.assign(s + 8, s + 15);
      rec.line_coding_interface = index;
      return 7;
    }
    if (request_type == 0x21 && request == 0x22) {  // SET_CONTROL_LINE_STATE
      rec.control_line_state = value;
      return 0;
    }
    return -EPIPE;
  }

  // Returns the ioctl's result; errno goes in `error`.
  long ioctl(UMockdevIoctlClient* client, int& error) {
    const gulong request = umockdev_ioctl_client_get_request(client);
    UMockdevIoctlData* arg = umockdev_ioctl_client_get_arg(client);
    error = 0;
    if (unplugged) {
      error = ENODEV;
      return -1;
    }
    GError* gerror = nullptr;
    auto resolve = [&](std::size_t size) -> UMockdevIoctlData* {
      UMockdevIoctlData* d = umockdev_ioctl_data_resolve(arg, 0, size, &gerror);
      if (gerror) g_clear_error(&gerror);
      return d;
    };
    switch (request) {
      case USBDEVFS_GET_CAPABILITIES: {
        UMockdevIoctlData* d = resolve(sizeof(std::uint32_t));
        std::uint32_t caps = USBDEVFS_CAP_BULK_CONTINUATION | USBDEVFS_CAP_NO_PACKET_SIZE_LIM |
                             USBDEVFS_CAP_REAP_AFTER_DISCONNECT | USBDEVFS_CAP_ZERO_PACKET;
        umockdev_ioctl_data_update(d, 0, reinterpret_cast<guint8*>(&caps), sizeof caps);
        return 0;
      }
      case USBDEVFS_GETDRIVER: {
        UMockdevIoctlData* d = resolve(sizeof(usbdevfs_getdriver));
        usbdevfs_getdriver g{};
        std::memcpy(&g, d->data, sizeof g);
        const auto it = kernel_driver.find(static_cast<int>(g.interface));
        if (it == kernel_driver.end() || !it->second) {
          error = ENODATA;
          return -1;
        }
        std::snprintf(g.driver, sizeof g.driver, "cdc_acm");
        umockdev_ioctl_data_update(d, 0, reinterpret_cast<guint8*>(&g), sizeof g);
        return 0;
      }
      case USBDEVFS_IOCTL: {  // driver (dis)connect for one interface
        UMockdevIoctlData* d = resolve(sizeof(usbdevfs_ioctl));
        usbdevfs_ioctl c{};
        std::memcpy(&c, d->data, sizeof c);
        if (!kernel_driver.count(c.ifno)) {
          error = EINVAL;
          return -1;
        }
        if (c.ioctl_code == static_cast<int>(USBDEVFS_DISCONNECT)) {
          if (!kernel_driver[c.ifno]) {
            error = ENODATA;
            return -1;
          }
          kernel_driver[c.ifno] = false;
          rec.detached.push_back(c.ifno);
          return 0;
        }
        if (c.ioctl_code == static_cast<int>(USBDEVFS_CONNECT)) {
          kernel_driver[c.ifno] = true;
          rec.attached.push_back(c.ifno);
          return 0;
        }
        error = ENOTTY;
        return -1;
      }
      case USBDEVFS_CLAIMINTERFACE:
      case USBDEVFS_RELEASEINTERFACE: {
        UMockdevIoctlData* d = resolve(sizeof(unsigned int));
        unsigned int iface = 0;
        std::memcpy(&iface, d->data, sizeof iface);
        const auto it = kernel_driver.find(static_cast<int>(iface));
        if (it == kernel_driver.end()) {
          error = EINVAL;
          return -1;
        }
        if (request == USBDEVFS_RELEASEINTERFACE) {
          rec.released.push_back(static_cast<int>(iface));
          return 0;
        }
        if (it->second) {  // the kernel's cdc_acm still holds it, as on a real host
          error = EBUSY;
          return -1;
        }
        rec.claimed.push_back(static_cast<int>(iface));
        return 0;
      }
      case USBDEVFS_SUBMITURB: {
        Urb u;
        u.urb = resolve(sizeof(usbdevfs_urb));
        if (!u.urb) {
          error = EFAULT;
          return -1;
        }
        g_object_ref(u.urb);
        const usbdevfs_urb f = u.fields();
        if (f.buffer_length > 0) {
          u.buffer = umockdev_ioctl_data_resolve(u.urb, offsetof(usbdevfs_urb, buffer),
                                                 static_cast<gsize>(f.buffer_length), &gerror);
          if (gerror) g_clear_error(&gerror);
          if (u.buffer) g_object_ref(u.buffer);
        }
        if (f.type == USBDEVFS_URB_TYPE_CONTROL) {
          const int r = control(u);
          finish_urb(u, r < 0 ? r : 0, r < 0 ? 0 : r);
          reapable.push_back(u);
          return 0;
        }
        if (f.type == USBDEVFS_URB_TYPE_BULK && f.endpoint == kOutEndpoint && u.buffer) {
          const std::vector<std::uint8_t> bytes(u.buffer->data, u.buffer->data + f.buffer_length);
          rec.bulk_out.insert(rec.bulk_out.end(), bytes.begin(), bytes.end());
          const LensBytes reply = lens.receive(bytes);
          outbox.insert(outbox.end(), reply.begin(), reply.end());
          finish_urb(u, 0, f.buffer_length);
          reapable.push_back(u);
          fill_pending_in();
          return 0;
        }
        if (f.type == USBDEVFS_URB_TYPE_BULK && f.endpoint == kInEndpoint && u.buffer) {
          pending_in.push_back(u);
          fill_pending_in();
          return 0;
        }
        release(u);
        error = EINVAL;
        return -1;
      }
      case USBDEVFS_DISCARDURB: {  // the argument is the client's URB address itself
        gulong addr = 0;
        std::memcpy(&addr, arg->data, sizeof addr);
        for (auto it = pending_in.begin(); it != pending_in.end(); ++it) {
          if (it->urb->client_addr != addr) continue;
          finish_urb(*it, -ENOENT, 0);
          reapable.push_back(*it);
          pending_in.erase(it);
          ++rec.discarded_urbs;
          return 0;
        }
        error = EINVAL;
        return -1;
      }
      case USBDEVFS_REAPURB:
      case USBDEVFS_REAPURBNDELAY: {
        if (reapable.empty()) {
          error = EAGAIN;
          return -1;
        }
        Urb u = reapable.front();
        reapable.pop_front();
        UMockdevIoctlData* d = resolve(sizeof(void*));
        umockdev_ioctl_data_set_ptr(d, 0, u.urb);  // *arg = the client's URB, synced back with its fields
        release(u);
        return 0;
      }
      default:
        error = ENOTTY;
        return -1;
    }
  }
};

namespace {

gboolean on_ioctl(UMockdevIoctlBase*, UMockdevIoctlClient* client, gpointer user) {
  auto* impl = static_cast<UsbLensTestbed::Impl*>(user);
  int error = 0;
  long result = 0;
  {
    const std::lock_guard lock(impl->mutex);
    result = impl->ioctl(client, error);
  }
  umockdev_ioctl_client_complete(client, result, error);
  return TRUE;
}

}  // namespace

UsbLensTestbed::UsbLensTestbed(EmulatedLensConfig lens, std::string serial, int address)
    : impl_(std::make_unique<Impl>(std::move(lens), serial)) {
  if (!std::getenv("LD_PRELOAD") || !std::strstr(std::getenv("LD_PRELOAD"), "libumockdev-preload"))
    throw std::runtime_error("UsbLensTestbed needs umockdev-wrapper (libumockdev-preload)");
  char bus_dev[32];
  std::snprintf(bus_dev, sizeof bus_dev, "bus/usb/001/%03d", address);
  impl_->devnode = std::string("/dev/") + bus_dev;
  impl_->syspath = "/sys/devices/pci0000:00/0000:00:14.0/usb1/1-" + std::to_string(address);
  const std::string descriptors = std::string(kDeviceDescriptor) + kConfigDescriptor;
  const std::string description = "P: " + impl_->syspath.substr(4) + "\n" +  // without the leading /sys
                                  "N: " + bus_dev + "=" + descriptors + "\n" +
                                  "E: DEVNAME=" + impl_->devnode + "\n"
                                  "E: DEVTYPE=usb_device\n"
                                  "E: DRIVER=usb\n"
                                  "E: PRODUCT=3eb/2018/100\n"
                                  "E: SUBSYSTEM=usb\n"
                                  "E: BUSNUM=001\n"
                                  "E: DEVNUM=" + std::string(bus_dev + 12) + "\n" +
                                  "E: ID_VENDOR_ID=03eb\n"
                                  "E: ID_MODEL_ID=2018\n"
                                  "E: ID_SERIAL_SHORT=" + serial + "\n" +
                                  "A: bConfigurationValue=1\n"
                                  "A: bDeviceClass=02\n"
                                  "A: bNumConfigurations=1\n"
                                  "A: bNumInterfaces= 2\n"
                                  "A: busnum=1\n"
                                  "A: devnum=" + std::to_string(address) + "\n" +
                                  "A: idProduct=2018\n"
                                  "A: idVendor=03eb\n"
                                  "A: manufacturer=Optotune\n"
                                  "A: product=Optotune LD\n"
                                  "A: serial=" + serial + "\n" +
                                  "A: speed=12\n"
                                  "H: descriptors=" + descriptors + "\n";
  impl_->description = description;
  impl_->testbed = umockdev_testbed_new();
  impl_->handler = umockdev_ioctl_base_new();
  g_signal_connect(impl_->handler, "handle-ioctl", G_CALLBACK(on_ioctl), impl_.get());
  plug();
}

void UsbLensTestbed::plug() {
  GError* error = nullptr;
  if (!umockdev_testbed_add_from_string(impl_->testbed, impl_->description.c_str(), &error)) {
    const std::string message = error ? error->message : "?";
    g_clear_error(&error);
    throw std::runtime_error("umockdev device description: " + message);
  }
  if (!umockdev_testbed_attach_ioctl(impl_->testbed, impl_->devnode.c_str(), impl_->handler, &error)) {
    const std::string message = error ? error->message : "?";
    g_clear_error(&error);
    throw std::runtime_error("umockdev attach_ioctl " + impl_->devnode + ": " + message);
  }
}

UsbLensTestbed::~UsbLensTestbed() {
  {
    const std::lock_guard lock(impl_->mutex);
    for (auto* q : {&impl_->pending_in, &impl_->reapable})
      for (auto& u : *q) release(u);
  }
  if (impl_->testbed) {
    GError* error = nullptr;
    umockdev_testbed_detach_ioctl(impl_->testbed, impl_->devnode.c_str(), &error);
    g_clear_error(&error);
    g_object_unref(impl_->testbed);
  }
  if (impl_->handler) g_object_unref(impl_->handler);
}

void UsbLensTestbed::unplug() {
  {
    const std::lock_guard lock(impl_->mutex);
    impl_->unplugged = true;
  }
  // The handler stays attached: a handle the host still holds keeps getting ENODEV, as from a real usbfs node.
  umockdev_testbed_remove_device(impl_->testbed, impl_->syspath.c_str());
}

void UsbLensTestbed::replug() {
  {
    const std::lock_guard lock(impl_->mutex);
    for (auto* q : {&impl_->pending_in, &impl_->reapable}) {
      for (auto& u : *q) release(u);
      q->clear();
    }
    impl_->outbox.clear();
    for (auto& [iface, bound] : impl_->kernel_driver) bound = true;
    impl_->unplugged = false;
  }
  GError* error = nullptr;
  umockdev_testbed_detach_ioctl(impl_->testbed, impl_->devnode.c_str(), &error);
  g_clear_error(&error);
  plug();
}

void UsbLensTestbed::set_silent(bool silent) {
  const std::lock_guard lock(impl_->mutex);
  impl_->lens.set_silent(silent);
}

UsbLensTestbedRecord UsbLensTestbed::record() const {
  const std::lock_guard lock(impl_->mutex);
  return impl_->rec;
}

double UsbLensTestbed::applied_power_dpt() const {
  const std::lock_guard lock(impl_->mutex);
  return impl_->lens.applied_power_dpt();
}

}  // namespace focusdepth
