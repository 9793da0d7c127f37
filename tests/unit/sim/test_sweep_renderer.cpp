#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <thread>

#include "io/float_tiff.hpp"
#include "optics/focal_sweep_plan.hpp"
#include "sim/sweep_renderer.hpp"

using namespace focusdepth;

namespace {

Scene parse(const std::string& text) {
  auto root = YamlSection::from_string(text, "scene.yaml");
  return Scene::from_yaml(root, "");
}

// Focus on a region: variance of the Laplacian (a standard sharpness score, independent of the project's own
// focus measures so that this test checks the renderer alone).
double sharpness(const cv::Mat& frame, cv::Rect region) {
  cv::Mat region_f32, lap;
  frame(region).convertTo(region_f32, CV_32F);
  cv::Laplacian(region_f32, lap, CV_32F);
  cv::Scalar mean, stddev;
  cv::meanStdDev(lap, mean, stddev);
  return stddev[0] * stddev[0];
}

// A 640×480 noise-textured wall at 2 m filling the frame, 23.7° wide, with low sensor noise.
const std::string kWall =
    "camera: {hfov_deg: 23.7}\nnoise: {read_noise_e: 2}\n"
    "layers:\n  - {distance_m: 2.0, size_m: [1.5, 1.2], texture: {noise: {scale_px: 1.5, seed: 5}}}\n";

}  // namespace

TEST(SweepRenderer, DeterministicForASeedAndDifferentAcrossSeeds) {
  const SweepRenderer r(parse(kWall));
  ASSERT_EQ(r.image_size(), cv::Size(640, 480));
  const cv::Mat a = r.render(1.5, 42), b = r.render(1.5, 42), c = r.render(1.5, 43);
  ASSERT_EQ(a.type(), CV_8UC1);
  ASSERT_EQ(a.size(), cv::Size(640, 480));
  EXPECT_EQ(cv::norm(a, b, cv::NORM_INF), 0.0);
  EXPECT_GT(cv::norm(a, c, cv::NORM_L1), 0.0);
  // A second renderer of the same scene draws the same frame; a different scene seed changes the noise.
  EXPECT_EQ(cv::norm(a, SweepRenderer(parse(kWall)).render(1.5, 42), cv::NORM_INF), 0.0);
  EXPECT_GT(cv::norm(a, SweepRenderer(parse(kWall + "seed: 1\n")).render(1.5, 42), cv::NORM_L1), 0.0);
  // Without noise the frames differ only in noise: the irradiance is seed-free.
  cv::Mat ia, ic;
  a.convertTo(ia, CV_32F, 1.0 / (0.8 * 255.0));
  c.convertTo(ic, CV_32F, 1.0 / (0.8 * 255.0));
  EXPECT_LT(cv::norm(ia, ic, cv::NORM_L1) / ia.total(), 0.02);
}

TEST(SweepRenderer, InFocusFrameIsSharperThanDefocused) {
  const SweepRenderer r(parse(kWall));
  const cv::Rect centre(200, 140, 240, 200);
  const double focused = sharpness(r.render(2.0, 1), centre);
  EXPECT_GT(focused, 3.0 * sharpness(r.render(1.0, 1), centre));
  EXPECT_GT(focused, 3.0 * sharpness(r.render(6.0, 1), centre));
}

TEST(SweepRenderer, SharpnessPeaksAtTheLayerDistanceOverASweep) {
  const SweepRenderer r(parse(kWall));
  const auto plan = FocalSweepPlan::uniform_distance(r.optics(), 1.0, 4.0, 0.1);
  const cv::Rect centre(200, 140, 240, 200);
  double best = -1;
  double best_plane = 0;
  for (const FocalPlane& p : plan.planes) {
    const double s = sharpness(r.render(p.distance_m, static_cast<std::uint64_t>(p.index)), centre);
    if (s > best) best = s, best_plane = p.distance_m;
  }
  EXPECT_NEAR(best_plane, 2.0, 0.051);
}

