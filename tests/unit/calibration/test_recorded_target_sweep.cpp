// Calibration from sweeps on disk, as a rail experiment records them: frames rendered through the TRUE optics at
// the powers the nominal optics plan, written with the focus distances the nominal optics give for those powers
// (what acquisition writes). Loading recovers the driven powers, and calibration the true optics.
#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <unistd.h>

#include <filesystem>

#include "calibration/optics_calibration.hpp"
#include "calibration/recorded_target_sweep.hpp"
#include "config/config_error.hpp"
#include "optics/focal_sweep_plan.hpp"
#include "sim/sweep_renderer.hpp"

using namespace focusdepth;
namespace fs = std::filesystem;

namespace {

OpticsParams true_optics() {
  OpticsParams t;  // 0.5 mm off the nominal D2 (β by 0.15 dpt), 9 % off in R
  t.lens_separation_mm = 110.5;
  t.aperture_radius_mm = 2.9;
  return t;
}

struct Recording {
  SweepManifest manifest;
  std::vector<double> powers;
  cv::Rect board;  // the board's pixels, a little inside its edges
};

// Renders the board at `distance_m` and writes it to dir/ as PNG frames plus sweep.yaml.
Recording record(const fs::path& dir, double distance_m) {
  Scene scene = Scene::load(std::string(FOCUSDEPTH_SOURCE_DIR) + "/deploy/scenes/checkerboard.yaml");
  scene.optics = true_optics();
  scene.set_layer_distance(scene.layer_index("board"), distance_m);
  const SweepRenderer renderer(scene, TwoLensOptics(true_optics()));
  const TwoLensOptics nominal{OpticsParams{}};
  fs::create_directories(dir);
  Recording r;
  r.manifest.path = (dir / "sweep.yaml").string();
  r.manifest.optics = OpticsParams{};  // the optics the recording converted lens powers with
  int index = 0;
  for (const auto& plane : FocalSweepPlan::depth_of_field_stepped(nominal, 0.5, 10.0).planes) {
    ++index;
    const std::string file = "frame_" + std::to_string(index) + ".png";
    cv::imwrite((dir / file).string(), renderer.render_at_power(plane.power_dpt, 11 + static_cast<unsigned>(index)));
    SweepFrame frame;
    frame.file = file;
    frame.index = index;
    frame.focus_distance_m = nominal.plane_for_focal_power_m(plane.power_dpt);
    r.manifest.frames.push_back(frame);
    r.powers.push_back(plane.power_dpt);
  }
  r.manifest.save(r.manifest.path);
  cv::Mat on_board;
  cv::compare(renderer.ground_truth_depth(), distance_m, on_board, cv::CMP_EQ);
  const cv::Rect box = cv::boundingRect(on_board);
  r.board = cv::Rect(box.x + 4, box.y + 4, box.width - 8, box.height - 8);
  return r;
}

fs::path scratch() {
  const fs::path dir = fs::temp_directory_path() / ("fd_recorded_target_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  return dir;
}

}  // namespace

TEST(RecordedTargetSweep, CalibrationFromRecordedSweepsRecoversTheTrueOptics) {
  const fs::path dir = scratch();
  std::vector<TargetSweep> sweeps;
  for (double d : {0.8, 1.5, 3.0}) {
    const Recording r = record(dir / std::to_string(d), d);
    const SweepManifest loaded = SweepManifest::load(r.manifest.path);
    TargetSweep s = load_target_sweep(loaded, d, *loaded.optics, FocusMeasureParams{}, r.board);
    ASSERT_EQ(s.lens_power_dpt.size(), r.powers.size());
    for (std::size_t k = 0; k < r.powers.size(); ++k) EXPECT_NEAR(s.lens_power_dpt[k], r.powers[k], 1e-6);
    EXPECT_GT(cv::countNonZero(s.target_mask), 100);
    sweeps.push_back(std::move(s));
  }
  const OpticsCalibration c = calibrate_optics(sweeps, OpticsParams{});
  std::printf("from disk: D2 %.3f +- %.4f mm (true %.3f), beta %.5f (true %.5f)\n", c.optics.lens_separation_mm,
              c.lens_separation_stderr_mm, true_optics().lens_separation_mm, c.beta_dpt,
              TwoLensOptics(true_optics()).beta_dpt());
  // The same tolerance as calibration from rendered focus maps: β within 0.01 dpt, D2 within 0.05 mm.
  EXPECT_NEAR(c.beta_dpt, TwoLensOptics(true_optics()).beta_dpt(), 0.01);
  EXPECT_NEAR(c.optics.lens_separation_mm, true_optics().lens_separation_mm, 0.05);
  fs::remove_all(dir);
}

TEST(RecordedTargetSweep, BadRecordingsAreInputErrorsNamingTheFile) {
  const fs::path dir = scratch();
  const Recording r = record(dir / "a", 1.5);
  SweepManifest no_distances = r.manifest;
  for (auto& f : no_distances.frames) f.focus_distance_m.reset();
  try {
    load_target_sweep(no_distances, 1.5, OpticsParams{}, FocusMeasureParams{});
    FAIL() << "no exception";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("focus_distance_m"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find(r.manifest.path), std::string::npos) << e.what();
  }
  EXPECT_THROW(load_target_sweep(r.manifest, 1.5, OpticsParams{}, FocusMeasureParams{}, cv::Rect(600, 400, 100, 100)),
               InputError);  // reaches outside 640×480
  EXPECT_THROW(load_target_sweep(r.manifest, 0.0, OpticsParams{}, FocusMeasureParams{}), InputError);
  fs::remove(dir / "a" / "frame_3.png");
  EXPECT_THROW(load_target_sweep(r.manifest, 1.5, OpticsParams{}, FocusMeasureParams{}), InputError);
  fs::remove_all(dir);
}
