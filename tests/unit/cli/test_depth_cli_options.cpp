// The few-frame focus defaults of `focusdepth depth` and `eval`: a model sweep's focus settings follow its spacing.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "focusdepth/command.hpp"
#include "config/config_error.hpp"
#include "focusdepth/depth_cli_options.hpp"
#include "offline/depth_outputs.hpp"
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

namespace {

std::string write_calibration(const std::string& name, const std::string& text) {
  const std::string path = (std::filesystem::temp_directory_path() / name).string();
  std::ofstream(path) << text;
  return path;
}

// Optics 0.4 mm off the defaults in D2, and a response for the 10-frame focus measure (first level 3).
std::string calibration_text() {
  return "optics: {lens_separation_mm: 110.4}\n"
         "focus_response:\n"
         "  - focus: {levels: 2, first_level: 3, window: 32, wavelet: db3, level2_weight: 0.25}\n"
         "    sigma_px: [0, 0.5, 1, 2, 4, 8, 16]\n"
         "    response: [1, 0.98, 0.9, 0.6, 0.3, 0.05, 0]\n"
         "    uncertainty: [0, 0.01, 0.01, 0.01, 0.01, 0.01, 0]\n";
}

}  // namespace

TEST(CalibrationOption, ReplacesTheOpticsAndGivesTheModelItsMeasuredResponse) {
  const std::string path = write_calibration("fd_cli_calibration.yaml", calibration_text());
  const std::vector<std::string> args{"--method", "model", "--calibration", path};
  const CommandLine cl(args, depth_option_specs());
  SweepDepthOptions o = depth_options_from(cl, {});
  ASSERT_TRUE(o.optics.has_value());
  EXPECT_DOUBLE_EQ(o.optics->lens_separation_mm, 110.4);  // not the defaults (110), nor any sweep's
  apply_few_frame_focus_defaults(given_focus_options(cl), stepped(10), o);
  ASSERT_NE(o.model.response, nullptr);
  EXPECT_NEAR(o.model.response->at(1.0), 0.9, 1e-12);
  EXPECT_NEAR(o.model.response->at(o.model.response->half_width_px()), 0.5, 1e-9);
  EXPECT_GT(o.model.response->half_width_px(), 2.0);  // between the nodes at 0.6 and 0.3
  EXPECT_LT(o.model.response->half_width_px(), 4.0);
  // The recorded planes move to where the calibrated optics focus the same lens powers.
  const std::vector<double> d = stepped(10);
  const std::vector<double> moved = calibrated_distances(d, OpticsParams{}, *o.optics);
  const TwoLensOptics truth(*o.optics), recorded{};
  for (std::size_t k = 0; k < d.size(); ++k) {
    EXPECT_NEAR(truth.focal_power_dpt(moved[k]), recorded.focal_power_dpt(d[k]), 1e-9);
    EXPECT_GT(std::abs(moved[k] - d[k]), 1e-4 * d[k]);
  }
}

TEST(CalibrationOption, NoResponseForTheSweepsMeasureIsAnErrorNamingFileAndKey) {
  const std::string path = write_calibration("fd_cli_calibration_l3.yaml", calibration_text());
  const std::vector<std::string> args{"--method", "model", "--calibration", path};
  const CommandLine cl(args, depth_option_specs());
  SweepDepthOptions o = depth_options_from(cl, {});
  try {
    apply_few_frame_focus_defaults(given_focus_options(cl), stepped(40), o);  // level 1: not in the file
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("focus_response"), std::string::npos) << e.what();
  }
  // Heisenberg does not need one.
  const std::vector<std::string> h{"--method", "heisenberg", "--calibration", path};
  SweepDepthOptions ho = depth_options_from(CommandLine(h, depth_option_specs()), {});
  EXPECT_NO_THROW(
      apply_few_frame_focus_defaults(given_focus_options(CommandLine(h, depth_option_specs())), stepped(40), ho));
}

TEST(CalibrationOption, AMalformedFileIsAConfigErrorNamingFileAndKey) {
  const std::string path = write_calibration("fd_cli_calibration_bad.yaml", "optics: {lens_separation_mm: -3}\n");
  const std::vector<std::string> args{"--calibration", path};
  try {
    depth_options_from(CommandLine(args, depth_option_specs()), {});
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("fd_cli_calibration_bad.yaml"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("lens_separation_mm"), std::string::npos) << e.what();
  }
}

TEST(FilterOption, ParsesTheMedianAndRejectsABadSizeNamingTheOption) {
  EXPECT_FALSE(parsed({}).filter.active());  // off unless asked
  const SweepDepthOptions o = parsed({"--filter", "median:5"});
  EXPECT_EQ(o.filter.kind, DepthFilter::Kind::median);
  EXPECT_EQ(o.filter.size, 5);
  EXPECT_NE(describe(o).find("filter median:5"), std::string::npos) << describe(o);
  try {
    parsed({"--filter", "median:4"});
    FAIL() << "no error";
  } catch (const UsageError& e) {
    EXPECT_NE(std::string(e.what()).find("--filter"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("median:4"), std::string::npos) << e.what();
  }
}
