// The few-frame focus defaults of `focusdepth depth` and `eval`: a model sweep's focus settings follow its spacing.
#include <gtest/gtest.h>

#include "command.hpp"
#include "depth_cli_options.hpp"
#include "optics/focal_sweep_plan.hpp"

using namespace focusdepth;

namespace {

SweepDepthOptions parsed(const std::vector<std::string>& args) {
  const CommandLine cl(args, depth_option_specs());
  SweepDepthOptions o = depth_options_from(cl, {});
  o.optics = OpticsParams{};
  return o;
}

std::vector<double> stepped(int frames) {
  return FocalSweepPlan::depth_of_field_stepped(TwoLensOptics{}, 0.5, 10.0).subsampled(frames).distances_m();
}

SweepDepthOptions with_defaults(const std::vector<std::string>& args, const std::vector<double>& distances) {
  SweepDepthOptions o = parsed(args);
  apply_few_frame_focus_defaults(given_focus_options(CommandLine(args, depth_option_specs())), distances, o);
  return o;
}

}  // namespace

TEST(FewFrameFocusDefaults, TenPlanesStartAtLevelThreeWithTheWindowItNeeds) {
  const SweepDepthOptions o = with_defaults({"--method", "model"}, stepped(10));
  EXPECT_EQ(o.focus.first_level, 3);
  EXPECT_EQ(o.focus.window, 32);
  EXPECT_DOUBLE_EQ(o.focus.level2_weight, kSparseSweepLevel2Weight);
}

TEST(FewFrameFocusDefaults, FortyPlanesKeepLevelOne) {
  const SweepDepthOptions o = with_defaults({"--method", "gauss"}, stepped(40));
  EXPECT_EQ(o.focus.first_level, 1);
  EXPECT_EQ(o.focus.window, kFewFrameWindow);
  EXPECT_DOUBLE_EQ(o.focus.level2_weight, kFewFrameLevel2Weight);
}

TEST(FewFrameFocusDefaults, WhatTheCommandLineGaveIsKept) {
  EXPECT_EQ(with_defaults({"--method", "model", "--first-level", "1"}, stepped(10)).focus.first_level, 1);
  // A first level given without a window gets the smallest window its levels need, for any method.
  const SweepDepthOptions deep = with_defaults({"--method", "model", "--first-level", "3"}, stepped(40));
  EXPECT_EQ(deep.focus.first_level, 3);
  EXPECT_EQ(deep.focus.window, 32);
  EXPECT_EQ(with_defaults({"--method", "heisenberg", "--first-level", "2"}, stepped(40)).focus.window, 16);
  const SweepDepthOptions w = with_defaults({"--method", "model", "--window", "48"}, stepped(10));
  EXPECT_EQ(w.focus.first_level, 3);
  EXPECT_EQ(w.focus.window, 48);
  // A given window too small for the chosen levels is one clear error, not a silently other measure.
  try {
    with_defaults({"--method", "model", "--window", "24"}, stepped(10));
    ADD_FAILURE() << "a 24 px window with levels 3-4 was accepted";
  } catch (const UsageError& e) {
    EXPECT_NE(std::string(e.what()).find("window"), std::string::npos) << e.what();
  }
}

TEST(FewFrameFocusDefaults, HeisenbergAndSweepsWithoutOpticsAreLeftAlone) {
  const SweepDepthOptions h = with_defaults({"--method", "heisenberg"}, stepped(10));
  EXPECT_EQ(h.focus.first_level, 1);
  EXPECT_EQ(h.focus.window, FocusMeasureParams{}.window);
  SweepDepthOptions o = parsed({"--method", "gauss"});
  o.optics.reset();
  apply_few_frame_focus_defaults({}, stepped(10), o);
  EXPECT_EQ(o.focus.first_level, 1);
}
