#include <gtest/gtest.h>

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "config/config_error.hpp"
#include "program/data_dir.hpp"
#include "program/error.hpp"
#include "program/standard_options.hpp"
#include "program/version.hpp"

using namespace focusdepth;

namespace {

// argv as a program gets it: argv[0] the name, then the arguments.
std::optional<int> answer(std::vector<std::string> args, const std::string& usage = "usage: tool --x N\n") {
  args.insert(args.begin(), "tool");
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  return answer_standard_option("tool", static_cast<int>(argv.size()), argv.data(), usage);
}

}  // namespace

TEST(StandardOptions, VersionIsNameAndProjectVersionOnStdout) {
  testing::internal::CaptureStdout();
  const auto code = answer({"--config", "x.yaml", "--version"});
  EXPECT_EQ(testing::internal::GetCapturedStdout(), std::string("tool ") + kVersion + "\n");
  EXPECT_EQ(code, 0);
  EXPECT_EQ(version_line("depth_fit"), std::string("depth_fit ") + kVersion);
}

TEST(StandardOptions, HelpPrintsTheUsageWithOneNewlineThenTheExitStatuses) {
  for (const std::string flag : {"--help", "-h"}) {
    testing::internal::CaptureStdout();
    EXPECT_EQ(answer({flag}, "usage: tool --x N"), 0);
    EXPECT_EQ(testing::internal::GetCapturedStdout(), "usage: tool --x N\n" + exit_status_help());
  }
  EXPECT_NE(exit_status_help().find("3 device fault"), std::string::npos);
}

TEST(Error, EachKindHasItsExitStatus) {
  EXPECT_EQ(exit_status_of(InputError("bad file")), kExitBadInput);
  EXPECT_EQ(exit_status_of(ConfigError("deploy.yaml:3: x")), kExitBadInput);
  EXPECT_EQ(exit_status_of(DeviceError("lens: no reply")), kExitDeviceFault);
  EXPECT_EQ(exit_status_of(std::runtime_error("bug")), kExitFailure);
  EXPECT_EQ(exit_status_of(Error("other")), kExitFailure);
  // Caught as the base, a throw keeps its own status (a service's one handler serves every kind).
  try {
    throw DeviceError("camera: gone");
  } catch (const Error& e) {
    EXPECT_EQ(e.exit_status(), kExitDeviceFault);
  }
}

TEST(StandardOptions, OtherArgumentsAreLeftToTheProgram) {
  testing::internal::CaptureStdout();
  EXPECT_FALSE(answer({}).has_value());
  EXPECT_FALSE(answer({"--config", "x.yaml", "--versions"}).has_value());
  EXPECT_EQ(testing::internal::GetCapturedStdout(), "");
}

// A test binary lives in the build tree, with no share/focusdepth beside its prefix: the source tree's deploy/.
// (The installed case, <prefix>/share/focusdepth, is tests/integration/test_install_tree.sh.)
TEST(DataDir, BuildTreeFallsBackToTheSourceTreesDeploy) {
  EXPECT_EQ(data_dir(), std::string(FOCUSDEPTH_SOURCE_DIR) + "/deploy");
  EXPECT_TRUE(std::filesystem::is_regular_file(data_file("dds/local.xml")));
  EXPECT_TRUE(std::filesystem::is_regular_file(data_file("scenes/checkerboard.yaml")));
}
