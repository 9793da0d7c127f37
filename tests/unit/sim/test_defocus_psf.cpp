#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <opencv2/imgproc.hpp>

#include "config/config_error.hpp"
#include "sim/defocus_blur.hpp"
#include "sim/defocus_psf.hpp"
#include "sim/sweep_renderer.hpp"

using namespace focusdepth;

namespace {

constexpr double kPi = 3.14159265358979323846;

DefocusPsf shape(PsfShape s) { return DefocusPsf{s, nullptr}; }

// A unit point in the middle of a zero image with room for radius_px of blur, blurred; returns the result.
cv::Mat blurred_point(const DefocusPsf& psf, double radius_px, double floor_px) {
  const int m = defocus_psf_margin_px(psf, radius_px, floor_px) + 2;
  cv::Mat src = cv::Mat::zeros(2 * m + 1, 2 * m + 1, CV_32FC1), dst;
  src.at<float>(m, m) = 1.0f;
  defocus_psf_blur(src, dst, psf, radius_px, floor_px, cv::Rect(0, 0, src.cols, src.rows));
  return dst;
}

// A vertical step edge (0 left of column `edge`, 1 from it) blurred; returns the middle row.
std::vector<double> blurred_edge_row(const DefocusPsf& psf, double radius_px, double floor_px, int width = 200) {
  const int m = defocus_psf_margin_px(psf, radius_px, floor_px);
  cv::Mat src = cv::Mat::zeros(2 * m + 21, width + 2 * m, CV_32FC1), dst;
  src(cv::Rect(m + width / 2, 0, width / 2 + m, src.rows)).setTo(1.0);
  const cv::Rect want(m, m, width, 21);
  defocus_psf_blur(src, dst, psf, radius_px, floor_px, want);
  std::vector<double> row(static_cast<std::size_t>(width));
  for (int x = 0; x < width; ++x) row[static_cast<std::size_t>(x)] = dst.at<float>(10, x);
  return row;
}

// Where a rising profile first crosses `level`, linearly interpolated, in pixel-centre coordinates.
double crossing(const std::vector<double>& row, double level) {
  for (std::size_t x = 1; x < row.size(); ++x)
    if (row[x - 1] < level && row[x] >= level)
      return static_cast<double>(x - 1) + (level - row[x - 1]) / (row[x] - row[x - 1]);
  return NAN;
}

double width_10_90(const std::vector<double>& row) { return crossing(row, 0.9) - crossing(row, 0.1); }

// The step response of a unit disk: the disk's area left of x, over π.
double disk_step(double x) {
  const double d = -std::clamp(x, -1.0, 1.0);
  return (std::acos(d) - d * std::sqrt(1 - d * d)) / kPi;
}

// The 10–90 % width of the step response of a disk of radius r, smoothed by `boxes` 1 px boxes (a pixel's area
// coverage: the kernel's, and the rendered edge's own), by fine numerical integration, then sampled at pixel
// centres `phase` + k px from the edge and measured by the same linear interpolation as the rendered rows.
double disk_10_90(double r, int boxes, double phase = 0.5) {
  const double dt = 0.005;
  const int per_px = 200, n = static_cast<int>((2 * r + 2 * boxes + 2) / dt);
  const double t0 = -r - boxes - 1;
  std::vector<double> f(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) f[static_cast<std::size_t>(i)] = disk_step((t0 + i * dt) / r);
  for (int b = 0; b < boxes; ++b) {  // centred moving average over 1 px
    std::vector<double> g(f.size());
    for (int i = 0; i < n; ++i) {
      double sum = 0;
      for (int j = -per_px / 2; j < per_px / 2; ++j) sum += f[static_cast<std::size_t>(std::clamp(i + j, 0, n - 1))];
      g[static_cast<std::size_t>(i)] = sum / per_px;
    }
    f = g;
  }
  std::vector<double> sampled;
  for (double t = phase + std::floor(t0) ; t < t0 + n * dt; t += 1.0)
    sampled.push_back(t < t0 ? 0.0 : f[std::min(static_cast<std::size_t>((t - t0) / dt), f.size() - 1)]);
  return crossing(sampled, 0.9) - crossing(sampled, 0.1);
}

// A table of pillbox profiles (1 inside the radius, 0 beyond) sampled every 0.01 px.
std::string pillbox_table(const std::vector<double>& radii) {
  std::string t = "radius_step_px: 0.01\nprofiles:\n";
  for (double r : radii) {
    t += "  - blur_radius_px: " + std::to_string(r) + "\n    values: [";
    const int n = static_cast<int>(std::floor(r / 0.01)) + 2;
    for (int i = 0; i < n; ++i) t += (i ? ", " : "") + std::string(i * 0.01 <= r ? "1" : "0");
    t += "]\n";
  }
  return t;
}

Scene parse(const std::string& text) {
  auto root = YamlSection::from_string(text, "scene.yaml");
  return Scene::from_yaml(root, "");
}

}  // namespace

