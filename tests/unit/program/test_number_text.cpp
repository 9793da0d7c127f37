#include <gtest/gtest.h>

#include "program/number_text.hpp"

namespace focusdepth {
namespace {

TEST(NumberText, TakesWholeFiniteNumbersOnly) {
  EXPECT_EQ(parse_number("12"), 12.0);
  EXPECT_EQ(parse_number("-0.5"), -0.5);
  EXPECT_EQ(parse_number("1e3"), 1000.0);
  EXPECT_EQ(parse_number("010"), 10.0);
  for (const char* bad : {"", "12x", "x12", " 12", "12 ", "nan", "inf", "1e999", "--1", ".", "0x10", "0X1p3", "-0x1"}) {
    EXPECT_FALSE(parse_number(bad).has_value()) << "'" << bad << "'";
  }
}

}  // namespace
}  // namespace focusdepth