TEST(SweepRenderer, BlurFollowsTheOpticsModel) {
  // A white square on black, noise-free irradiance: the blurred edge profile's spread equals total_blur_px.
  const SweepRenderer r(parse("camera: {hfov_deg: 23.7}\n"
                              "layers:\n  - {distance_m: 3.0, size_m: [0.6, 0.6], texture: {flat: {value: 1.0}}}\n"));
  const double plane = 2.4;
  const double sigma = r.optics().total_blur_px(3.0, plane);
  ASSERT_GT(sigma, 3.0);
  const cv::Mat im = r.render_irradiance(plane);
  // The derivative of a blurred step along the centre row is the Gaussian line spread: its sd is sigma (with the
  // 1/12 px² of the edge's pixel-area coverage). Pixel x spans [x, x+1) in edge coordinates, so the difference of
  // pixels x−1 and x belongs at x.
  const int y = 240;
  double mass = 0, mean = 0, second = 0;
  for (int x = 1; x < 320; ++x) {
    const double d = im.at<float>(y, x) - im.at<float>(y, x - 1);
    mass += d;
    mean += d * x;
  }
  mean /= mass;
  for (int x = 1; x < 320; ++x) {
    const double d = im.at<float>(y, x) - im.at<float>(y, x - 1);
    second += d * (x - mean) * (x - mean);
  }
  EXPECT_NEAR(mass, 1.0, 0.01);
  // The left edge sits at 320 − 0.3·f/3 px.
  const double edge = 320.0 - 0.3 * r.scene().focal_length_px() / 3.0;
  EXPECT_NEAR(mean, edge, 0.05);
  EXPECT_NEAR(std::sqrt(second / mass), std::sqrt(sigma * sigma + 1.0 / 12.0), 0.03 * sigma);
}

TEST(SweepRenderer, NearLayerOccludesFarOneInRenderingAndGroundTruth) {
  // Listed near-first on purpose: order in the file must not decide occlusion, distance does.
  const std::string scene =
      "camera: {hfov_deg: 23.7}\nnoise: {read_noise_e: 0, full_well_e: 1000000}\n"
      "layers:\n"
      "  - {name: near, distance_m: 1.0, size_m: [0.1, 0.1], texture: {flat: {value: 0.1}}}\n"
      "  - {name: far, distance_m: 5.0, size_m: [1.6, 1.2], texture: {flat: {value: 0.9}}}\n";
  const SweepRenderer r(parse(scene));
  const cv::Mat gt = r.ground_truth_depth();
  ASSERT_EQ(gt.type(), CV_32FC1);
  EXPECT_FLOAT_EQ(gt.at<float>(240, 320), 1.0f);
  EXPECT_FLOAT_EQ(gt.at<float>(240, 320 + 120), 5.0f);  // beside the near square (76 px wide)
  EXPECT_TRUE(std::isnan(gt.at<float>(5, 5)));          // outside the far layer (it is 488×366 px)
  const cv::Mat frame = r.render(1.0, 3);
  EXPECT_NEAR(frame.at<std::uint8_t>(240, 320), 0.1 * 0.8 * 255, 2.0);
  EXPECT_NEAR(frame.at<std::uint8_t>(240, 440), 0.9 * 0.8 * 255, 2.0);
  EXPECT_LE(frame.at<std::uint8_t>(5, 5), 1);
  // Focused far, the near square is blurred (sigma ≈ 33 px) but still hides what is behind its centre.
  const cv::Mat far_focus = r.render_irradiance(5.0);
  EXPECT_LT(far_focus.at<float>(240, 320), 0.5);
  EXPECT_GT(far_focus.at<float>(240, 320), 0.1);  // its blurred edges let the far layer in: partial occlusion
}

TEST(SweepRenderer, MovingLayerApproachesOverTime) {
  const std::string scene =
      "camera: {hfov_deg: 23.7}\n"
      "layers:\n  - {distance_m: 12, size_m: [1.8, 1.4], texture: {noise: {scale_px: 2}},"
      " approach_speed_mps: 10, min_distance_m: 2}\n";
  const SweepRenderer r(parse(scene));
  const auto count = [](const cv::Mat& gt) { return cv::countNonZero(gt == gt); };  // non-NaN pixels
  const cv::Mat gt0 = r.ground_truth_depth(0.0), gt1 = r.ground_truth_depth(0.5), gt2 = r.ground_truth_depth(3.0);
  EXPECT_FLOAT_EQ(gt0.at<float>(240, 320), 12.0f);
  EXPECT_FLOAT_EQ(gt1.at<float>(240, 320), 7.0f);
  EXPECT_FLOAT_EQ(gt2.at<float>(240, 320), 2.0f);  // clamped at min_distance_m
  EXPECT_GT(count(gt1), 2 * count(gt0));           // nearer → larger in the image (∝ 1/d²)
  const double f = r.scene().focal_length_px();
  EXPECT_NEAR(count(gt0), (1.8 * f / 12) * (1.4 * f / 12), 2 * (1.8 + 1.4) * f / 12 + 4);
  // The frame follows: focused at 7 m it is sharp at t = 0.5 s and blurred at t = 0.
  const cv::Rect centre(280, 200, 80, 80);
  EXPECT_GT(sharpness(r.render(7.0, 1, 0.5), centre), 2.0 * sharpness(r.render(7.0, 1, 0.0), centre));
}

