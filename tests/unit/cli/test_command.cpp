// The `focusdepth` tool's subcommands: their registry, and how a command's failure becomes its exit status.
#include <gtest/gtest.h>

#include "focusdepth/command.hpp"
#include "program/log.hpp"
#include "program/standard_options.hpp"

using namespace focusdepth;

namespace {
int ok_command(const std::vector<std::string>&) { return 0; }
int bad_input_command(const std::vector<std::string>&) { throw InputError("scene.yaml:3: layers: wrong"); }
int failing_command(const std::vector<std::string>&) { throw std::runtime_error("out of memory"); }
int device_command(const std::vector<std::string>&) { throw DeviceError("lens /dev/ttyACM0: no reply"); }
}  // namespace

TEST(RunCommand, ExitCodesFollowTheKindOfFailure) {
  const Command ok{"ok", "", "usage: ok\n", ok_command};
  const Command bad{"bad", "", "usage: bad\n", bad_input_command};
  const Command fail{"fail", "", "usage: fail\n", failing_command};
  const Command device{"device", "", "usage: device\n", device_command};
  ::testing::internal::CaptureStderr();
  EXPECT_EQ(run_command(ok, {}), 0);
  EXPECT_EQ(run_command(bad, {}), 2);
  EXPECT_EQ(run_command(fail, {}), 1);
  EXPECT_EQ(run_command(device, {}), 3);
  const std::string err = ::testing::internal::GetCapturedStderr();
  EXPECT_NE(err.find("focusdepth bad: scene.yaml:3: layers: wrong"), std::string::npos) << err;
  EXPECT_NE(err.find("ERROR focusdepth fail: out of memory"), std::string::npos) << err;
  EXPECT_NE(err.find("focusdepth device: lens /dev/ttyACM0: no reply"), std::string::npos) << err;
  ::testing::internal::CaptureStdout();
  EXPECT_EQ(run_command(bad, {"--help"}), 0);  // help never runs the command
  EXPECT_EQ(::testing::internal::GetCapturedStdout(), "usage: bad\n" + standard_help());
}

TEST(RunCommand, AUsageErrorPointsAtTheCommandsHelpAndABadLogLevelIsOne) {
  const Command strict{"strict", "", "usage: strict\n", [](const std::vector<std::string>& args) {
                         CommandLine(args, {{"--frames", true}}).int_value("--frames", 1, 1, 9);
                         return 0;
                       }};
  ::testing::internal::CaptureStderr();
  EXPECT_EQ(run_command(strict, {"--frames=x"}), 2);
  EXPECT_EQ(run_command(strict, {"--log-level", "loud"}), 2);
  EXPECT_EQ(run_command(strict, {"--frames", "3", "--log-level=warn"}), 0);  // known to every command
  const std::string err = ::testing::internal::GetCapturedStderr();
  set_log_level(LogLevel::info);
  EXPECT_NE(
      err.find("focusdepth strict: --frames: expected an integer in [1, 9], got 'x' (see focusdepth strict --help)"),
      std::string::npos)
      << err;
  EXPECT_NE(err.find("focusdepth strict: --log-level: 'loud' is not one of error|warn|info|debug"), std::string::npos)
      << err;
}

TEST(CommandRegistry, RejectsADuplicateName) {
  CommandRegistry& r = CommandRegistry::instance();
  r.add({"unit-test-only", "x", "y", ok_command});
  EXPECT_THROW(r.add({"unit-test-only", "x", "y", ok_command}), std::logic_error);
  ASSERT_NE(r.find("unit-test-only"), nullptr);
  EXPECT_EQ(r.find("no-such"), nullptr);
}
