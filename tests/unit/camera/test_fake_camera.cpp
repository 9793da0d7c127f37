// fake_camera's picture source (SceneCamera) and options: no network, no Aravis.
#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>
#include <thread>

#include "config/config_error.hpp"
#include "fake_camera/fake_camera_options.hpp"
#include "fake_camera/scene_camera.hpp"

namespace focusdepth {
namespace {

Scene checker_scene(double approach_mps = 0.0) {
  YamlSection root = YamlSection::from_string(
      "image: {width: 160, height: 120}\n"
      "camera: {hfov_deg: 23.7}\n"
      "noise: {full_well_e: 1000000, read_noise_e: 0}\n"  // (nearly) noise-free: sharpness is the texture's
      "seed: 3\n"
      "layers:\n"
      "  - {distance_m: 2.0, size_m: [3.0, 2.0], texture: {checkerboard: {squares: 40}}, approach_speed_mps: " +
          std::to_string(approach_mps) + "}\n",
      "scene.yaml");
  return Scene::from_yaml(root, ".");
}

double sharpness(const cv::Mat& m) {
  cv::Mat lap;
  cv::Mat f;
  m.convertTo(f, CV_32F);
  cv::Laplacian(f, lap, CV_32F);
  cv::Scalar mean, stddev;
  cv::meanStdDev(lap, mean, stddev);
  return stddev[0] * stddev[0];
}

TEST(SceneCamera, FocalPowerSelectsThePlaneOfEq311Inverted) {
  SceneCamera cam(SweepRenderer(checker_scene()), SceneClock::since_start, 7);
  const TwoLensOptics& optics = cam.renderer().optics();
  EXPECT_NEAR(cam.plane_for_power_m(optics.focal_power_dpt(2.0)), 2.0, 1e-9);
  // At or below β (focus at or beyond infinity), and for nonsense, the far plane: the renderer needs a finite one.
  EXPECT_EQ(cam.plane_for_power_m(optics.beta_dpt()), SceneCamera::kFarPlane_m);
  EXPECT_EQ(cam.plane_for_power_m(optics.beta_dpt() - 1.0), SceneCamera::kFarPlane_m);
  EXPECT_EQ(cam.plane_for_power_m(std::nan("")), SceneCamera::kFarPlane_m);
  // Until a lens reports, the lens rests at β.
  EXPECT_DOUBLE_EQ(cam.focal_power(), optics.beta_dpt());
}

TEST(SceneCamera, TheFrameIsSharpestWhenTheLensFocusesOnTheLayer) {
  SceneCamera cam(SweepRenderer(checker_scene()), SceneClock::since_start, 7);
  const TwoLensOptics& optics = cam.renderer().optics();
  const auto now = std::chrono::steady_clock::now();
  cam.set_focal_power(optics.focal_power_dpt(2.0));
  const double at_layer = sharpness(cam.next_frame(now));
  cam.set_focal_power(optics.focal_power_dpt(0.6));
  const double too_near = sharpness(cam.next_frame(now));
  cam.set_focal_power(optics.beta_dpt());
  const double at_infinity = sharpness(cam.next_frame(now));
  EXPECT_GT(at_layer, 2 * too_near);
  EXPECT_GT(at_layer, 2 * at_infinity);
  EXPECT_EQ(cam.frames(), 3u);
  // The same lens and seed give the same frame (the fixed seed): what the camera serves is reproducible.
  cam.set_focal_power(optics.focal_power_dpt(2.0));
  const cv::Mat a = cam.next_frame(now), b = cam.next_frame(now);
  EXPECT_EQ(cv::norm(a, b, cv::NORM_INF), 0.0);
}

TEST(SceneCamera, AFrameExposedWhileTheLensMovesWaitsForItsLensState) {
  SceneCamera cam(SweepRenderer(checker_scene()), SceneClock::since_start, 7);
  const TwoLensOptics& optics = cam.renderer().optics();
  cam.set_lens_wait(std::chrono::milliseconds(5000));
  cam.lens_commanded(4, 2);
  const double target = optics.focal_power_dpt(2.0);
  std::thread lens([&] {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    cam.lens_state(4, 1, optics.focal_power_dpt(0.6));  // an older plane's answer: still moving
    cam.lens_state(4, 2, target);
  });
  const cv::Mat frame = cam.next_frame(std::chrono::steady_clock::now());
  lens.join();
  EXPECT_DOUBLE_EQ(cam.focal_power(), target);
  EXPECT_EQ(cam.frames_while_moving(), 0u);
  cam.set_focal_power(target);
  EXPECT_EQ(cv::norm(frame, cam.next_frame(std::chrono::steady_clock::now()), cv::NORM_INF), 0.0);

  // No answer within the wait: the frame goes out (counted) with the lens where it was.
  cam.set_lens_wait(std::chrono::milliseconds(1));
  cam.lens_commanded(4, 3);
  cam.next_frame(std::chrono::steady_clock::now());
  EXPECT_EQ(cam.frames_while_moving(), 1u);
  // A failed command (no applied power) ends the wait and leaves the power.
  cam.lens_state(4, 3, std::nullopt);
  cam.next_frame(std::chrono::steady_clock::now());
  EXPECT_EQ(cam.frames_while_moving(), 1u);
  EXPECT_DOUBLE_EQ(cam.focal_power(), target);
}

// Continuous sweep: with the lens's triangle known, a frame is rendered at the waveform's mean power over its own
// exposure (the same frame as with that power set by hand), never waiting for a LensState; clearing the waveform
// goes back to the stepped lens.
TEST(SceneCamera, AWaveformSetsEachFramesPowerFromItsExposureTime) {
  SceneCamera cam(SweepRenderer(checker_scene()), SceneClock::since_start, 7);
  const TwoLensOptics& optics = cam.renderer().optics();
  const double low = optics.focal_power_dpt(6.0), high = optics.focal_power_dpt(0.6);
  const TriangleSweep wave(low, high, 0.2, 5000.0);
  cam.set_lens_wait(std::chrono::milliseconds(5000));
  cam.lens_commanded(0, 0);  // the triangle's command: no frame waits for it once the waveform is known
  cam.set_waveform(wave);
  const auto now = std::chrono::steady_clock::now();
  for (double t : {5000.01, 5000.05, 5000.13}) {
    const cv::Mat frame = cam.next_frame(now, t, 0.002);
    SceneCamera by_hand(SweepRenderer(checker_scene()), SceneClock::since_start, 7);
    by_hand.set_focal_power(wave.frame_power(t, 0.002, 0.0));
    EXPECT_EQ(cv::norm(frame, by_hand.next_frame(now), cv::NORM_INF), 0.0) << "t " << t;
  }
  EXPECT_EQ(cam.frames_while_moving(), 0u);
  // Focused on the 2 m layer exactly when the waveform passes its power: sharper than a quarter period later.
  const double t_at_layer = 5000.0 + 0.1 * (optics.focal_power_dpt(2.0) - low) / (high - low);
  EXPECT_GT(sharpness(cam.next_frame(now, t_at_layer, 0.0)), 2 * sharpness(cam.next_frame(now, t_at_layer + 0.05, 0.0)));
  cam.set_waveform(std::nullopt);
  cam.set_focal_power(optics.focal_power_dpt(2.0));
  EXPECT_DOUBLE_EQ(cam.focal_power(), optics.focal_power_dpt(2.0));
}

TEST(SceneCamera, SceneClockStartsAtTheFirstFrameAndSpeedIsTheFastestApproach) {
  SceneCamera cam(SweepRenderer(checker_scene(10.0)), SceneClock::since_first_frame);
  const auto t0 = std::chrono::steady_clock::now();
  EXPECT_DOUBLE_EQ(cam.scene_time_s(t0 + std::chrono::seconds(5)), 0.0);
  EXPECT_NEAR(cam.scene_time_s(t0 + std::chrono::milliseconds(5250)), 0.25, 1e-9);
  EXPECT_DOUBLE_EQ(cam.approach_speed_mps(), 10.0);
  EXPECT_DOUBLE_EQ(SceneCamera(SweepRenderer(checker_scene()), SceneClock::since_start).approach_speed_mps(), 0.0);
}

TEST(SceneCamera, WriteBufferScalesToTheBitDepthAndResizes) {
  cv::Mat frame(2, 2, CV_8UC1);
  frame.at<std::uint8_t>(0, 0) = 0;
  frame.at<std::uint8_t>(0, 1) = 255;
  frame.at<std::uint8_t>(1, 0) = 51;
  frame.at<std::uint8_t>(1, 1) = 102;
  std::vector<std::uint8_t> b8(4);
  SceneCamera::write_buffer(frame, 2, 2, 8, b8.data());
  EXPECT_EQ(b8, (std::vector<std::uint8_t>{0, 255, 51, 102}));
  std::vector<std::uint16_t> b12(4);
  SceneCamera::write_buffer(frame, 2, 2, 12, reinterpret_cast<std::uint8_t*>(b12.data()));
  EXPECT_EQ(b12, (std::vector<std::uint16_t>{0, 4095, 819, 1638}));
  std::vector<std::uint16_t> b16(4);
  SceneCamera::write_buffer(frame, 2, 2, 16, reinterpret_cast<std::uint8_t*>(b16.data()));
  EXPECT_EQ(b16[1], 65535);
  std::vector<std::uint8_t> big(16);
  SceneCamera::write_buffer(cv::Mat(2, 2, CV_8UC1, cv::Scalar(77)), 4, 4, 8, big.data());
  EXPECT_EQ(big, std::vector<std::uint8_t>(16, 77));
  EXPECT_THROW(SceneCamera::write_buffer(frame, 2, 2, 24, b8.data()), std::invalid_argument);
}

std::string options_error(const std::vector<std::string>& args) {
  try {
    FakeCameraOptions::parse(args);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(FakeCameraOptions, CommandLine) {
  const FakeCameraOptions o = FakeCameraOptions::parse(
      {"--scene", "s.yaml", "--no-dds", "--focus-m", "2.5", "--fixed-seed", "9", "--clock", "start", "--serial", "X1"});
  EXPECT_EQ(o.scene_file, "s.yaml");
  EXPECT_FALSE(o.dds);
  EXPECT_EQ(o.focus_m, 2.5);
  EXPECT_EQ(o.fixed_seed, 9u);
  EXPECT_EQ(o.clock, SceneClock::since_start);
  EXPECT_EQ(o.serial, "X1");
  EXPECT_NE(options_error({"--no-dds", "--focus-m", "2"}).find("no scene"), std::string::npos);
  EXPECT_NE(options_error({"--scene", "s.yaml", "--no-dds"}).find("--no-dds needs"), std::string::npos);
  EXPECT_NE(options_error({"--scene", "s.yaml"}).find("DDS needs --config"), std::string::npos);
  EXPECT_NE(options_error({"--scene", "s.yaml", "--no-dds", "--focus-m", "x"}).find("--focus-m: expected a number"),
            std::string::npos);
  EXPECT_NE(options_error({"--scene", "s.yaml", "--no-dds", "--focus-m", "2", "--focal-power", "18"})
                .find("not both"),
            std::string::npos);
  EXPECT_NE(options_error({"--scene", "s.yaml", "--bogus"}).find("unknown option '--bogus'"), std::string::npos);
  EXPECT_NE(options_error({"--scene", "s.yaml", "--no-dds", "--focus-m", "2", "--clock", "noon"}).find("--clock"),
            std::string::npos);
}

}  // namespace
}  // namespace focusdepth