TEST(DefocusPsf, EveryShapeConservesEnergyOnTheDirectAndTheDftPath) {
  auto table = std::make_shared<const MeasuredPsf>([] {
    auto root = YamlSection::from_string(pillbox_table({0.0, 3.0, 20.0}), "psf.yaml");
    return MeasuredPsf::from_yaml(root);
  }());
  for (DefocusPsf psf : {shape(PsfShape::gaussian), shape(PsfShape::pillbox), shape(PsfShape::pillbox_gaussian),
                         DefocusPsf{PsfShape::measured, table}})
    for (double r : {0.0, 0.3, 0.7, 2.5, 6.0, 12.0, 40.0}) {
      const cv::Mat b = blurred_point(psf, r, 0.6);
      // The Gaussian is cut at 3 sigma (defocus_margin_px), which leaves out 0.3 % of it.
      const double tolerance = psf.shape == PsfShape::gaussian ? 4e-3 : 1e-4;
      EXPECT_NEAR(cv::sum(b)[0], 1.0, tolerance) << psf_shape_name(psf.shape) << " radius " << r;
      if (psf.shape != PsfShape::gaussian) {
        const cv::Mat k = defocus_psf_kernel(psf, r, 0.6);
        EXPECT_NEAR(cv::sum(k)[0], 1.0, 1e-5) << psf_shape_name(psf.shape) << " radius " << r;
      }
    }
}

TEST(DefocusPsf, PillboxBelowHalfAPixelIsTheIdentity) {
  cv::Mat src(40, 40, CV_32FC2), dst;
  cv::randu(src, 0.0, 1.0);
  for (double r : {0.0, 0.3, 0.5}) {
    defocus_psf_blur(src, dst, shape(PsfShape::pillbox), r, 0.6, cv::Rect(5, 5, 30, 30));
    EXPECT_EQ(cv::norm(dst, src(cv::Rect(5, 5, 30, 30)), cv::NORM_INF), 0.0) << r;
  }
}

TEST(DefocusPsf, PillboxEdgeWidthIsTheDisksForSmallAndLargeRadii) {
  // The bare disk's 10–90 % width is 1.374 r (area fraction 0.1 left of x = −0.687 r).
  ASSERT_NEAR(disk_10_90(100.0, 0), 137.4, 0.1);
  for (double r : {1.5, 3.0, 10.0, 30.0}) {
    const double w = width_10_90(blurred_edge_row(shape(PsfShape::pillbox), r, 0.0));
    // The kernel's pixels hold the disk's area over them: a 1 px box on top of the disk (the discrete convolution
    // of a pixel step with it differs from the sampled continuous one by up to ~0.15 px at the smallest radii).
    EXPECT_NEAR(w, disk_10_90(r, 1), 0.15 + 0.005 * r) << "radius " << r;
  }
  // The Gaussian of the same eq. 3.25 radius (as sigma) is twice as wide (2.56 sigma): the shapes differ.
  const double gw = width_10_90(blurred_edge_row(shape(PsfShape::gaussian), 10.0, 0.0));
  EXPECT_NEAR(gw, 2.563 * 10.0, 0.4);
}

TEST(DefocusPsf, PillboxFollowsTheRadiusContinuously) {
  // The anti-aliased disk grows smoothly: the edge's width rises monotonically in 0.25 px radius steps.
  double last = 0;
  for (double r = 1.0; r <= 4.0; r += 0.25) {
    const double w = width_10_90(blurred_edge_row(shape(PsfShape::pillbox), r, 0.0));
    EXPECT_GT(w, last) << "radius " << r;
    last = w;
  }
}

TEST(DefocusPsf, DftPathEqualsDirectConvolution) {
  cv::Mat src = cv::Mat::zeros(120, 140, CV_32FC2), dst, direct;
  cv::randu(src(cv::Rect(30, 30, 80, 60)), 0.0, 1.0);
  for (double r : {9.0, 14.5}) {
    const cv::Mat k = defocus_psf_kernel(shape(PsfShape::pillbox_gaussian), r, 0.6);
    ASSERT_GT(k.rows, 17);
    defocus_psf_blur(src, dst, shape(PsfShape::pillbox_gaussian), r, 0.6, cv::Rect(20, 20, 100, 80));
    cv::filter2D(src, direct, -1, k, cv::Point(-1, -1), 0, cv::BORDER_CONSTANT);
    EXPECT_LT(cv::norm(dst, direct(cv::Rect(20, 20, 100, 80)), cv::NORM_INF), 1e-5) << r;
  }
}

