#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "config/config_error.hpp"
#include "config/yaml_section.hpp"
#include "depth/depth_threshold.hpp"

using namespace focusdepth;

TEST(DepthThreshold, ParsesTheKinds) {
  EXPECT_EQ(DepthThreshold::parse("none").kind, DepthThreshold::Kind::none);
  const auto f = DepthThreshold::parse("fixed:0.25");
  EXPECT_EQ(f.kind, DepthThreshold::Kind::fixed);
  EXPECT_DOUBLE_EQ(f.value, 0.25);
  const auto v = DepthThreshold::parse("variable:0.02,-0.5e-1");
  EXPECT_EQ(v.kind, DepthThreshold::Kind::variable);
  EXPECT_DOUBLE_EQ(v.slope, 0.02);
  EXPECT_DOUBLE_EQ(v.shift, -0.05);
}

TEST(DepthThreshold, AcceptsByKind) {
  const auto none = DepthThreshold::parse("none");
  EXPECT_TRUE(none.accepts(1.0, 3.0));
  EXPECT_FALSE(none.accepts(NAN, 3.0));
  EXPECT_FALSE(none.accepts(0.1, NAN));

  const auto fixed = DepthThreshold::parse("fixed:0.1");
  EXPECT_TRUE(fixed.accepts(0.1, 3.0));
  EXPECT_FALSE(fixed.accepts(0.1000001, 3.0));

  // §3.2.3: a farther surface is allowed a larger σ².
  const auto variable = DepthThreshold::parse("variable:0.01,0.02");
  EXPECT_TRUE(variable.accepts(0.05, 5.0));   // bound 0.07
  EXPECT_FALSE(variable.accepts(0.05, 2.0));  // bound 0.04
  EXPECT_TRUE(variable.accepts(0.04, 2.0));
}

TEST(DepthThreshold, RoundTripsThroughToString) {
  for (const char* spec : {"none", "fixed:0.125", "variable:0.013,-0.25"}) {
    const auto t = DepthThreshold::parse(spec);
    const auto again = DepthThreshold::parse(t.to_string());
    EXPECT_EQ(again.kind, t.kind) << spec;
    EXPECT_EQ(again.value, t.value) << spec;
    EXPECT_EQ(again.slope, t.slope) << spec;
    EXPECT_EQ(again.shift, t.shift) << spec;
  }
}

TEST(DepthThreshold, RejectsMalformedSpecsQuotingThem) {
  for (const char* spec : {"", "None", "fixed", "fixed:", "fixed:abc", "fixed:-1", "fixed:1x", "fixed:nan",
                           "fixed:inf", "variable:1", "variable:a,b", "variable:1,", "variable:1,2,3", "mystery:1",
                           " fixed:1"}) {
    try {
      DepthThreshold::parse(spec);
      ADD_FAILURE() << "accepted '" << spec << "'";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("'" + std::string(spec) + "'"), std::string::npos) << e.what();
    }
  }
}

TEST(DepthThreshold, ReadsItsConfigKeyAndNamesFileAndLineOnError) {
  auto ok = YamlSection::from_string("method: argmax\nthreshold: variable:0.01,0.02\n", "depth.yaml");
  const auto t = DepthThreshold::from_yaml(ok);
  EXPECT_EQ(t.kind, DepthThreshold::Kind::variable);
  EXPECT_DOUBLE_EQ(t.shift, 0.02);

  auto absent = YamlSection::from_string("method: argmax\n", "depth.yaml");
  EXPECT_EQ(DepthThreshold::from_yaml(absent, "threshold", "fixed:0.3").value, 0.3);

  auto bad = YamlSection::from_string("method: argmax\nthreshold: fixed:-2\n", "depth.yaml");
  try {
    DepthThreshold::from_yaml(bad);
    ADD_FAILURE() << "accepted fixed:-2";
  } catch (const ConfigError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("depth.yaml:2"), std::string::npos) << msg;
    EXPECT_NE(msg.find("threshold"), std::string::npos) << msg;
    EXPECT_NE(msg.find("value must be >= 0"), std::string::npos) << msg;
  }
}

