// `device:` values and `auto` discovery: serial candidates from a fake /dev + /sys tree (by-id Optotune names first,
// ttyACM* that sysfs does not rule out, no device twice), then the USB bus (the umockdev testbed).
#include <gtest/gtest.h>
#include <pty.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "lens/lens_discovery.hpp"
#include "lens/lens_error.hpp"
#include "usb_lens_testbed.hpp"

namespace focusdepth {
namespace {

namespace fs = std::filesystem;

class FakeDevTree : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ = fs::temp_directory_path() / ("fd_lens_discovery_" + std::to_string(::getpid()));
    fs::remove_all(root_);
    fs::create_directories(root_ / "dev/serial/by-id");
    fs::create_directories(root_ / "sys/class/tty");
    paths_.dev = root_ / "dev";
    paths_.sys_tty = root_ / "sys/class/tty";
  }
  void TearDown() override { fs::remove_all(root_); }

  void touch(const fs::path& p) { std::ofstream(p).put('\n'); }
  // sysfs: class/tty/NAME/device -> the USB interface, whose parent holds the device's idVendor/idProduct.
  void usb_tty(const std::string& name, const std::string& vendor, const std::string& product) {
    const fs::path usb = root_ / "sys/devices/usb1" / ("1-" + name);
    fs::create_directories(usb / "1-1:1.0");
    std::ofstream(usb / "idVendor") << vendor << "\n";
    std::ofstream(usb / "idProduct") << product << "\n";
    fs::create_directories(paths_.sys_tty / name);
    fs::create_directory_symlink(usb / "1-1:1.0", paths_.sys_tty / name / "device");
  }

  fs::path root_;
  LensSearchPaths paths_;
};

TEST_F(FakeDevTree, ByIdFirstThenTtyAcmNotRuledOutByIdOnce) {
  touch(paths_.dev / "ttyACM0");  // an Arduino: sysfs says 2341:0043
  touch(paths_.dev / "ttyACM1");  // the lens, also reachable by its by-id name
  touch(paths_.dev / "ttyACM2");  // no sysfs entry: cannot tell, so it is tried
  touch(paths_.dev / "ttyUSB0");  // not a CDC-ACM name at all
  usb_tty("ttyACM0", "2341", "0043");
  usb_tty("ttyACM1", "03eb", "2018");
  const fs::path by_id = paths_.dev / "serial/by-id/usb-Optotune_LD_Optotune_LD_ABC123-if00";
  fs::create_symlink("../../ttyACM1", by_id);
  fs::create_symlink("../../ttyACM0", paths_.dev / "serial/by-id/usb-Arduino_Uno-if00");
  EXPECT_EQ(find_serial_lens_candidates(paths_),
            (std::vector<std::string>{by_id.string(), (paths_.dev / "ttyACM2").string()}));
}

TEST_F(FakeDevTree, AutoTakesTheSerialPortBeforeUsb) {
  int master = -1, slave = -1;
  ASSERT_EQ(::openpty(&master, &slave, nullptr, nullptr, nullptr), 0);
  fs::create_symlink(::ttyname(slave), paths_.dev / "ttyACM0");
  UsbLensTestbed bed;
  const auto transport = open_lens_transport("auto", paths_);
  EXPECT_EQ(transport->describe(), "serial " + (paths_.dev / "ttyACM0").string());
  ::close(slave);
  ::close(master);
}

TEST_F(FakeDevTree, AutoFallsBackToUsb) {
  UsbLensTestbed bed({}, "OPT12345");
  EXPECT_EQ(open_lens_transport("auto", paths_)->describe(), "usb 001/004 serial OPT12345");
  EXPECT_EQ(open_lens_transport("usb:OPT12345", paths_)->describe(), "usb 001/004 serial OPT12345");
  EXPECT_EQ(open_lens_transport("usb", paths_)->describe(), "usb 001/004 serial OPT12345");
}

TEST_F(FakeDevTree, AutoWithNothingSaysWhereItLooked) {
  touch(paths_.dev / "ttyACM0");  // a regular file: SerialTransport refuses it (not a tty)
  paths_.usb = false;
  try {
    open_lens_transport("auto", paths_);
    FAIL() << "expected LensError";
  } catch (const LensError& e) {
    EXPECT_EQ(e.kind(), LensErrorKind::not_connected);
    const std::string m = e.what();
    EXPECT_NE(m.find("no lens found"), std::string::npos) << m;
    EXPECT_NE(m.find("serial/by-id/*Optotune*"), std::string::npos) << m;
    EXPECT_NE(m.find("ttyACM0: not a serial port"), std::string::npos) << m;
  }
}

TEST(LensDevice, UsbColonNeedsASerialNumber) {
  EXPECT_THROW(open_lens_transport("usb:"), LensError);
}

}  // namespace
}  // namespace focusdepth
