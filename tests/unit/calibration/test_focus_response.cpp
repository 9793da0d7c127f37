// The focus response measured from target sweeps recovers the response the focus values were made with, within
// the uncertainty it states; the calibration file carries it and refuses malformed ones naming file and key.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>

#include "calibration/calibration_file.hpp"
#include "calibration/focus_response.hpp"
#include "config/config_error.hpp"
#include "depth/model/blur_profile.hpp"
#include "optics/focal_sweep_plan.hpp"

using namespace focusdepth;

namespace {

// Flat near focus and falling fast, as a pillbox's response (not the lognormal's shape).
double true_response(double sigma_px) { return 1.0 / (1.0 + std::pow(sigma_px / 1.6, 6)); }

// Target sweeps whose cells read a·G(σ) + b + noise, σ from the optics (what the renderer + measure give, with a
// known G): per cell its own gain and offset (the texture's contrast and the noise floor).
std::vector<TargetSweep> synthetic_sweeps(const OpticsParams& optics, double noise) {
  const TwoLensOptics lens(optics);
  const BlurProfile blur = BlurProfile::from_optics(lens);
  std::vector<double> powers;
  // Planes 1 px of blur apart (a 0.5 px depth-of-field step): the response is sampled near focus too.
  for (const auto& p : FocalSweepPlan::depth_of_field_stepped(lens, 0.5, 10.0, 0.5).planes)
    powers.push_back(p.power_dpt);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> gain(1.0, 3.0), offset(0.05, 0.3);
  std::normal_distribution<double> n01(0.0, 1.0);
  std::vector<TargetSweep> out;
  for (double d : {0.8, 1.0, 1.25, 1.5, 2.0, 3.0, 4.0}) {
    TargetSweep s;
    s.target_distance_m = d;
    s.lens_power_dpt = powers;
    const cv::Size grid(16, 16);
    cv::Mat a(grid, CV_64F), b(grid, CV_64F);
    for (int i = 0; i < a.rows * a.cols; ++i) {
      a.at<double>(i) = gain(rng);
      b.at<double>(i) = offset(rng);
    }
    for (double p : powers) {
      const double sigma = std::sqrt(blur.squared_px((p - lens.beta_dpt()) - 1.0 / d));
      cv::Mat fm(grid, CV_32F);
      for (int i = 0; i < fm.rows * fm.cols; ++i)
        fm.at<float>(i) =
            static_cast<float>(a.at<double>(i) * true_response(sigma) + b.at<double>(i) + noise * n01(rng));
      s.focus_maps.push_back(fm);
    }
    s.target_mask = cv::Mat(grid, CV_8U, cv::Scalar(255));
    out.push_back(std::move(s));
  }
  return out;
}

// The lognormal kernel of the same half width: what the model would use without the measurement.
double lognormal_like(double sigma_px, double half_width_px) {
  const double w = half_width_px / std::sqrt(std::exp(std::sqrt(2.0 * std::log(2.0))) - 1.0);  // g(w½) = ½
  const double l = std::log1p(sigma_px * sigma_px / (w * w));
  return std::exp(-0.5 * l * l);
}

std::string write_temp(const std::string& name, const std::string& text) {
  const std::string path = (std::filesystem::temp_directory_path() / name).string();
  std::ofstream(path) << text;
  return path;
}

}  // namespace

