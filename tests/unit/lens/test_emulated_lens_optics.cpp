// The emulated lens's state shared with the simulated camera: what the emulator publishes after a command is what
// the camera reads, with the settle time applied at the camera's own exposure time; no file, no state.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <string>

#include "lens/emulated_lens.hpp"
#include "lens/emulated_lens_optics.hpp"
#include "lens/emulated_lens_transport.hpp"
#include "lens/lens_driver.hpp"

namespace focusdepth {
namespace {

using namespace std::chrono_literals;

std::string temp_path(const char* name) {
  const char* dir = std::getenv("TMPDIR");
  return std::string(dir && *dir ? dir : "/tmp") + "/" + name + "." + std::to_string(getpid());
}

TEST(EmulatedLensOptics, TheCameraReadsWhatTheEmulatorPublishedSettleIncluded) {
  const std::string path = temp_path("fd_lens_optics");
  EmulatedLensOpticsReader camera(path);
  EXPECT_FALSE(camera.read()) << "no emulator yet: no state";

  EmulatedLens::Clock::time_point t{};
  EmulatedLens lens({}, [&] { return t; });
  EmulatedLensTransport transport(lens);
  LensDriver driver(transport);
  driver.open();
  EmulatedLensOpticsWriter emulator(path);
  emulator.publish(lens.optical_state());
  const double before = lens.applied_power_dpt();
  driver.set_focal_power(17.5);
  emulator.publish(lens.optical_state());

  const std::optional<EmulatedLensOptics> seen = camera.read();
  ASSERT_TRUE(seen);
  EXPECT_FALSE(seen->waveform);
  EXPECT_NEAR(seen->power_at(t + 1ms), before, 1e-9) << "exposed before the lens settled: the old power";
  EXPECT_NEAR(seen->power_at(t + 6ms), 17.5, 0.01) << "exposed after the settle time: the new power";
  t += 6ms;
  EXPECT_NEAR(seen->power_at(t), lens.applied_power_dpt(), 1e-12) << "the camera's view is the lens model's";
  unlink(path.c_str());
}

TEST(EmulatedLensOptics, ARestartedEmulatorTakesTheFileOver) {
  const std::string path = temp_path("fd_lens_optics_restart");
  EmulatedLensOptics a;
  a.target_dpt = a.previous_dpt = 10.0;
  EmulatedLensOpticsReader camera(path);
  {
    EmulatedLensOpticsWriter first(path);
    first.publish(a);
  }
  ASSERT_TRUE(camera.read());
  EXPECT_DOUBLE_EQ(camera.read()->target_dpt, 10.0);
  EmulatedLensOptics b = a;
  b.target_dpt = 12.0;
  b.waveform = true;
  EmulatedLensOpticsWriter second(path);
  second.publish(b);
  ASSERT_TRUE(camera.read());
  EXPECT_DOUBLE_EQ(camera.read()->target_dpt, 12.0) << "the camera keeps its mapping of the same file";
  EXPECT_TRUE(camera.read()->waveform);
  unlink(path.c_str());
}

TEST(EmulatedLensOptics, AFileThatCannotBeCreatedIsNamed) {
  try {
    EmulatedLensOpticsWriter w("/nonexistent-dir/lens");
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent-dir/lens"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace focusdepth
