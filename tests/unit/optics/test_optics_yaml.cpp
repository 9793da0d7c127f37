#include <gtest/gtest.h>

#include <functional>
#include <string>

#include "optics/focal_sweep_plan.hpp"
#include "optics/optics_params.hpp"

using namespace focusdepth;

namespace {

// The ConfigError message of f, or "" if it did not throw one.
std::string config_error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

OpticsParams optics_from(const std::string& text) {
  auto root = YamlSection::from_string(text, "optics.yaml");
  auto section = root.section("optics");
  return OpticsParams::from_yaml(section);
}

FocalSweepPlan sweep_from(const std::string& text) {
  auto root = YamlSection::from_string(text, "sweep.yaml");
  auto section = root.section("sweep");
  return FocalSweepPlan::from_yaml(section, TwoLensOptics{});
}

}  // namespace

TEST(OpticsParamsYaml, DefaultsWhenEmpty) {
  EXPECT_EQ(optics_from("optics: {}\n"), OpticsParams{});
}

TEST(OpticsParamsYaml, ReadsEveryKey) {
  const auto p = optics_from(
      "optics:\n  focal_length_mm: 16\n  sensor_distance_mm: 30\n  lens_separation_mm: 90\n"
      "  aperture_radius_mm: 2\n  pixel_pitch_um: 3.45\n  blur_floor_px: 0.5\n");
  EXPECT_DOUBLE_EQ(p.focal_length_mm, 16);
  EXPECT_DOUBLE_EQ(p.sensor_distance_mm, 30);
  EXPECT_DOUBLE_EQ(p.lens_separation_mm, 90);
  EXPECT_DOUBLE_EQ(p.aperture_radius_mm, 2);
  EXPECT_DOUBLE_EQ(p.pixel_pitch_um, 3.45);
  EXPECT_DOUBLE_EQ(p.blur_floor_px, 0.5);
}

TEST(OpticsParamsYaml, WriteYamlRoundTrips) {
  OpticsParams p;
  p.focal_length_mm = 16.123456789;
  p.pixel_pitch_um = 3.45;
  YAML::Emitter out;
  out << YAML::BeginMap << YAML::Key << "optics" << YAML::Value;
  p.write_yaml(out);
  out << YAML::EndMap;
  ASSERT_TRUE(out.good());
  EXPECT_EQ(optics_from(out.c_str()), p);
}

TEST(OpticsParamsYaml, ErrorsNameTheKey) {
  auto m = config_error_of([] { optics_from("optics:\n  focal_lenght_mm: 25\n"); });
  EXPECT_NE(m.find("optics.focal_lenght_mm: unknown key"), std::string::npos) << m;
  m = config_error_of([] { optics_from("optics:\n  aperture_radius_mm: -1\n"); });
  EXPECT_NE(m.find("optics.aperture_radius_mm"), std::string::npos) << m;
  m = config_error_of([] { optics_from("optics:\n  pixel_pitch_um: big\n"); });
  EXPECT_NE(m.find("optics.pixel_pitch_um"), std::string::npos) << m;
  m = config_error_of([] { optics_from("optics:\n  focal_length_mm: 50\n"); });  // D1 = 49 < f1
  EXPECT_NE(m.find("optics.sensor_distance_mm: must exceed focal_length_mm"), std::string::npos) << m;
  EXPECT_NE(m.find("optics.yaml:2"), std::string::npos) << m;
  m = config_error_of([] { optics_from("optics:\n  lens_separation_mm: 50\n"); });  // < 51.88 mm
  EXPECT_NE(m.find("optics.lens_separation_mm: must exceed"), std::string::npos) << m;
}

TEST(SweepPlanYaml, EachPlan) {
  EXPECT_EQ(sweep_from("sweep: {plan: uniform_distance}\n").size(), 191u);
  EXPECT_EQ(sweep_from("sweep: {plan: uniform_distance, near_m: 1, far_m: 2, step_m: 0.1}\n").size(), 11u);
  EXPECT_EQ(sweep_from("sweep: {plan: uniform_diopters, count: 12}\n").size(), 12u);
  EXPECT_EQ(sweep_from("sweep: {}\n").size(),
            FocalSweepPlan::depth_of_field_stepped(TwoLensOptics{}, 0.5, 10.0, 1.0).size());
  const auto sub = sweep_from("sweep: {plan: uniform_distance, subsample: 25}\n");
  ASSERT_EQ(sub.size(), 25u);
  EXPECT_DOUBLE_EQ(sub.planes.back().distance_m, sweep_from("sweep: {plan: uniform_distance}\n").planes.back().distance_m);
}

TEST(SweepPlanYaml, ErrorsNameTheKey) {
  auto m = config_error_of([] { sweep_from("sweep: {near_m: 3, far_m: 2}\n"); });
  EXPECT_NE(m.find("sweep.far_m: must be greater than near_m"), std::string::npos) << m;
  m = config_error_of([] { sweep_from("sweep: {plan: spiral}\n"); });
  EXPECT_NE(m.find("sweep.plan: 'spiral' is not one of"), std::string::npos) << m;
  m = config_error_of([] { sweep_from("sweep: {plan: uniform_diopters, step_m: 0.1}\n"); });
  EXPECT_NE(m.find("sweep.step_m: is only used with plan: uniform_distance"), std::string::npos) << m;
  m = config_error_of([] { sweep_from("sweep: {plan: uniform_diopters, count: 1}\n"); });
  EXPECT_NE(m.find("sweep.count"), std::string::npos) << m;
  m = config_error_of([] { sweep_from("sweep: {plan: uniform_diopters, count: 10, subsample: 11}\n"); });
  EXPECT_NE(m.find("sweep.subsample: asks for 11 planes but the plan has only 10"), std::string::npos) << m;
  m = config_error_of([] { sweep_from("sweep: {subsample: 1}\n"); });
  EXPECT_NE(m.find("sweep.subsample"), std::string::npos) << m;
  m = config_error_of([] { sweep_from("sweep: {stepm: 0.1}\n"); });
  EXPECT_NE(m.find("sweep.stepm: unknown key"), std::string::npos) << m;
  m = config_error_of([] { sweep_from("sweep: {plan: uniform_distance, step_m: 0.00001}\n"); });
  EXPECT_NE(m.find("sweep.step_m"), std::string::npos) << m;
  m = config_error_of([] { sweep_from("sweep: {blur_threshold_px: 0}\n"); });
  EXPECT_NE(m.find("sweep.blur_threshold_px"), std::string::npos) << m;
}