TEST(SweepRenderer, DepthMapSceneBlursEachRegionByItsDepth) {
  const auto dir = std::filesystem::temp_directory_path() /
                   ("fd_sim_depthmap_" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()));
  std::filesystem::create_directories(dir);
  cv::Mat aif(120, 160, CV_8UC1);
  cv::randu(aif, 20, 230);
  cv::Mat depth(120, 160, CV_32FC1, cv::Scalar(1.0f));
  depth(cv::Rect(80, 0, 80, 120)).setTo(3.0f);  // left half at 1 m, right half at 3 m
  ASSERT_TRUE(cv::imwrite((dir / "aif.png").string(), aif));
  write_float_tiff((dir / "depth.tiff").string(), depth);
  std::ofstream(dir / "s.yaml") << "all_in_focus: aif.png\ndepth: depth.tiff\nnoise: {read_noise_e: 1}\n";
  const SweepRenderer r(Scene::load((dir / "s.yaml").string()));
  std::filesystem::remove_all(dir);

  EXPECT_EQ(r.image_size(), cv::Size(160, 120));
  const cv::Mat gt = r.ground_truth_depth();
  EXPECT_FLOAT_EQ(gt.at<float>(60, 20), 1.0f);
  EXPECT_FLOAT_EQ(gt.at<float>(60, 140), 3.0f);
  const cv::Rect left(10, 10, 50, 100), right(100, 10, 50, 100);
  const cv::Mat at1 = r.render(1.0, 1), at3 = r.render(3.0, 1);
  EXPECT_GT(sharpness(at1, left), 5.0 * sharpness(at3, left));
  EXPECT_GT(sharpness(at3, right), 5.0 * sharpness(at1, right));
  // In focus the image is the all-in-focus one up to the blur floor and noise.
  cv::Mat expected;
  cv::GaussianBlur(aif, expected, cv::Size(0, 0), r.optics().params().blur_floor_px);
  cv::Mat in_focus_region, expected_region;
  at1(left).convertTo(in_focus_region, CV_32F);
  expected(left).convertTo(expected_region, CV_32F, 0.8);  // exposure 0.8 of full scale
  EXPECT_LT(cv::norm(in_focus_region, expected_region, cv::NORM_L1) / left.area(), 2.0);
}

TEST(SweepRenderer, ShippedScenesRenderWithObjectsInFocusAtTheirDistance) {
  const std::string dir = std::string(FOCUSDEPTH_SOURCE_DIR) + "/deploy/scenes/";
  const SweepRenderer three(Scene::load(dir + "three_objects.yaml"));
  const cv::Mat gt = three.ground_truth_depth();
  for (double d : {1.0, 2.0, 4.0}) {
    // The region of the object at d in the ground truth, shrunk so that neighbours' blurred edges stay out.
    cv::Mat mask = (gt == static_cast<float>(d));
    cv::erode(mask, mask, cv::Mat(), cv::Point(-1, -1), 12);
    const cv::Rect box = cv::boundingRect(mask);
    ASSERT_GT(box.area(), 1000) << d;
    // Noise-free, so that the comparison is of texture only (the photographs are not all richly textured).
    const double at_d = sharpness(three.render_irradiance(d), box);
    for (double other : {1.0, 2.0, 4.0}) {
      if (other == d) continue;
      EXPECT_GT(at_d, 3.0 * sharpness(three.render_irradiance(other), box)) << d << " vs " << other;
    }
  }
  Scene board_scene = Scene::load(dir + "checkerboard.yaml");
  board_scene.set_layer_distance(board_scene.layer_index("board"), 3.5);
  const SweepRenderer board(board_scene);
  EXPECT_FLOAT_EQ(board.ground_truth_depth().at<float>(240, 320), 3.5f);
  const SweepRenderer obstacle(Scene::load(dir + "approaching_obstacle.yaml"));
  EXPECT_FLOAT_EQ(obstacle.ground_truth_depth(0.0).at<float>(300, 320), 12.0f);
  EXPECT_FLOAT_EQ(obstacle.ground_truth_depth(0.7).at<float>(300, 320), 5.0f);
  EXPECT_EQ(obstacle.render(5.0, 1, 0.7).size(), cv::Size(640, 480));
}

