// The one rule for which estimator a sweep runs (focusdepth depth/eval and depth_fit).
#include <gtest/gtest.h>

#include "depth/depth_method.hpp"

using namespace focusdepth;

TEST(DepthMethod, AutoIsModelBelowSixtyPlanesWithDistancesAndOptics) {
  EXPECT_EQ(choose_depth_method(std::nullopt, 10, true, true), DepthMethod::model);
  EXPECT_EQ(choose_depth_method(std::nullopt, 59, true, true), DepthMethod::model);
  EXPECT_EQ(choose_depth_method(std::nullopt, 60, true, true), DepthMethod::heisenberg);
  EXPECT_EQ(choose_depth_method(std::nullopt, 10, false, true), DepthMethod::heisenberg);
  EXPECT_EQ(choose_depth_method(std::nullopt, 10, true, false), DepthMethod::heisenberg);
  EXPECT_EQ(choose_depth_method(std::nullopt, 4, true, true), DepthMethod::heisenberg);  // too few to fit
}

TEST(DepthMethod, AnExplicitMethodIsKeptEvenWhereItCannotRun) {
  EXPECT_EQ(choose_depth_method(DepthMethod::gauss, 100, true, true), DepthMethod::gauss);
  EXPECT_EQ(choose_depth_method(DepthMethod::model, 10, false, false), DepthMethod::model);
  EXPECT_EQ(choose_depth_method(DepthMethod::heisenberg, 10, true, true), DepthMethod::heisenberg);
}

TEST(DepthMethod, UnusableSaysWhy) {
  EXPECT_FALSE(depth_method_unusable(DepthMethod::heisenberg, 1, false, false));
  EXPECT_FALSE(depth_method_unusable(DepthMethod::model, 5, true, true));
  EXPECT_FALSE(depth_method_unusable(DepthMethod::gauss, 3, true, false));
  EXPECT_NE(depth_method_unusable(DepthMethod::gauss, 10, false, true)->find("focus distance"), std::string::npos);
  EXPECT_NE(depth_method_unusable(DepthMethod::model, 10, true, false)->find("optics"), std::string::npos);
  EXPECT_NE(depth_method_unusable(DepthMethod::model, 4, true, true)->find("at least 5"), std::string::npos);
  EXPECT_NE(depth_method_unusable(DepthMethod::gauss, 2, true, true)->find("at least 3"), std::string::npos);
  // Whatever auto picks can run.
  for (int n : {1, 3, 4, 5, 30, 59, 60, 200})
    for (bool d : {false, true})
      for (bool o : {false, true}) EXPECT_FALSE(depth_method_unusable(choose_depth_method(std::nullopt, n, d, o), n, d, o));
}

TEST(DepthMethod, ParseAndNameRoundTrip) {
  for (DepthMethod m : {DepthMethod::heisenberg, DepthMethod::model, DepthMethod::gauss})
    EXPECT_EQ(parse_depth_method(depth_method_name(m)), m);
  EXPECT_THROW(parse_depth_method("auto"), InputError);
}