TEST(DefocusPsf, PillboxGaussianAtRadiusZeroIsTheFloorsGaussian) {
  cv::Mat src(60, 60, CV_32FC1), a, b;
  cv::randu(src, 0.0, 1.0);
  const cv::Rect want(10, 10, 40, 40);
  for (double floor : {0.6, 0.8, 1.5}) {
    defocus_psf_blur(src, a, shape(PsfShape::pillbox_gaussian), 0.0, floor, want);
    defocus_psf_blur(src, b, shape(PsfShape::gaussian), 0.0, floor, want);
    EXPECT_LT(cv::norm(a, b, cv::NORM_INF), 1e-5) << floor;
  }
  // And the floor widens the pillbox's edge as variances add: 10–90 % of the softened disk exceeds the disk's.
  const double disk = width_10_90(blurred_edge_row(shape(PsfShape::pillbox), 5.0, 0.0));
  const double soft = width_10_90(blurred_edge_row(shape(PsfShape::pillbox_gaussian), 5.0, 1.5));
  EXPECT_GT(soft, disk + 0.3);
}

TEST(DefocusPsf, MeasuredTableOfPillboxesReproducesThePillbox) {
  auto root = YamlSection::from_string(pillbox_table({0.0, 2.0, 8.0, 20.0}), "psf.yaml");
  const DefocusPsf measured{PsfShape::measured, std::make_shared<const MeasuredPsf>(MeasuredPsf::from_yaml(root))};
  // At tabulated radii and between them (stretched profiles blended): the same edge as the pillbox's.
  for (double r : {2.0, 8.0, 5.0, 13.0, 30.0}) {
    const auto m = blurred_edge_row(measured, r, 0.0), p = blurred_edge_row(shape(PsfShape::pillbox), r, 0.0);
    double worst = 0;
    for (std::size_t i = 0; i < m.size(); ++i) worst = std::max(worst, std::abs(m[i] - p[i]));
    EXPECT_LT(worst, 0.02) << "radius " << r;
    EXPECT_NEAR(width_10_90(m), width_10_90(p), 0.1) << "radius " << r;
  }
}

TEST(DefocusPsf, MeasuredTableFormatIsChecked) {
  const auto bad = [](const std::string& text) {
    auto root = YamlSection::from_string(text, "psf.yaml");
    EXPECT_THROW(MeasuredPsf::from_yaml(root), ConfigError) << text;
  };
  bad("profiles: [{blur_radius_px: 1, values: [1, 0]}]\n");                                  // no step
  bad("radius_step_px: 0.5\nprofiles: []\n");                                                 // no profile
  bad("radius_step_px: 0.5\nprofiles: [{blur_radius_px: 1, values: []}]\n");                  // no samples
  bad("radius_step_px: 0.5\nprofiles: [{blur_radius_px: 1, values: [0, 0]}]\n");              // all zero
  bad("radius_step_px: 0.5\nprofiles: [{blur_radius_px: 1, values: [1, -1]}]\n");             // negative
  bad("radius_step_px: 0.5\nprofiles: [{blur_radius_px: 2, values: [1]}, {blur_radius_px: 1, values: [1]}]\n");
  bad("radius_step_px: 0.5\nprofiles: [{blur_radius_px: 1, values: [1], colour: red}]\n");    // unknown key
}

TEST(DefocusPsf, SceneChoosesThePsf) {
  const std::string layer = "layers:\n  - {distance_m: 2.0, size_m: [0.5, 0.5], texture: {flat: {value: 1.0}}}\n";
  EXPECT_EQ(parse(layer).psf.shape, PsfShape::gaussian);
  EXPECT_FALSE(parse(layer).breathing);
  EXPECT_EQ(parse("psf: pillbox\n" + layer).psf.shape, PsfShape::pillbox);
  EXPECT_EQ(parse("psf: pillbox_gaussian\nbreathing: on\n" + layer).psf.shape, PsfShape::pillbox_gaussian);
  EXPECT_TRUE(parse("breathing: on\n" + layer).breathing);
  EXPECT_THROW(parse("psf: disk\n" + layer), ConfigError);
  EXPECT_THROW(parse("psf: measured\n" + layer), ConfigError);  // no psf_table
  EXPECT_THROW(parse("psf: pillbox\npsf_table: x.yaml\n" + layer), ConfigError);
  EXPECT_THROW(parse("psf: measured\npsf_table: /nonexistent/psf.yaml\n" + layer), ConfigError);
  EXPECT_THROW(parse("breathing: sometimes\n" + layer), ConfigError);

  const auto dir = std::filesystem::temp_directory_path() / "fd_test_psf_scene";
  std::filesystem::create_directories(dir);
  std::ofstream(dir / "psf.yaml") << pillbox_table({0.0, 4.0});
  std::ofstream(dir / "s.yaml") << "psf: measured\npsf_table: psf.yaml\n" + layer;
  const Scene s = Scene::load((dir / "s.yaml").string());
  ASSERT_EQ(s.psf.shape, PsfShape::measured);
  ASSERT_TRUE(s.psf.measured);
  EXPECT_EQ(s.psf.measured->profiles().size(), 2u);
  std::filesystem::remove_all(dir);
}

