#pragma once
// A scene for the focal-sweep simulator, read from YAML. Two kinds:
//
// 1. Textured planes ("layers"), fronto-parallel, projected through a pinhole of the camera's field of view:
//      image:  {width: 640, height: 480}                  # default 640×480
//      camera: {hfov_deg: 23.7}                           # optional; absent → derived from the optics: the pinhole
//                                                         #   at the in-focus effective focal length D1/(D2·β−1)
//      optics: {focal_length_mm: 25.2, ...}               # optional OpticsParams block (defaults otherwise)
//      noise:  {full_well_e: 10000, read_noise_e: 6, exposure: 0.8, gain: 1.0}   # optional, SensorNoiseParams
//      seed: 7                                            # optional, mixed into every frame's noise seed
//      psf: pillbox                                       # optional defocus PSF shape (defocus_psf.hpp): gaussian
//                                                         #   (default), pillbox, pillbox_gaussian or measured …
//      psf_table: lens_psf.yaml                           # … whose profile table this is (measured only)
//      breathing: on                                      # optional, default off: focus breathing, the image scale
//                                                         #   following the active lens's power (layers only)
//      layers:
//        - name: logo_1m                                  # optional, for messages and set_layer_distance by name
//          distance_m: 1.0                                # from the active lens, at scene time 0
//          size_m: [0.30, 0.20]                           # width, height
//          center_m: [-0.10, 0.05]                        # optional, x right / y up of the optical axis; default [0,0]
//          texture: {file: logo.png}                      # exactly one of:
//                   # {file: PATH}  image file, relative to the scene file (or absolute), stretched over the layer
//                   # {checkerboard: {squares: 8}}        squares across the width, square cells
//                   # {noise: {scale_px: 2, seed: 3}}     value noise, cells scale_px image pixels wide at distance_m
//                   # {flat: {value: 0.5}}                one grey level
//          approach_speed_mps: 10                         # optional: distance(t) = distance_m − speed·t, …
//          min_distance_m: 0.5                            # … clamped here (default 0.5 m)
//    Layers may overlap; the nearer one hides the farther (equal distances: the later in the file is in front).
//
// 2. An all-in-focus image with its depth map, rendered by slicing the depth (in diopters) into layers:
//      all_in_focus: aif.png                              # 8/16-bit grey or colour (luminance is used)
//      depth: depth.tiff                                  # float TIFF, metres; NaN, ±inf or <= 0 = no surface
//      slices: 64                                         # optional, number of depth slices; absent → enough
//                                                         #   that each is half a 1 px depth of field thick
//      image: {...}, optics, noise, seed, psf             # as above; image must match the files if given
//    (`camera` and `layers` are rejected here: the image already fixes the projection.)
//
// Unknown keys, wrong types, out-of-range values and unreadable files are ConfigErrors naming the file and key.
#include <opencv2/core.hpp>

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "optics/optics_params.hpp"
#include "sim/defocus_psf.hpp"
#include "sim/sensor_noise.hpp"

namespace focusdepth {

struct LayerTexture {
  enum class Kind { file, checkerboard, noise, flat };
  Kind kind = Kind::flat;
  std::string file;        // file: the resolved path
  cv::Mat image;           // file: the loaded luminance, CV_32F in [0, 1]
  int squares = 8;         // checkerboard
  double scale_px = 2.0;   // noise: cell width in image pixels at the layer's distance_m
  std::uint64_t seed = 0;  // noise
  double value = 0.5;      // flat
};

struct SceneLayer {
  std::string name;
  double distance_m = 1.0;
  cv::Size2d size_m{1.0, 1.0};
  cv::Point2d center_m{0.0, 0.0};
  LayerTexture texture;
  double approach_speed_mps = 0.0;
  double min_distance_m = 0.5;

  // distance_m − speed·t, never nearer than min_distance_m (a receding layer, speed < 0, has no far limit).
  double distance_at(double time_s) const;
  // The nearest this layer comes at any time t >= 0: where its texture needs the most texels.
  double nearest_distance_m() const;
};

struct DepthMapSurface {
  std::string all_in_focus_file, depth_file;
  cv::Mat all_in_focus;  // CV_32F in [0, 1]
  cv::Mat depth;         // CV_32F metres, NaN where there is no surface
  int slices = 0;        // 0: chosen by the renderer from the optics' depth of field
};

struct Scene {
  std::string path;                // the scene file ("" when built in code)
  cv::Size image_size{640, 480};
  double hfov_deg = 23.7;          // horizontal field of view of the pinhole projection (layers)
  std::optional<OpticsParams> optics;
  SensorNoiseParams noise;
  std::uint64_t seed = 0;
  DefocusPsf psf;                  // the defocus PSF's shape (gaussian unless the scene says)
  // Focus breathing: each frame's image scale follows the active lens's power (two_lens_optics.hpp,
  // magnification(o, plane)) about the optical centre, instead of the in-focus scale of every surface. Off by
  // default, so existing scenes and the tables measured on them render as before.
  bool breathing = false;
  std::vector<SceneLayer> layers;  // kind 1
  std::optional<DepthMapSurface> depth_map;  // kind 2

  // Throws ConfigError (file and key) on any bad content, InputError if the file cannot be read.
  static Scene load(const std::string& yaml_path);
  // The same from an already-open document; relative texture paths are taken from `base_dir`.
  static Scene from_yaml(YamlSection& root, const std::string& base_dir);

  // Pixels per metre at 1 m for the layers' pinhole: (width/2) / tan(hfov/2).
  double focal_length_px() const;

  // Moves layer `index` (0-based, file order) to distance_m at scene time 0, e.g. for an evaluation at many
  // distances. std::out_of_range / std::invalid_argument on a bad index or a distance <= 0.
  void set_layer_distance(std::size_t index, double distance_m);
  // The index of the layer called `name`; std::out_of_range if there is none.
  std::size_t layer_index(const std::string& name) const;
};

}  // namespace focusdepth
