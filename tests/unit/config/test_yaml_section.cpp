#include <gtest/gtest.h>

#include "config/yaml_section.hpp"

using namespace focusdepth;

namespace {
std::string message_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}
}  // namespace

TEST(YamlSection, ReadsTypedValuesAndDefaults) {
  auto s = YamlSection::from_string("a: 1.5\nb: 3\nc: yes\nd: text\nsub: {x: 2}\n", "cfg.yaml");
  EXPECT_DOUBLE_EQ(s.require<double>("a"), 1.5);
  EXPECT_EQ(s.require<int>("b"), 3);
  EXPECT_TRUE(s.require<bool>("c"));
  EXPECT_EQ(s.get<std::string>("d", ""), "text");
  EXPECT_EQ(s.get<int>("missing", 7), 7);
  auto sub = s.section("sub");
  EXPECT_EQ(sub.require<int>("x"), 2);
  sub.finish();
  s.finish();
}

TEST(YamlSection, UnknownKeyNamesFileLineAndKey) {
  auto s = YamlSection::from_string("a: 1\nsub:\n  x: 2\n  typo: 3\n", "deploy.yaml");
  s.require<int>("a");
  auto sub = s.section("sub");
  sub.require<int>("x");
  const std::string m = message_of([&] { sub.finish(); });
  EXPECT_NE(m.find("deploy.yaml:4"), std::string::npos) << m;
  EXPECT_NE(m.find("sub.typo: unknown key"), std::string::npos) << m;
}

TEST(YamlSection, AKeyGivenTwiceNamesBothLines) {
  const std::string m =
      message_of([] { YamlSection::from_string("acquisition:\n  sweeps: 3\n  x: 1\n  sweeps: 0\n", "deploy.yaml"); });
  EXPECT_NE(m.find("deploy.yaml:4: acquisition.sweeps: given twice (first at line 2)"), std::string::npos) << m;
  EXPECT_NE(message_of([] { YamlSection::from_string("a: 1\na: 1\n", "f.yaml"); }).find("f.yaml:2: a: given twice"),
            std::string::npos);
}

TEST(YamlSection, WrongTypeAndRange) {
  auto s = YamlSection::from_string("n: abc\nr: 50\ni: 1.5\n", "f.yaml");
  EXPECT_NE(message_of([&] { s.require<double>("n"); }).find("n: expected a number, got 'abc'"), std::string::npos);
  EXPECT_NE(message_of([&] { s.require<double>("r", {0.0, 10.0}); }).find("out of range"), std::string::npos);
  EXPECT_NE(message_of([&] { s.require<int>("i"); }).find("expected an integer"), std::string::npos);
  EXPECT_NE(message_of([&] { s.require<int>("absent"); }).find("absent: required key is missing"), std::string::npos);
}

// Integers are decimal: a leading zero is not octal, and hexadecimal is refused, naming the key.
TEST(YamlSection, IntegersAreBaseTen) {
  auto s = YamlSection::from_string("a: 010\nb: 0x10\nc: -007\nd: [08, 0x1]\n", "f.yaml");
  EXPECT_EQ(s.require<int>("a"), 10);
  EXPECT_EQ(s.require<std::int64_t>("c"), -7);
  EXPECT_NE(message_of([&] { s.require<int>("b"); }).find("f.yaml:2: b: expected an integer, got '0x10'"),
            std::string::npos);
  EXPECT_NE(message_of([&] { s.list<int>("d"); }).find("d.1: expected an integer, got '0x1'"), std::string::npos);
}

// A mapping or list where a scalar is expected, as a value or as a key, is a ConfigError naming file, line and key
// (the tools' exit 2), never yaml-cpp's own exception (which was exit 1).
TEST(YamlSection, NonScalarValuesAndKeysAreConfigErrors) {
  auto s = YamlSection::from_string("n: {x: 1}\nt: [a, b]\nb: {}\nl: [[1], 2]\nm: [1]\n", "f.yaml");
  EXPECT_NE(message_of([&] { s.require<double>("n"); }).find("f.yaml:1: n: expected a number"), std::string::npos);
  EXPECT_NE(message_of([&] { s.get<std::string>("t", ""); }).find("t: expected a string"), std::string::npos);
  EXPECT_NE(message_of([&] { s.get<bool>("b", false); }).find("b: expected a boolean"), std::string::npos);
  EXPECT_NE(message_of([&] { s.choice("t", {"a"}, "a"); }).find("t: expected a string"), std::string::npos);
  EXPECT_NE(message_of([&] { s.list<int>("l"); }).find("l.0: expected an integer"), std::string::npos);
  EXPECT_NE(message_of([&] { s.section("m"); }).find("m: expected a mapping"), std::string::npos);
  for (const char* doc : {"? [1, 2]\n: 3\n", "{x: 1}: 2\n", "sub:\n  ? {a: b}\n  : 1\n"}) {
    auto d = YamlSection::from_string(doc, "k.yaml");
    std::string m = message_of([&] {
      d.section("sub").finish();
      d.finish();
    });
    EXPECT_NE(m.find("k.yaml:"), std::string::npos) << doc;
    EXPECT_NE(m.find("a key must be a name"), std::string::npos) << doc << ": " << m;
  }
}

TEST(YamlSection, ChoiceListsAndSyntaxErrors) {
  auto s = YamlSection::from_string("m: vwc\nbad: foo\nl: [1, 2, 3]\n", "f.yaml");
  EXPECT_EQ(s.choice("m", {"vwc", "lapm"}, "lapm"), "vwc");
  EXPECT_NE(message_of([&] { s.choice("bad", {"vwc", "lapm"}, "vwc"); }).find("'foo' is not one of: vwc, lapm"),
            std::string::npos);
  EXPECT_EQ(s.list<int>("l"), (std::vector<int>{1, 2, 3}));
  EXPECT_NE(message_of([] { YamlSection::from_string("a: [1, 2\n", "broken.yaml"); }).find("broken.yaml"),
            std::string::npos);
  EXPECT_NE(message_of([] { YamlSection::load_file("/nonexistent/x.yaml"); }).find("cannot open"), std::string::npos);
}

TEST(YamlSection, SectionsOfFrames) {
  auto s = YamlSection::from_string("frames:\n  - {file: a.png, index: 1}\n  - {file: b.png}\n", "sweep.yaml");
  auto frames = s.sections("frames", true);
  ASSERT_EQ(frames.size(), 2u);
  EXPECT_EQ(frames[0].require<std::string>("file"), "a.png");
  const std::string m = message_of([&] { frames[1].require<int>("index"); });
  EXPECT_NE(m.find("frames[1].index: required key is missing"), std::string::npos) << m;
}