TEST(DefocusPsf, RenderedPillboxEdgeHasTheEq325Radius) {
  // A white square at 3 m on black focused at 2.4 m: the pillbox's edge is the disk's of the optics' radius.
  const std::string layer = "camera: {hfov_deg: 23.7}\noptics: {blur_floor_px: 0.0}\n"
                            "layers:\n  - {distance_m: 3.0, size_m: [0.6, 0.6], texture: {flat: {value: 1.0}}}\n";
  const SweepRenderer r(parse("psf: pillbox\n" + layer));
  const double radius = r.optics().blur_radius_px(3.0, 2.4);
  ASSERT_GT(radius, 3.0);
  const cv::Mat im = r.render_irradiance(2.4);
  std::vector<double> row(320);
  for (int x = 0; x < 320; ++x) row[static_cast<std::size_t>(x)] = im.at<float>(240, x);
  // Two pixel boxes: the kernel's area coverage and the square's anti-aliased edge.
  const double edge = 320.0 - 0.3 * r.scene().focal_length_px() / 3.0;  // pixel x spans [x, x + 1)
  const double phase = std::ceil(edge - 0.5) + 0.5 - edge;              // first pixel centre right of it
  EXPECT_NEAR(width_10_90(row), disk_10_90(radius, 2, phase), 0.05 + 0.005 * radius);
  // Energy: the blurred square's total irradiance is its area (the blur keeps every surface's light).
  EXPECT_NEAR(cv::sum(im)[0] / cv::sum(r.render_irradiance(3.0))[0], 1.0, 1e-3);
}

TEST(FocusBreathing, ImageScaleFollowsTheChiefRayMagnification) {
  // The optics: an object at 4 m is imaged ~18 % larger focused at 10 m than at 0.5 m.
  const std::string optics = "optics: {focal_length_mm: 25.2, sensor_distance_mm: 49, lens_separation_mm: 100, "
                             "aperture_radius_mm: 2.5, pixel_pitch_um: 4.8, blur_floor_px: 0.6}\n"
                             "camera: {hfov_deg: 23.7}\n";
  const std::string layer = "layers:\n  - {distance_m: 4.0, size_m: [0.8, 0.6], texture: {flat: {value: 1.0}}}\n";
  // The blur keeps the light, so the summed irradiance of the white rectangle is its area: √ of the ratio is the
  // image scale ratio.
  const auto scale_ratio = [&](const std::string& breathing) {
    const SweepRenderer r(parse(optics + breathing + layer));
    return std::sqrt(cv::sum(r.render_irradiance(10.0))[0] / cv::sum(r.render_irradiance(0.5))[0]);
  };
  const TwoLensOptics o(OpticsParams{25.2, 49.0, 100.0, 2.5, 4.8, 0.6, false, std::nullopt, std::nullopt});
  // The chief ray through the main lens's centre: D1·h / |D2 + o − o·D2·P2|.
  const auto height = [&](double plane) {
    const double p2 = o.focal_power_dpt(plane);
    return 0.049 / std::abs(0.1 + 4.0 - 4.0 * 0.1 * p2);
  };
  const double expected = height(10.0) / height(0.5);
  EXPECT_NEAR(expected, 1.18, 0.01);
  EXPECT_NEAR(scale_ratio("breathing: on\n"), expected, 0.003);
  EXPECT_NEAR(scale_ratio("breathing: off\n"), 1.0, 0.002);
  // In focus the breathing scale is 1: the frame focused on the object matches the pinhole projection.
  const SweepRenderer on(parse(optics + "breathing: on\n" + layer)), off(parse(optics + layer));
  EXPECT_NEAR(cv::sum(on.render_irradiance(4.0))[0] / cv::sum(off.render_irradiance(4.0))[0], 1.0, 1e-3);
}