TEST(DepthThreshold, AutoParsesRoundTripsAndLeavesTheVerdictToThePeak) {
  const auto a = DepthThreshold::parse("auto");
  EXPECT_EQ(a.kind, DepthThreshold::Kind::automatic);
  EXPECT_EQ(DepthThreshold::parse(a.to_string()).kind, DepthThreshold::Kind::automatic);
  EXPECT_TRUE(a.accepts(0.9, 3.0));  // σ² and depth alone do not decide
  EXPECT_FALSE(a.accepts(NAN, 3.0));
  // Methods that see only σ² get the σ² bound the deployment used before auto; the others are themselves.
  const auto sigma2_only = a.for_sigma2_only();
  EXPECT_EQ(sigma2_only.kind, DepthThreshold::Kind::fixed);
  EXPECT_TRUE(sigma2_only.accepts(0.3, 3.0));
  EXPECT_FALSE(sigma2_only.accepts(0.31, 3.0));
  EXPECT_EQ(DepthThreshold::parse("fixed:0.05").for_sigma2_only().value, 0.05);
}

TEST(DepthThreshold, AutoPeakRuleIsScaleFreeAndWantsOneCompactPeak) {
  // A flat top of width L on the axis: mass L, spread L/√12, whatever L. The axis runs ±100 widths.
  for (const double width : {1e-3, 0.05, 30.0}) {
    const double at = 0.3 * width, half_span = 100 * width;  // its centre on the (centred) axis
    const PeakMoments top{width, at * width, (at * at + width * width / 12) * width};
    EXPECT_NEAR(top.spread_ratio(), 1 / std::sqrt(12.0), 1e-9);
    EXPECT_TRUE(DepthThreshold::accepts_peak(10.0, 1.0, top, half_span)) << width;
    EXPECT_TRUE(DepthThreshold::accepts_peak(1e-6, 1e-7, top, half_span)) << width;  // the gain cancels
    EXPECT_FALSE(DepthThreshold::accepts_peak(10.0, 5.0, top, half_span)) << width;  // barely above its floor
    // Two narrow peaks 10 widths apart: the same mass, spread 5 widths.
    const PeakMoments two{width, 0, 25 * width * width * width};
    EXPECT_FALSE(DepthThreshold::accepts_peak(10.0, 1.0, two, half_span)) << width;
  }
  EXPECT_FALSE(DepthThreshold::accepts_peak(0.0, 0.0, PeakMoments{1, 0, 0.01}, 10.0));  // nothing at all
}

// A lumpy top (spread 0.8 widths: a cell mixing nearby depths) is a surface inside the sweep, and a bump against its
// end (edge spread) when it sits there; a compact peak is accepted at the end too (a surface at the far plane).
TEST(DepthThreshold, AutoAcceptsALumpyPeakOnlyAwayFromTheSweepsEnds) {
  const double width = 0.01, half_span = 1.0;
  auto peak_at = [&](double centre, double spread_ratio) {
    const double spread = spread_ratio * width;
    return PeakMoments{width, centre * width, (centre * centre + spread * spread) * width};
  };
  const double inside = half_span - 2 * kAutoInsideWidths * width, near_end = half_span - 1.0 * width;
  EXPECT_NEAR(peak_at(inside, 0.8).widths_from_end(half_span), 2 * kAutoInsideWidths, 1e-9);
  EXPECT_NEAR(peak_at(-near_end, 0.8).widths_from_end(half_span), 1.0, 1e-9);  // either end
  EXPECT_TRUE(DepthThreshold::accepts_peak(10.0, 1.0, peak_at(inside, 0.8), half_span));
  EXPECT_TRUE(DepthThreshold::accepts_peak(10.0, 1.0, peak_at(-inside, 0.8), half_span));
  EXPECT_FALSE(DepthThreshold::accepts_peak(10.0, 1.0, peak_at(near_end, 0.8), half_span));
  EXPECT_FALSE(DepthThreshold::accepts_peak(10.0, 1.0, peak_at(-near_end, 0.8), half_span));
  EXPECT_TRUE(DepthThreshold::accepts_peak(10.0, 1.0, peak_at(near_end, 0.5), half_span));
  // Beyond the inside bound: not one peak anywhere; and the floor test still applies inside.
  EXPECT_FALSE(DepthThreshold::accepts_peak(10.0, 1.0, peak_at(0.0, kAutoMaxSpreadRatioInside + 0.05), half_span));
  EXPECT_FALSE(DepthThreshold::accepts_peak(10.0, 5.0, peak_at(inside, 0.8), half_span));
  // The same in any units: scaling the axis and the peak together changes nothing.
  const PeakMoments p = peak_at(inside, 0.8);
  const double k = 250.0;
  EXPECT_TRUE(DepthThreshold::accepts_peak(10.0, 1.0, PeakMoments{p.mass * k, p.first * k * k, p.second * k * k * k},
                                           half_span * k));
}
