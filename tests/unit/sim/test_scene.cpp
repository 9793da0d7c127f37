#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <opencv2/imgcodecs.hpp>

#include "../error_of.hpp"
#include "io/float_tiff.hpp"
#include "sim/scene.hpp"

using namespace focusdepth;

namespace {

using test::error_of;

Scene parse(const std::string& text, const std::string& base_dir = "") {
  auto root = YamlSection::from_string(text, "scene.yaml");
  return Scene::from_yaml(root, base_dir);
}

// A folder of its own under the system temp dir, removed at the end of the test.
struct TempDir {
  std::filesystem::path path;
  TempDir() {
    path = std::filesystem::temp_directory_path() /
           ("fd_scene_" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    std::filesystem::create_directories(path);
  }
  ~TempDir() { std::filesystem::remove_all(path); }
  std::string file(const std::string& name) const { return (path / name).string(); }
};

const std::string kLayer = "layers:\n  - {distance_m: 2, size_m: [1, 1], texture: {flat: {value: 0.5}}}\n";

}  // namespace

TEST(Scene, ReadsLayersAndDefaults) {
  const Scene s = parse(
      "image: {width: 320, height: 240}\ncamera: {hfov_deg: 30}\nseed: 9\n"
      "noise: {read_noise_e: 2}\noptics: {aperture_radius_mm: 2}\n"
      "layers:\n"
      "  - name: wall\n    distance_m: 10\n    size_m: [8, 6]\n    texture: {noise: {scale_px: 3, seed: 4}}\n"
      "  - name: box\n    distance_m: 3\n    size_m: [0.5, 0.4]\n    center_m: [0.2, -0.1]\n"
      "    texture: {checkerboard: {squares: 6}}\n    approach_speed_mps: 2\n    min_distance_m: 1\n");
  EXPECT_EQ(s.image_size, cv::Size(320, 240));
  EXPECT_DOUBLE_EQ(s.hfov_deg, 30);
  EXPECT_EQ(s.seed, 9u);
  EXPECT_DOUBLE_EQ(s.noise.read_noise_e, 2);
  ASSERT_TRUE(s.optics.has_value());
  EXPECT_DOUBLE_EQ(s.optics->aperture_radius_mm, 2);
  ASSERT_EQ(s.layers.size(), 2u);
  EXPECT_EQ(s.layers[0].texture.kind, LayerTexture::Kind::noise);
  EXPECT_DOUBLE_EQ(s.layers[0].texture.scale_px, 3);
  EXPECT_EQ(s.layers[0].texture.seed, 4u);
  EXPECT_EQ(s.layer_index("box"), 1u);
  const SceneLayer& box = s.layers[1];
  EXPECT_EQ(box.texture.kind, LayerTexture::Kind::checkerboard);
  EXPECT_EQ(box.texture.squares, 6);
  EXPECT_DOUBLE_EQ(box.center_m.x, 0.2);
  EXPECT_DOUBLE_EQ(box.center_m.y, -0.1);
  EXPECT_DOUBLE_EQ(box.size_m.width, 0.5);
  // distance(t) = 3 − 2t, clamped at 1 m.
  EXPECT_DOUBLE_EQ(box.distance_at(0.0), 3.0);
  EXPECT_DOUBLE_EQ(box.distance_at(0.5), 2.0);
  EXPECT_DOUBLE_EQ(box.distance_at(5.0), 1.0);
  EXPECT_DOUBLE_EQ(box.nearest_distance_m(), 1.0);
  EXPECT_DOUBLE_EQ(s.layers[0].distance_at(100.0), 10.0);
  EXPECT_NEAR(s.focal_length_px(), 160.0 / std::tan(15.0 * 3.14159265358979 / 180.0), 1e-6);
}

TEST(Scene, HfovDerivedFromOpticsWhenAbsent) {
  const Scene s = parse(kLayer);
  // 640 px × 4.8 µm = 3.072 mm across, at the 54.89 mm effective focal length: 2·atan(1.536/54.889) = 3.206°.
  EXPECT_NEAR(s.hfov_deg, 3.2063, 1e-3);
  EXPECT_FALSE(s.optics.has_value());
}

TEST(Scene, SetLayerDistance) {
  Scene s = parse(kLayer);
  s.set_layer_distance(0, 0.3);
  EXPECT_DOUBLE_EQ(s.layers[0].distance_m, 0.3);
  EXPECT_LE(s.layers[0].min_distance_m, 0.3);
  EXPECT_THROW(s.set_layer_distance(1, 1.0), std::out_of_range);
  EXPECT_THROW(s.set_layer_distance(0, 0.0), std::invalid_argument);
  EXPECT_THROW(s.layer_index("nobody"), std::out_of_range);
}

TEST(Scene, ErrorsNameFileAndKey) {
  auto m = error_of([] { parse("layers:\n  - {distance_m: 2, size_m: [1, 1], texture: {flat: {}}, colour: red}\n"); });
  EXPECT_NE(m.find("scene.yaml:2"), std::string::npos) << m;
  EXPECT_NE(m.find("layers[0].colour: unknown key"), std::string::npos) << m;
  m = error_of([] { parse("layers:\n  - {distance_m: 2, texture: {flat: {}}}\n"); });
  EXPECT_NE(m.find("layers[0].size_m: required key is missing"), std::string::npos) << m;
  m = error_of([] { parse("layers:\n  - {distance_m: 2, size_m: [1, 1, 1], texture: {flat: {}}}\n"); });
  EXPECT_NE(m.find("layers[0].size_m: expected a list of two numbers"), std::string::npos) << m;
  m = error_of([] { parse("layers:\n  - {distance_m: 2, size_m: [1, -1], texture: {flat: {}}}\n"); });
  EXPECT_NE(m.find("layers[0].size_m.1"), std::string::npos) << m;
  m = error_of([] { parse("layers:\n  - {distance_m: two, size_m: [1, 1], texture: {flat: {}}}\n"); });
  EXPECT_NE(m.find("layers[0].distance_m: expected a number"), std::string::npos) << m;
  m = error_of([] { parse("layers:\n  - {distance_m: 2, size_m: [1, 1], texture: {flat: {}, checkerboard: {}}}\n"); });
  EXPECT_NE(m.find("layers[0].texture: needs exactly one of"), std::string::npos) << m;
  m = error_of([] { parse("layers:\n  - {distance_m: 2, size_m: [1, 1], texture: {checkerboard: {squares: 0}}}\n"); });
  EXPECT_NE(m.find("layers[0].texture.checkerboard.squares"), std::string::npos) << m;
  m = error_of([] { parse("layers:\n  - {distance_m: 2, size_m: [1, 1], min_distance_m: 3, texture: {flat: {}}}\n"); });
  EXPECT_NE(m.find("layers[0].min_distance_m: must not exceed distance_m"), std::string::npos) << m;
  m = error_of([] { parse("layers: []\n"); });
  EXPECT_NE(m.find("layers: needs at least one layer"), std::string::npos) << m;
  m = error_of([] { parse("image: {width: 640}\n"); });
  EXPECT_NE(m.find("needs either `layers` or `all_in_focus`"), std::string::npos) << m;
  m = error_of([] { parse(kLayer + "all_in_focus: a.png\ndepth: d.tiff\n"); });
  EXPECT_NE(m.find("not both"), std::string::npos) << m;
  m = error_of([] { parse(kLayer + "camera: {hfov: 20}\n"); });
  EXPECT_NE(m.find("camera.hfov: unknown key"), std::string::npos) << m;
  m = error_of([] { parse(kLayer + "noise: {read_noise_e: -1}\n"); });
  EXPECT_NE(m.find("noise.read_noise_e"), std::string::npos) << m;
  m = error_of([] { parse(kLayer + "optics: {sensor_distance_mm: 10}\n"); });
  EXPECT_NE(m.find("optics.sensor_distance_mm"), std::string::npos) << m;
  m = error_of([] { parse(kLayer + "slices: 5\n"); });
  EXPECT_NE(m.find("slices: unknown key"), std::string::npos) << m;
}

TEST(Scene, MissingTextureFileNamesFileAndKey) {
  const std::string m = error_of([] {
    parse("layers:\n  - {distance_m: 2, size_m: [1, 1], texture: {file: no_such_texture.png}}\n", "/nonexistent_dir");
  });
  EXPECT_NE(m.find("layers[0].texture.file"), std::string::npos) << m;
  EXPECT_NE(m.find("/nonexistent_dir/no_such_texture.png"), std::string::npos) << m;
}

TEST(Scene, TextureFileRelativeToTheSceneFile) {
  TempDir dir;
  cv::Mat texture(20, 30, CV_8UC3, cv::Scalar(10, 200, 30));
  ASSERT_TRUE(cv::imwrite(dir.file("t.png"), texture));
  std::ofstream(dir.file("s.yaml")) << "layers:\n  - {distance_m: 2, size_m: [1, 1], texture: {file: t.png}}\n";
  const Scene s = Scene::load(dir.file("s.yaml"));
  EXPECT_EQ(s.path, dir.file("s.yaml"));
  const cv::Mat& image = s.layers[0].texture.image;
  ASSERT_EQ(image.size(), cv::Size(30, 20));
  ASSERT_EQ(image.type(), CV_32FC1);
  // BT.601 luminance of BGR (10, 200, 30): 0.114·10 + 0.587·200 + 0.299·30 = 128.51 → /255.
  EXPECT_NEAR(image.at<float>(5, 5), 128.51 / 255.0, 1.0 / 255.0);
}

TEST(Scene, DepthMapScene) {
  TempDir dir;
  cv::Mat aif(40, 50, CV_8UC1, cv::Scalar(100));
  cv::Mat depth(40, 50, CV_32FC1, cv::Scalar(2.0f));
  depth.at<float>(0, 0) = std::numeric_limits<float>::quiet_NaN();
  depth.at<float>(0, 1) = -1.0f;
  ASSERT_TRUE(cv::imwrite(dir.file("aif.png"), aif));
  write_float_tiff(dir.file("depth.tiff"), depth);
  std::ofstream(dir.file("s.yaml")) << "all_in_focus: aif.png\ndepth: depth.tiff\nslices: 8\n";
  const Scene s = Scene::load(dir.file("s.yaml"));
  ASSERT_TRUE(s.depth_map.has_value());
  EXPECT_EQ(s.image_size, cv::Size(50, 40));
  EXPECT_EQ(s.depth_map->slices, 8);
  EXPECT_TRUE(std::isnan(s.depth_map->depth.at<float>(0, 0)));
  EXPECT_TRUE(std::isnan(s.depth_map->depth.at<float>(0, 1)));  // <= 0: no surface
  EXPECT_FLOAT_EQ(s.depth_map->depth.at<float>(5, 5), 2.0f);

  std::ofstream(dir.file("bad_size.yaml")) << "all_in_focus: aif.png\ndepth: depth.tiff\nimage: {width: 640}\n";
  auto m = error_of([&] { Scene::load(dir.file("bad_size.yaml")); });
  EXPECT_NE(m.find("image: size"), std::string::npos) << m;
  std::ofstream(dir.file("camera.yaml")) << "all_in_focus: aif.png\ndepth: depth.tiff\ncamera: {hfov_deg: 20}\n";
  m = error_of([&] { Scene::load(dir.file("camera.yaml")); });
  EXPECT_NE(m.find("camera: is only used with `layers`"), std::string::npos) << m;
  std::ofstream(dir.file("no_depth.yaml")) << "all_in_focus: aif.png\n";
  m = error_of([&] { Scene::load(dir.file("no_depth.yaml")); });
  EXPECT_NE(m.find("depth: required key is missing"), std::string::npos) << m;
  cv::Mat small_depth(10, 10, CV_32FC1, cv::Scalar(1.0f));
  write_float_tiff(dir.file("small.tiff"), small_depth);
  std::ofstream(dir.file("mismatch.yaml")) << "all_in_focus: aif.png\ndepth: small.tiff\n";
  m = error_of([&] { Scene::load(dir.file("mismatch.yaml")); });
  EXPECT_NE(m.find("depth: size"), std::string::npos) << m;
  cv::Mat empty_depth(40, 50, CV_32FC1, cv::Scalar(0.0f));
  write_float_tiff(dir.file("empty.tiff"), empty_depth);
  std::ofstream(dir.file("empty.yaml")) << "all_in_focus: aif.png\ndepth: empty.tiff\n";
  m = error_of([&] { Scene::load(dir.file("empty.yaml")); });
  EXPECT_NE(m.find("depth: has no pixel with a surface"), std::string::npos) << m;
}

TEST(Scene, ShippedScenesLoad) {
  const std::string dir = std::string(FOCUSDEPTH_SOURCE_DIR) + "/deploy/scenes/";
  const Scene three = Scene::load(dir + "three_objects.yaml");
  ASSERT_EQ(three.layers.size(), 4u);
  EXPECT_DOUBLE_EQ(three.layers[three.layer_index("object_1m")].distance_m, 1.0);
  EXPECT_DOUBLE_EQ(three.layers[three.layer_index("object_2m")].distance_m, 2.0);
  EXPECT_DOUBLE_EQ(three.layers[three.layer_index("object_4m")].distance_m, 4.0);
  const Scene board = Scene::load(dir + "checkerboard.yaml");
  EXPECT_EQ(board.layer_index("board"), 1u);
  EXPECT_DOUBLE_EQ(board.layers[1].size_m.width, 0.30);
  const Scene obstacle = Scene::load(dir + "approaching_obstacle.yaml");
  const SceneLayer& o = obstacle.layers[obstacle.layer_index("obstacle")];
  EXPECT_DOUBLE_EQ(o.distance_m, 12.0);
  EXPECT_DOUBLE_EQ(o.approach_speed_mps, 10.0);
  for (const Scene* s : {&three, &board, &obstacle}) {
    EXPECT_EQ(s->image_size, cv::Size(640, 480));
    EXPECT_DOUBLE_EQ(s->hfov_deg, 23.7);
  }
}

TEST(Scene, MalformedDocumentsAreConfigErrorsNotCrashes) {
  const char* documents[] = {
      "layers: 5\n",
      "layers: [5]\n",
      "layers: [{distance_m: [1, 2], size_m: [1, 1], texture: {flat: {}}}]\n",
      "layers: [{distance_m: 1, size_m: 1, texture: {flat: {}}}]\n",
      "layers: [{distance_m: 1, size_m: [1, 1], texture: file.png}]\n",
      "layers: [{distance_m: 1, size_m: [1, 1], texture: {noise: 3}}]\n",
      "layers: [{distance_m: 1, size_m: [1, 1], texture: {flat: {value: 2}}}]\n",
      "layers: [{distance_m: 1, size_m: [1, 1], texture: {flat: {}}, approach_speed_mps: fast}]\n",
      "image: 5\nlayers: [{distance_m: 1, size_m: [1, 1], texture: {flat: {}}}]\n",
      "image: {width: 2}\nlayers: [{distance_m: 1, size_m: [1, 1], texture: {flat: {}}}]\n",
      "seed: -3\nlayers: [{distance_m: 1, size_m: [1, 1], texture: {flat: {}}}]\n",
      "all_in_focus: [a, b]\ndepth: d.tiff\n",
      "[1, 2, 3]\n",
      "layers: [{distance_m: 1\n",
  };
  for (const char* doc : documents) {
    EXPECT_THROW(parse(doc), ConfigError) << doc;
    EXPECT_NE(error_of([&] { parse(doc); }).find("scene.yaml"), std::string::npos) << doc;
  }
}
