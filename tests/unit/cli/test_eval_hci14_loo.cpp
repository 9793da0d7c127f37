// `focusdepth eval --hci14 DIR --leave-one-out`: the grid and the choice made without the held-out scene.
#include <gtest/gtest.h>

#include <set>

#include "focusdepth/eval/eval_hci14_loo.hpp"

using namespace focusdepth;

namespace {

Agreement figures(double affine_rmse, double coverage = 1.0) {
  Agreement a;
  a.compared = 100;
  a.coverage = coverage;
  a.correlation = 1.0 - affine_rmse / 10;
  a.rmse = affine_rmse + 1;
  a.affine_rmse = affine_rmse;
  return a;
}

// Three scenes, two settings, two rejections. Setting 1 is better on scenes a and b, much worse on c; so the fold
// that holds out c picks 1 (its training is a, b) and the folds holding out a or b pick 0 (c's error dominates).
Hci14Grid three_scene_grid() {
  Hci14Grid g;
  g.scenes = {"a", "b", "c"};
  g.settings = hci14_candidate_settings(FocusMeasureParams{});
  g.settings.resize(2);
  g.rejections = {DepthThreshold::parse("fixed:0.1"), DepthThreshold::parse("fixed:0.5")};
  g.full = {{figures(3), figures(3), figures(3)}, {figures(2), figures(2), figures(9)}};
  // Rejection 0 keeps too little (50 %) to be eligible, however good its error; 1 keeps 90 %.
  const std::vector<Agreement> tight(3, figures(0.5, 0.5)), loose(3, figures(1.5, 0.9));
  g.kept = {{tight, loose}, {tight, loose}};
  return g;
}

}  // namespace

TEST(EvalHci14Loo, EachFoldChoosesWithoutItsHeldOutScene) {
  const Hci14Grid g = three_scene_grid();
  const std::vector<Hci14Fold> folds = hci14_leave_one_out(g);
  ASSERT_EQ(folds.size(), 3u);
  EXPECT_EQ(folds[0].held_out, "a");
  EXPECT_EQ(folds[0].setting, 0u);  // trained on b (2 vs 3) and c (9 vs 3): relative to the best, 2 vs 1.25
  EXPECT_EQ(folds[1].setting, 0u);
  EXPECT_EQ(folds[2].setting, 1u);                   // trained on a and b only: 2 vs 3
  EXPECT_DOUBLE_EQ(folds[0].full.affine_rmse, 3.0);  // the held-out scene's own figure under that choice
  EXPECT_DOUBLE_EQ(folds[2].full.affine_rmse, 9.0);
  for (const auto& f : folds) EXPECT_EQ(f.rejection, 1u) << "below the coverage floor must not be chosen";
  const Hci14Fold all = hci14_in_sample(g);
  EXPECT_EQ(all.setting, 0u);  // relative 4/3 against 5/3
  EXPECT_DOUBLE_EQ(all.full.affine_rmse, 3.0);
  EXPECT_DOUBLE_EQ(all.kept.coverage, 0.9);
}

TEST(EvalHci14Loo, GridHoldsTheDefaultsAndDistinctSettings) {
  const FocusMeasureParams defaults;
  const auto settings = hci14_candidate_settings(defaults);
  std::set<std::string> names;
  bool has_default = false;
  for (const auto& s : settings) {
    EXPECT_NO_THROW(s.focus.validate()) << s.name;
    names.insert(s.name);
    has_default = has_default || (s.focus.kind == defaults.kind && s.focus.levels == defaults.levels &&
                                  s.focus.window == defaults.window && s.focus.wavelet == defaults.wavelet &&
                                  s.focus.level2_weight == defaults.level2_weight);
  }
  EXPECT_EQ(names.size(), settings.size()) << "two candidates with one name";
  EXPECT_TRUE(has_default) << "the grid must contain the focus module's defaults";
  const auto rejections = hci14_candidate_rejections();
  bool has_fixed_02 = false, has_auto = false;
  for (const auto& r : rejections) {
    has_fixed_02 = has_fixed_02 || (r.kind == DepthThreshold::Kind::fixed && r.value == 0.2);
    has_auto = has_auto || r.kind == DepthThreshold::Kind::automatic;
  }
  EXPECT_TRUE(has_fixed_02 && has_auto);
}

