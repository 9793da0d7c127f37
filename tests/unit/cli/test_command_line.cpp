#include <gtest/gtest.h>

#include "command.hpp"
#include "command_line.hpp"

using namespace focusdepth;

namespace {
const std::vector<OptionSpec> kSpecs = {{"-o", true}, {"--plan", true}, {"--frames", true}, {"--no-refine", false},
                                        {"--near", true}};
}

TEST(CommandLine, PositionalValuesAndFlags) {
  const CommandLine cl({"scene.yaml", "-o", "out", "--plan=uniform_diopters", "--no-refine", "--frames", "40"}, kSpecs);
  cl.expect_positional(1, "SCENE.yaml");
  EXPECT_EQ(cl.positional()[0], "scene.yaml");
  EXPECT_EQ(cl.required("-o"), "out");
  EXPECT_EQ(cl.choice("--plan", {"uniform_distance", "uniform_diopters"}, "uniform_distance"), "uniform_diopters");
  EXPECT_TRUE(cl.flag("--no-refine"));
  EXPECT_EQ(cl.int_value("--frames", 10, 3, 1000), 40);
  EXPECT_DOUBLE_EQ(cl.double_value("--near", 0.5, 0.1, 10), 0.5);  // absent → fallback
}

TEST(CommandLine, LastValueWins) {
  const CommandLine cl({"-o", "a", "-o", "b"}, kSpecs);
  EXPECT_EQ(cl.required("-o"), "b");
}

TEST(CommandLine, UsageErrorsNameTheOption) {
  auto message = [](const std::function<void()>& f) {
    try {
      f();
    } catch (const UsageError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(message([] { CommandLine({"--colour", "red"}, kSpecs); }).find("unknown option '--colour'"),
            std::string::npos);
  EXPECT_NE(message([] { CommandLine({"-o"}, kSpecs); }).find("'-o' needs a value"), std::string::npos);
  EXPECT_NE(message([] { CommandLine({"--no-refine=yes"}, kSpecs); }).find("takes no value"), std::string::npos);
  EXPECT_NE(message([] { CommandLine({"--frames", "4x"}, kSpecs).int_value("--frames", 1, 1, 9); })
                .find("--frames: expected an integer, got '4x'"),
            std::string::npos);
  EXPECT_NE(message([] { CommandLine({"--frames", "0"}, kSpecs).int_value("--frames", 1, 3, 9); }).find("out of range"),
            std::string::npos);
  EXPECT_NE(message([] { CommandLine({"--near", "nan"}, kSpecs).double_value("--near", 1, 0, 9); })
                .find("expected a number"),
            std::string::npos);
  EXPECT_NE(message([] { CommandLine({"--plan", "spiral"}, kSpecs).choice("--plan", {"a", "b"}, "a"); })
                .find("'spiral' is not one of a|b"),
            std::string::npos);
  EXPECT_NE(message([] { CommandLine({}, kSpecs).required("-o"); }).find("'-o' is required"), std::string::npos);
  EXPECT_NE(message([] { CommandLine({"a", "b"}, kSpecs).expect_positional(1, "SCENE.yaml"); })
                .find("unexpected argument 'b'"),
            std::string::npos);
  EXPECT_NE(message([] { CommandLine({}, kSpecs).expect_positional(1, "SCENE.yaml"); }).find("missing argument"),
            std::string::npos);
}

TEST(CommandLine, NegativeNumbersAreValuesNotOptions) {
  const CommandLine cl({"--near", "-3"}, kSpecs);
  EXPECT_THROW(cl.double_value("--near", 1, 0, 9), UsageError);  // parsed as the value, then range-checked
}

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
  EXPECT_NE(err.find("focusdepth fail: internal error: out of memory"), std::string::npos) << err;
  EXPECT_NE(err.find("focusdepth device: lens /dev/ttyACM0: no reply"), std::string::npos) << err;
  ::testing::internal::CaptureStdout();
  EXPECT_EQ(run_command(bad, {"--help"}), 0);  // help never runs the command
  EXPECT_EQ(::testing::internal::GetCapturedStdout(), "usage: bad\n" + exit_status_help());
}

TEST(CommandRegistry, RejectsADuplicateName) {
  CommandRegistry& r = CommandRegistry::instance();
  r.add({"unit-test-only", "x", "y", ok_command});
  EXPECT_THROW(r.add({"unit-test-only", "x", "y", ok_command}), std::logic_error);
  ASSERT_NE(r.find("unit-test-only"), nullptr);
  EXPECT_EQ(r.find("no-such"), nullptr);
}

TEST(CommandLine, DoubleListIsCommaSeparatedAndRangeChecked) {
  EXPECT_EQ(CommandLine({"--near", "1,2.5,8"}, kSpecs).double_list("--near", 0.6, 9.5),
            (std::vector<double>{1.0, 2.5, 8.0}));
  EXPECT_TRUE(CommandLine({}, kSpecs).double_list("--near", 0.6, 9.5).empty());
  for (const char* bad : {"1,x", "1,,2", "1,", "0.5", "1,10", "nan"})
    EXPECT_THROW(CommandLine({"--near", bad}, kSpecs).double_list("--near", 0.6, 9.5), UsageError) << bad;
}
