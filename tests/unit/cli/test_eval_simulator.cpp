// `focusdepth eval --psf / --optics / --breathing`: the option values and what they change in a scene.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "config/config_error.hpp"
#include "focusdepth/eval/eval_experiments.hpp"
#include "sim/sweep_renderer.hpp"

using namespace focusdepth;

namespace {

std::filesystem::path temp_dir() {
  const auto d = std::filesystem::temp_directory_path() / "fd_test_eval_simulator";
  std::filesystem::create_directories(d);
  return d;
}

Scene small_scene() {
  auto root = YamlSection::from_string(
      "image: {width: 96, height: 64}\ncamera: {hfov_deg: 10}\n"
      "layers:\n  - {distance_m: 3.0, size_m: [0.2, 0.2], texture: {checkerboard: {squares: 4}}}\n",
      "scene.yaml");
  return Scene::from_yaml(root, "");
}

}  // namespace

TEST(EvalSimulator, PsfOptionNamesAShapeOrAMeasuredTable) {
  EXPECT_EQ(parse_psf_option("gaussian").shape, PsfShape::gaussian);
  EXPECT_EQ(parse_psf_option("pillbox").shape, PsfShape::pillbox);
  EXPECT_EQ(parse_psf_option("pillbox_gaussian").shape, PsfShape::pillbox_gaussian);
  EXPECT_THROW(parse_psf_option("disk"), InputError);
  EXPECT_THROW(parse_psf_option("measured"), InputError);
  EXPECT_THROW(parse_psf_option("measured:"), InputError);
  EXPECT_THROW(parse_psf_option("measured:/nonexistent/psf.yaml"), InputError);
  const auto table = temp_dir() / "psf.yaml";
  std::ofstream(table) << "radius_step_px: 0.5\nprofiles:\n  - {blur_radius_px: 2, values: [1, 1, 1, 1, 1, 0]}\n";
  const DefocusPsf m = parse_psf_option("measured:" + table.string());
  ASSERT_EQ(m.shape, PsfShape::measured);
  ASSERT_TRUE(m.measured);
  EXPECT_EQ(m.measured->profiles().size(), 1u);
}

TEST(EvalSimulator, OpticsFileIsTheOpticsBlock) {
  const auto file = temp_dir() / "optics.yaml";
  std::ofstream(file) << "focal_length_mm: 25.2\nsensor_distance_mm: 49\nlens_separation_mm: 100\n"
                         "aperture_radius_mm: 2.5\npixel_pitch_um: 4.8\nblur_floor_px: 0.6\n";
  const OpticsParams o = load_optics_file(file.string());
  EXPECT_EQ(o, (OpticsParams{25.2, 49.0, 100.0, 2.5, 4.8, 0.6, false, std::nullopt, std::nullopt}));
  std::ofstream(file) << "focal_length_mm: 25.2\naperture: 2\n";  // unknown key
  EXPECT_THROW(load_optics_file(file.string()), ConfigError);
  std::ofstream(file) << "optics: {focal_length_mm: 25.2}\n";  // a sweep's wrapper is not the block
  EXPECT_THROW(load_optics_file(file.string()), ConfigError);
}

TEST(EvalSimulator, OverridesChangeOnlyWhatIsGiven) {
  Scene s = small_scene();
  SimulatorOverrides none;
  none.apply(s);
  EXPECT_EQ(s.psf.shape, PsfShape::gaussian);
  EXPECT_FALSE(s.optics);
  EXPECT_FALSE(s.breathing);
  EXPECT_EQ(describe_simulator(s),
            "psf gaussian, optics f1 25.2 mm D1 49 mm D2 110 mm R 3.2 mm pitch 4.8 um floor 0.8 px, breathing off");

  SimulatorOverrides all;
  all.psf = DefocusPsf{PsfShape::pillbox, nullptr};
  all.optics = OpticsParams{25.2, 49.0, 100.0, 2.5, 4.8, 0.6, false, std::nullopt, std::nullopt};
  all.breathing = true;
  all.apply(s);
  EXPECT_EQ(describe_simulator(s),
            "psf pillbox, optics f1 25.2 mm D1 49 mm D2 100 mm R 2.5 mm pitch 4.8 um floor 0.6 px, breathing on");
  // The renderer follows them: the same defocused frame differs from the default scene's.
  const SweepRenderer before(small_scene()), after(s);
  EXPECT_EQ(after.optics().params(), *all.optics);
  EXPECT_GT(cv::norm(before.render_irradiance(1.5), after.render_irradiance(1.5), cv::NORM_INF), 0.05);
}
