#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <climits>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "config/config_error.hpp"
#include "program/data_dir.hpp"
#include "program/error.hpp"
#include "program/log.hpp"
#include "program/program_main.hpp"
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
    EXPECT_EQ(testing::internal::GetCapturedStdout(), "usage: tool --x N\n" + standard_help());
  }
  EXPECT_NE(exit_status_help().find("3 device fault"), std::string::npos);
  EXPECT_NE(standard_help().find("--log-level error|warn|info|debug"), std::string::npos);
  EXPECT_NE(standard_help().find(exit_status_help()), std::string::npos);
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

TEST(StandardOptions, LogLevelSetsTheThresholdAndABadOneIsBadInput) {
  EXPECT_FALSE(answer({"--log-level", "debug"}).has_value());
  EXPECT_EQ(log_level(), LogLevel::debug);
  EXPECT_FALSE(answer({"--log-level=error"}).has_value());
  EXPECT_EQ(log_level(), LogLevel::error);
  set_log_level(LogLevel::info);
  testing::internal::CaptureStderr();
  EXPECT_EQ(answer({"--log-level", "loud"}), kExitBadInput);
  EXPECT_EQ(answer({"--log-level"}), kExitBadInput);
  const std::string err = testing::internal::GetCapturedStderr();
  EXPECT_NE(err.find("tool: --log-level: 'loud' is not one of error|warn|info|debug\n"), std::string::npos) << err;
  EXPECT_NE(err.find("tool: option '--log-level' needs a value"), std::string::npos) << err;
  EXPECT_EQ(log_level(), LogLevel::info);
}

namespace {

// What main() returns when it is run_program with `body`, and what it wrote on stdout and stderr.
struct Outcome {
  int code;
  std::string out, err;
};
Outcome run(std::vector<std::string> args, const std::function<int(const CommandLine&)>& body = {}) {
  args.insert(args.begin(), "tool");
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  testing::internal::CaptureStdout();
  testing::internal::CaptureStderr();
  const int code = run_program("tool", static_cast<int>(argv.size()), argv.data(), "usage: tool --sweeps N\n",
                               {{"--sweeps", true}, {"--dry", false}}, [&](const CommandLine& cl) {
                                 return body ? body(cl) : cl.int_value("--sweeps", 0, 0, INT_MAX);
                               });
  std::string out = testing::internal::GetCapturedStdout();
  return {code, out, testing::internal::GetCapturedStderr()};
}

}  // namespace

TEST(RunProgram, HelpIsUsageOnStdoutAndExitZeroWhateverElseIsGiven) {
  for (const std::string flag : {"--help", "-h"}) {
    const Outcome r = run({"--sweeps", "abc", flag, "--bogus"});
    EXPECT_EQ(r.code, 0);
    EXPECT_EQ(r.out, "usage: tool --sweeps N\n" + standard_help());
    EXPECT_EQ(r.err, "");
  }
  EXPECT_EQ(run({"--version"}).out, std::string("tool ") + kVersion + "\n");
}

TEST(RunProgram, ABadValueIsExitTwoWithOneLineNamingTheOption) {
  for (const std::vector<std::string>& args : {std::vector<std::string>{"--sweeps", "abc"}, {"--sweeps=abc"}}) {
    const Outcome r = run(args);
    EXPECT_EQ(r.code, kExitBadInput);
    EXPECT_EQ(r.out, "");
    EXPECT_THAT(r.err, testing::EndsWith(" ERROR tool: --sweeps: expected an integer >= 0, got 'abc' "
                                         "(see tool --help)\n"));
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  }
}

TEST(RunProgram, EqualsAndSeparateValuesAreTheSame) {
  EXPECT_EQ(run({"--sweeps=7"}).code, 7);
  EXPECT_EQ(run({"--sweeps", "7"}).code, 7);
  EXPECT_EQ(run({"--sweeps", "7", "--log-level=warn", "--dry"}).code, 7);
  set_log_level(LogLevel::info);
}

TEST(RunProgram, AnUnknownOptionOrAMissingValueIsNamed) {
  Outcome r = run({"--sweps", "3"});
  EXPECT_EQ(r.code, kExitBadInput);
  EXPECT_THAT(r.err, testing::HasSubstr("tool: unknown option '--sweps' (see tool --help)"));
  r = run({"--sweeps"});
  EXPECT_EQ(r.code, kExitBadInput);
  EXPECT_THAT(r.err, testing::HasSubstr("tool: option '--sweeps' needs a value"));
  r = run({"--dry=yes"});
  EXPECT_THAT(r.err, testing::HasSubstr("tool: option '--dry' takes no value"));
}

TEST(RunProgram, WhatTheBodyThrowsBecomesItsExitStatus) {
  const Outcome bad = run({}, [](const CommandLine&) -> int { throw ConfigError("deploy.yaml:3: dds.domain: wrong"); });
  EXPECT_EQ(bad.code, kExitBadInput);
  EXPECT_THAT(bad.err, testing::EndsWith("ERROR tool: deploy.yaml:3: dds.domain: wrong\n"));
  const Outcome device = run({}, [](const CommandLine&) -> int { throw DeviceError("camera 127.0.0.1: gone"); });
  EXPECT_EQ(device.code, kExitDeviceFault);
  EXPECT_THAT(device.err, testing::EndsWith("ERROR tool: camera 127.0.0.1: gone\n"));
  const Outcome other = run({}, [](const CommandLine&) -> int { throw std::runtime_error("bug"); });
  EXPECT_EQ(other.code, kExitFailure);
  EXPECT_THAT(other.err, testing::EndsWith("ERROR tool: bug\n"));
}