TEST(FocusResponse, RecoversAKnownResponseWithinItsUncertainty) {
  const OpticsParams optics;
  const FocusResponse r = measure_focus_response(synthetic_sweeps(optics, 0.01), optics, FocusMeasureParams{});
  ASSERT_GE(r.sigma_px.size(), 10u);
  double worst = 0, worst_lognormal = 0;
  const auto table = r.table();
  for (std::size_t i = 0; i < r.sigma_px.size(); ++i) {
    const double s = r.sigma_px[i];
    // Within 3 stated standard errors, plus 0.005 for the piecewise-linear representation between nodes.
    EXPECT_LE(std::abs(r.response[i] - true_response(s)), 3 * r.uncertainty[i] + 0.005)
        << "sigma " << s << " px: measured " << r.response[i] << " +- " << r.uncertainty[i] << ", true "
        << true_response(s);
    worst = std::max(worst, std::abs(r.response[i] - true_response(s)));
    worst_lognormal = std::max(worst_lognormal, std::abs(lognormal_like(s, table->half_width_px()) - true_response(s)));
    if (i > 0) {
      EXPECT_LE(r.response[i], r.response[i - 1]) << "not monotone at " << s << " px";
    }
  }
  // The uncertainty is informative (not so wide that anything passes), and the measurement tells this response
  // from the lognormal of the same width, which the model would otherwise use.
  double widest = 0;
  for (double u : r.uncertainty) widest = std::max(widest, u);
  std::printf("worst error %.4f, widest uncertainty %.4f, lognormal of that width off by %.4f\n", worst, widest,
              worst_lognormal);
  EXPECT_LT(widest, 0.05);
  EXPECT_LT(worst, 0.04);
  EXPECT_GT(worst_lognormal, 2 * widest);
  EXPECT_NEAR(table->half_width_px(), 1.6, 0.05);  // true_response(1.6) = 1/2
}

TEST(FocusResponse, TheTableIsMonotoneEvenFromNoisyCurves) {
  const OpticsParams optics;
  const FocusResponse r = measure_focus_response(synthetic_sweeps(optics, 0.2), optics, FocusMeasureParams{});
  EXPECT_DOUBLE_EQ(r.response.front(), 1.0);
  EXPECT_DOUBLE_EQ(r.response.back(), 0.0);
  for (std::size_t i = 1; i < r.response.size(); ++i) EXPECT_LE(r.response[i], r.response[i - 1]);
  EXPECT_NO_THROW(r.table());
}

TEST(CalibrationFile, RoundTripsOpticsAndResponses) {
  OpticsParams optics;
  optics.lens_separation_mm = 110.37;
  FocusResponse r =
      measure_focus_response(synthetic_sweeps(OpticsParams{}, 0.01), OpticsParams{}, FocusMeasureParams{});
  r.focus.first_level = 3;
  r.focus.window = 32;
  const std::string path = write_temp("fd_calibration_roundtrip.yaml", calibration_yaml(optics, {r}));
  const CalibrationFile c = CalibrationFile::load(path);
  EXPECT_DOUBLE_EQ(c.optics.lens_separation_mm, 110.37);
  ASSERT_EQ(c.responses.size(), 1u);
  ASSERT_EQ(c.responses[0].sigma_px.size(), r.sigma_px.size());
  for (std::size_t i = 0; i < r.sigma_px.size(); ++i) EXPECT_NEAR(c.responses[0].response[i], r.response[i], 1e-5);
  // Chosen by the focus measure it was measured with (the stride aside).
  FocusMeasureParams other_stride = r.focus;
  other_stride.stride = 1;
  EXPECT_NE(c.response_for(other_stride), nullptr);
  FocusMeasureParams level_one = r.focus;
  level_one.first_level = 1;
  EXPECT_EQ(c.response_for(level_one), nullptr);
}

