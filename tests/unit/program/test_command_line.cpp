#include <gtest/gtest.h>

#include <climits>
#include <functional>

#include "program/command_line.hpp"

using namespace focusdepth;

namespace {
const std::vector<OptionSpec> kSpecs = {
    {"-o", true}, {"--plan", true}, {"--frames", true}, {"--no-refine", false}, {"--near", true}};

// The UsageError's message, "" when none is thrown.
std::string message(const std::function<void()>& f) {
  try {
    f();
  } catch (const UsageError& e) {
    return std::string(e.what());
  }
  return std::string();
}
}  // namespace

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
  EXPECT_NE(message([] {
              CommandLine({"--colour", "red"}, kSpecs);
            }).find("unknown option '--colour'"),
            std::string::npos);
  EXPECT_NE(message([] { CommandLine({"-o"}, kSpecs); }).find("'-o' needs a value"), std::string::npos);
  EXPECT_NE(message([] { CommandLine({"--no-refine=yes"}, kSpecs); }).find("takes no value"), std::string::npos);
  EXPECT_NE(message([] {
              CommandLine({"--frames", "4x"}, kSpecs).int_value("--frames", 1, 1, 9);
            }).find("--frames: expected an integer in [1, 9], got '4x'"),
            std::string::npos);
  EXPECT_EQ(message([] {
              CommandLine({"--frames", "0"}, kSpecs).int_value("--frames", 1, 3, 9);
            }),
            "--frames: expected an integer in [3, 9], got '0'");
  EXPECT_NE(message([] {
              CommandLine({"--near", "nan"}, kSpecs).double_value("--near", 1, 0, 9);
            }).find("--near: expected a number in [0, 9], got 'nan'"),
            std::string::npos);
  EXPECT_NE(message([] {
              CommandLine({"--plan", "spiral"}, kSpecs).choice("--plan", {"a", "b"}, "a");
            }).find("'spiral' is not one of a|b"),
            std::string::npos);
  EXPECT_NE(message([] { CommandLine({}, kSpecs).required("-o"); }).find("'-o' is required"), std::string::npos);
  EXPECT_NE(message([] {
              CommandLine({"a", "b"}, kSpecs).expect_positional(1, "SCENE.yaml");
            }).find("unexpected argument 'b'"),
            std::string::npos);
  EXPECT_NE(message([] { CommandLine({}, kSpecs).expect_positional(1, "SCENE.yaml"); }).find("missing argument"),
            std::string::npos);
}

TEST(CommandLine, NegativeNumbersAreValuesNotOptions) {
  const CommandLine cl({"--near", "-3"}, kSpecs);
  EXPECT_THROW(cl.double_value("--near", 1, 0, 9), UsageError);  // parsed as the value, then range-checked
}

TEST(CommandLine, DoubleListIsCommaSeparatedAndRangeChecked) {
  EXPECT_EQ(CommandLine({"--near", "1,2.5,8"}, kSpecs).double_list("--near", 0.6, 9.5),
            (std::vector<double>{1.0, 2.5, 8.0}));
  EXPECT_TRUE(CommandLine({}, kSpecs).double_list("--near", 0.6, 9.5).empty());
  for (const char* bad : {"1,x", "1,,2", "1,", "0.5", "1,10", "nan"})
    EXPECT_THROW(CommandLine({"--near", bad}, kSpecs).double_list("--near", 0.6, 9.5), UsageError) << bad;
}

// What the issue asked of every executable: "--name=value" as "--name value", the value named with the option.
TEST(CommandLine, EqualsFormIsTheSameAsASeparateValue) {
  const CommandLine spaced({"--plan", "uniform", "--frames", "7"}, kSpecs);
  const CommandLine joined({"--plan=uniform", "--frames=7"}, kSpecs);
  EXPECT_EQ(joined.required("--plan"), spaced.required("--plan"));
  EXPECT_EQ(joined.int_value("--frames", 1, 1, 9), 7);
  EXPECT_EQ(CommandLine({"--plan="}, kSpecs).required("--plan"), "");        // an empty value, given
  EXPECT_EQ(CommandLine({"--plan=a=b"}, kSpecs).required("--plan"), "a=b");  // only the first '=' splits
  EXPECT_EQ(message([] { CommandLine({"--frames=abc"}, kSpecs).int_value("--frames", 1, 0, INT_MAX); }),
            "--frames: expected an integer >= 0, got 'abc'");
  EXPECT_EQ(message([] { CommandLine({"--colour=red"}, kSpecs); }), "unknown option '--colour'");
}

TEST(CommandLine, StandardOptionsAreKnownWithoutBeingDeclared) {
  const CommandLine cl({"--log-level", "debug", "--help", "-h", "--version", "--log-level=warn"}, kSpecs);
  EXPECT_EQ(cl.value("--log-level"), "warn");
  EXPECT_TRUE(cl.flag("--help"));
  EXPECT_EQ(message([] { CommandLine({"--log-level"}, kSpecs); }), "option '--log-level' needs a value");
}

TEST(CommandLine, NumberMessagesSayTheRangeTheOptionTakes) {
  const CommandLine cl({"--frames", "-1", "--near", "x"}, kSpecs);
  EXPECT_EQ(message([&] { cl.int_value("--frames", 1, 0); }), "--frames: expected an integer >= 0, got '-1'");
  EXPECT_EQ(message([&] { cl.int_value("--frames", 1, INT_MIN, -2); }),
            "--frames: expected an integer <= -2, got '-1'");
  EXPECT_EQ(cl.int_value("--frames", 1), -1);
  EXPECT_EQ(message([&] { cl.double_value("--near", 1); }), "--near: expected a number, got 'x'");
  EXPECT_EQ(message([&] { cl.double_value("--near", 1, 0.5); }), "--near: expected a number >= 0.5, got 'x'");
  EXPECT_EQ(message([] {
              CommandLine({"--frames", "99999999999"}, kSpecs).int_value("--frames", 1);
            }),
            "--frames: expected an integer, got '99999999999'");  // beyond int: not silently cut
  EXPECT_EQ(message([] {
              CommandLine({"--frames", "-3"}, kSpecs).uint64_value("--frames", 1);
            }),
            "--frames: expected an integer >= 0, got '-3'");
}

TEST(CommandLine, ArgvSkipsTheProgramName) {
  std::string program = "tool", option = "--frames=3", positional = "x.yaml";
  char* argv[] = {program.data(), option.data(), positional.data()};
  const CommandLine cl(3, argv, kSpecs);
  EXPECT_EQ(cl.int_value("--frames", 1), 3);
  EXPECT_EQ(cl.positional(), std::vector<std::string>{"x.yaml"});
  EXPECT_TRUE(CommandLine(0, nullptr, kSpecs).positional().empty());
}