TEST(SweepRenderer, RejectsNonPositivePlane) {
  const SweepRenderer r(parse(kWall));
  EXPECT_THROW(r.render(0.0, 1), std::invalid_argument);
}

TEST(SweepRenderer, ConcurrentRendersEqualSequentialOnes) {
  // The fake camera may render from several threads: frames must not depend on which thread drew them.
  const std::string dir = std::string(FOCUSDEPTH_SOURCE_DIR) + "/deploy/scenes/";
  const SweepRenderer r(Scene::load(dir + "approaching_obstacle.yaml"));
  const std::vector<double> planes{0.7, 2.0, 5.0, 9.0};
  std::vector<cv::Mat> sequential;
  for (std::size_t k = 0; k < planes.size(); ++k) sequential.push_back(r.render(planes[k], k, 0.1 * k));
  std::vector<cv::Mat> parallel(planes.size());
  std::vector<std::thread> threads;
  for (std::size_t k = 0; k < planes.size(); ++k)
    threads.emplace_back([&, k] { parallel[k] = r.render(planes[k], k, 0.1 * k); });
  for (auto& t : threads) t.join();
  for (std::size_t k = 0; k < planes.size(); ++k) EXPECT_EQ(cv::norm(sequential[k], parallel[k], cv::NORM_INF), 0.0) << k;
}

TEST(SweepRenderer, RendersAtALensPowerIncludingBeyondInfinity) {
  const SweepRenderer r(parse(kWall));
  const cv::Rect centre(200, 140, 240, 200);
  const double beta = r.optics().beta_dpt();
  // Power for the wall's 2 m is sharp; going past infinity (power below β) blurs it further than infinity does.
  const double at_wall = sharpness(r.render_irradiance_at_power(r.optics().focal_power_dpt(2.0)), centre);
  const double at_infinity = sharpness(r.render_irradiance_at_power(beta), centre);
  const double beyond = sharpness(r.render_irradiance_at_power(beta - 0.3), centre);
  EXPECT_GT(at_wall, 3.0 * at_infinity);
  EXPECT_GT(at_infinity, 1.5 * beyond);
  EXPECT_EQ(r.render_at_power(beta - 0.3, 4).size(), r.image_size());
  EXPECT_THROW(r.render_at_power(std::numeric_limits<double>::quiet_NaN(), 1), std::invalid_argument);
}

TEST(SweepRenderer, DepthMapSliceSeamsLeaveNoDarkLines) {
  // A uniform grey surface on a depth ramp from 0.5 m to 10 m: many slices, and whatever the focus, the irradiance
  // must stay the surface's grey (a seam between separately blurred slices would show as a dark line).
  const auto dir = std::filesystem::temp_directory_path() /
                   ("fd_sim_ramp_" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()));
  std::filesystem::create_directories(dir);
  const cv::Mat aif(96, 128, CV_8UC1, cv::Scalar(128));
  cv::Mat depth(96, 128, CV_32FC1);
  for (int y = 0; y < depth.rows; ++y) depth.row(y).setTo(1.0 / (0.1 + 1.9 * y / (depth.rows - 1.0)));
  ASSERT_TRUE(cv::imwrite((dir / "aif.png").string(), aif));
  write_float_tiff((dir / "depth.tiff").string(), depth);
  std::ofstream(dir / "s.yaml") << "all_in_focus: aif.png\ndepth: depth.tiff\n";
  const SweepRenderer r(Scene::load((dir / "s.yaml").string()));
  std::filesystem::remove_all(dir);
  for (double plane : {0.6, 2.0, 9.0}) {
    double lo = 0, hi = 0;
    cv::minMaxLoc(r.render_irradiance(plane), &lo, &hi);
    EXPECT_NEAR(lo, 128.0 / 255.0, 0.01) << plane;
    EXPECT_NEAR(hi, 128.0 / 255.0, 0.01) << plane;
  }
}