TEST(EvalHci14Loo, TheHardestSceneDoesNotChooseForAll) {
  // Setting 0 is best on three scenes, setting 1 only on the hard one, where every error is large. A plain mean
  // would take 1 (15.2 / 4 against 16 / 4); relative to each scene's best, 0 is 1.06 and 1 is 1.15.
  Hci14Grid g;
  g.scenes = {"a", "b", "c", "hard"};
  g.settings = hci14_candidate_settings(FocusMeasureParams{});
  g.settings.resize(2);
  g.rejections = {DepthThreshold::parse("fixed:0.5")};
  g.full = {{figures(2), figures(2), figures(2), figures(10)}, {figures(2.4), figures(2.4), figures(2.4), figures(8)}};
  const std::vector<Agreement> kept(4, figures(1, 0.9));
  g.kept = {{kept}, {kept}};
  EXPECT_EQ(hci14_in_sample(g).setting, 0u);
  EXPECT_EQ(hci14_leave_one_out(g)[3].setting, 0u);  // without the hard scene: 0 is best everywhere
}

TEST(EvalHci14Loo, NoRejectionKeepingEnoughFallsBackToTheOneKeepingMost) {
  Hci14Grid g = three_scene_grid();
  // Both below the floor: 50 % and 70 %. The fold takes the 70 % one, not the first in grid order.
  const std::vector<Agreement> tight(3, figures(0.5, 0.5)), looser(3, figures(1.5, 0.7));
  g.kept = {{tight, looser}, {tight, looser}};
  for (const auto& f : hci14_leave_one_out(g)) EXPECT_EQ(f.rejection, 1u) << f.held_out;
  g.kept = {{looser, tight}, {looser, tight}};
  for (const auto& f : hci14_leave_one_out(g)) EXPECT_EQ(f.rejection, 0u) << f.held_out;
}

TEST(EvalHci14Loo, AllowedRestrictsTheSettingsAFoldMayChoose) {
  const Hci14Grid g = three_scene_grid();
  // Setting 1 is the fold-c choice; with only setting 1 allowed, every fold takes it.
  const std::string only = g.settings[1].name;
  for (const auto& f : hci14_leave_one_out(g, [&](const Hci14Candidate& c) { return c.name == only; }))
    EXPECT_EQ(f.setting, 1u) << f.held_out;
}

TEST(EvalHci14Loo, EveryFocusSettingComesWithEveryFilterConsecutively) {
  // run_hci14_grid makes one pass over a scene's frames per focus setting and applies the filters to its maps, so
  // the filters of one focus setting must be consecutive, in hci14_candidate_filters()'s order.
  const auto settings = hci14_candidate_settings(FocusMeasureParams{});
  const auto filters = hci14_candidate_filters();
  ASSERT_GE(filters.size(), 2u);
  EXPECT_FALSE(filters.front().active()) << "the grid must hold the unfiltered settings";
  ASSERT_EQ(settings.size() % filters.size(), 0u);
  for (std::size_t s = 0; s < settings.size(); ++s) {
    const auto& first = settings[s - s % filters.size()];
    EXPECT_EQ(settings[s].filter.to_string(), filters[s % filters.size()].to_string()) << settings[s].name;
    EXPECT_EQ(settings[s].focus.kind, first.focus.kind) << settings[s].name;
    EXPECT_EQ(settings[s].focus.window, first.focus.window) << settings[s].name;
    EXPECT_EQ(settings[s].focus.level2_weight, first.focus.level2_weight) << settings[s].name;
    EXPECT_EQ(settings[s].focus.wavelet, first.focus.wavelet) << settings[s].name;
    EXPECT_EQ(settings[s].focus.levels, first.focus.levels) << settings[s].name;
  }
}