TEST(CalibrationFile, AMalformedResponseIsAConfigErrorNamingFileAndKey) {
  const std::string optics = "optics: {lens_separation_mm: 110}\n";
  const auto message = [](const std::string& path) {
    try {
      CalibrationFile::load(path);
    } catch (const ConfigError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  const std::string rising =
      write_temp("fd_calibration_rising.yaml",
                 optics +
                     "focus_response:\n  - focus: {first_level: 1, window: 24, level2_weight: 16}\n"
                     "    sigma_px: [0, 1, 2, 4]\n    response: [1, 0.4, 0.6, 0]\n    uncertainty: [0, 0.1, 0.1, 0]\n");
  EXPECT_NE(message(rising).find("fd_calibration_rising.yaml"), std::string::npos) << message(rising);
  EXPECT_NE(message(rising).find("focus_response"), std::string::npos) << message(rising);
  EXPECT_NE(message(rising).find("response"), std::string::npos) << message(rising);
  const std::string short_uncertainty =
      write_temp("fd_calibration_uncertainty.yaml",
                 optics +
                     "focus_response:\n  - focus: {}\n    sigma_px: [0, 1, 2]\n    response: [1, 0.4, 0]\n"
                     "    uncertainty: [0, 0.1]\n");
  EXPECT_NE(message(short_uncertainty).find("uncertainty"), std::string::npos) << message(short_uncertainty);
  const std::string no_optics = write_temp("fd_calibration_no_optics.yaml", "focus_response: []\n");
  EXPECT_NE(message(no_optics).find("optics"), std::string::npos) << message(no_optics);
  const std::string unknown = write_temp("fd_calibration_unknown.yaml", optics + "focus_respons: []\n");
  EXPECT_NE(message(unknown).find("focus_respons"), std::string::npos) << message(unknown);
}

// The calibration replaces the lens constants; whether the frames breathe is the camera's the sweep was taken
// with: kept from the recording when the file says nothing, the file's when it says, and refused when the two differ.
TEST(CalibrationFile, KeepsTheRecordingsBreathingUnlessTheFileSaysOtherwise) {
  const CalibrationFile silent =
      CalibrationFile::load(write_temp("fd_calibration_silent.yaml", "optics: {lens_separation_mm: 110.4}\n"));
  const CalibrationFile on = CalibrationFile::load(
      write_temp("fd_calibration_breathing_on.yaml", "optics: {lens_separation_mm: 110.4, breathing: on}\n"));
  const CalibrationFile off = CalibrationFile::load(
      write_temp("fd_calibration_breathing_off.yaml", "optics: {lens_separation_mm: 110.4, breathing: off}\n"));
  EXPECT_FALSE(silent.breathing.has_value());
  EXPECT_EQ(on.breathing, std::optional<bool>(true));
  EXPECT_EQ(off.breathing, std::optional<bool>(false));
  OpticsParams breathing;
  breathing.breathing = true;
  const OpticsParams still;
  EXPECT_DOUBLE_EQ(silent.optics_for(breathing, "sweep.yaml").lens_separation_mm, 110.4);
  EXPECT_TRUE(silent.optics_for(breathing, "sweep.yaml").breathing);
  EXPECT_FALSE(silent.optics_for(still, "sweep.yaml").breathing);
  EXPECT_FALSE(silent.optics_for(std::nullopt, "sweep.yaml").breathing);
  EXPECT_TRUE(on.optics_for(std::nullopt, "sweep.yaml").breathing);
  EXPECT_TRUE(on.optics_for(breathing, "sweep.yaml").breathing);
  EXPECT_FALSE(off.optics_for(still, "sweep.yaml").breathing);
  // The optical axis the breathing scales about: the recording's unless the file places it.
  OpticsParams centred = breathing;
  centred.optical_center_px = std::array<double, 2>{300.0, 250.0};
  EXPECT_EQ(silent.optics_for(centred, "sweep.yaml").optical_center_px, centred.optical_center_px);
  const CalibrationFile placed = CalibrationFile::load(
      write_temp("fd_calibration_centre.yaml", "optics: {lens_separation_mm: 110.4, optical_center_px: [310, 240]}\n"));
  EXPECT_EQ(placed.optics_for(centred, "sweep.yaml").optical_center_px, (std::array<double, 2>{310.0, 240.0}));
  for (const auto& [file, recorded] : {std::pair{&on, still}, std::pair{&off, breathing}}) {
    try {
      file->optics_for(recorded, "sweep.yaml's optics:");
      ADD_FAILURE() << "no error for " << file->path;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(file->path), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("sweep.yaml's optics:"), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("breathing"), std::string::npos) << e.what();
    }
  }
}
