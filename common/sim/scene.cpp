#include "sim/scene.hpp"

#include <cmath>
#include <filesystem>
#include <limits>
#include <opencv2/imgproc.hpp>
#include <stdexcept>

#include "io/float_tiff.hpp"
#include "io/frame_io.hpp"
#include "optics/two_lens_optics.hpp"

namespace focusdepth {
namespace {

constexpr double kPi = 3.14159265358979323846;

std::string resolve(const std::string& base_dir, const std::string& file) {
  const std::filesystem::path p(file);
  if (p.is_absolute() || base_dir.empty()) return p.string();
  return (std::filesystem::path(base_dir) / p).string();
}

// An 8/16-bit image file as CV_32F luminance in [0, 1]; a ConfigError naming `key` if it cannot be read.
cv::Mat load_luminance(YamlSection& section, const std::string& key, const std::string& path) {
  cv::Mat raw;
  try {
    raw = load_frame_gray(path);
  } catch (const InputError& e) {
    section.fail(key, e.what());
  }
  cv::Mat out;
  raw.convertTo(out, CV_32F, raw.depth() == CV_16U ? 1.0 / 65535.0 : 1.0 / 255.0);
  return out;
}

// A two-element list such as size_m: [w, h].
cv::Point2d pair_of(YamlSection& section, const std::string& key, Range<double> range, bool required,
                    cv::Point2d fallback) {
  if (!section.has(key)) {
    if (required) section.fail(key, "required key is missing");
    return fallback;
  }
  const auto v = section.list<double>(key, range);
  if (v.size() != 2) section.fail(key, "expected a list of two numbers, got " + std::to_string(v.size()));
  return {v[0], v[1]};
}

LayerTexture parse_texture(YamlSection& layer, const std::string& base_dir, std::uint64_t default_seed) {
  YamlSection t = layer.section("texture", true);
  int kinds = 0;
  for (const char* k : {"file", "checkerboard", "noise", "flat"}) kinds += t.has(k) ? 1 : 0;
  if (kinds != 1) layer.fail("texture", "needs exactly one of: file, checkerboard, noise, flat");

  LayerTexture tex;
  if (t.has("file")) {
    tex.kind = LayerTexture::Kind::file;
    tex.file = resolve(base_dir, t.require<std::string>("file"));
    tex.image = load_luminance(t, "file", tex.file);
  } else if (t.has("checkerboard")) {
    tex.kind = LayerTexture::Kind::checkerboard;
    YamlSection c = t.section("checkerboard");
    tex.squares = c.get<int>("squares", tex.squares, {1, 1000});
    c.finish();
  } else if (t.has("noise")) {
    tex.kind = LayerTexture::Kind::noise;
    YamlSection n = t.section("noise");
    tex.scale_px = n.get<double>("scale_px", tex.scale_px, {0.25, 1000.0});
    tex.seed = static_cast<std::uint64_t>(
        n.get<std::int64_t>("seed", static_cast<std::int64_t>(default_seed), {0, std::numeric_limits<std::int64_t>::max()}));
    n.finish();
  } else {
    tex.kind = LayerTexture::Kind::flat;
    YamlSection f = t.section("flat");
    tex.value = f.get<double>("value", tex.value, {0.0, 1.0});
    f.finish();
  }
  t.finish();
  return tex;
}

SceneLayer parse_layer(YamlSection& s, const std::string& base_dir, std::uint64_t default_seed) {
  SceneLayer l;
  l.name = s.get<std::string>("name", "");
  l.distance_m = s.require<double>("distance_m", {0.05, 1e4});
  const cv::Point2d size = pair_of(s, "size_m", {1e-3, 1e4}, true, {});
  l.size_m = cv::Size2d(size.x, size.y);
  l.center_m = pair_of(s, "center_m", {-1e4, 1e4}, false, {0.0, 0.0});
  l.texture = parse_texture(s, base_dir, default_seed);
  l.approach_speed_mps = s.get<double>("approach_speed_mps", 0.0, {-1000.0, 1000.0});
  l.min_distance_m = s.get<double>("min_distance_m", 0.5, {0.05, 1e4});
  if (l.min_distance_m > l.distance_m)
    s.fail("min_distance_m", "must not exceed distance_m (" + std::to_string(l.distance_m) + ")");
  s.finish();
  return l;
}

DepthMapSurface parse_depth_map(YamlSection& root, const std::string& base_dir) {
  DepthMapSurface d;
  d.all_in_focus_file = resolve(base_dir, root.require<std::string>("all_in_focus"));
  d.all_in_focus = load_luminance(root, "all_in_focus", d.all_in_focus_file);
  d.depth_file = resolve(base_dir, root.require<std::string>("depth"));
  try {
    d.depth = read_float_tiff(d.depth_file);
  } catch (const InputError& e) {
    root.fail("depth", e.what());
  }
  if (d.depth.size() != d.all_in_focus.size())
    root.fail("depth", "size " + size_text(d.depth.size()) + " differs from all_in_focus " +
                           size_text(d.all_in_focus.size()));
  int valid = 0;
  for (int y = 0; y < d.depth.rows; ++y) {
    float* row = d.depth.ptr<float>(y);
    for (int x = 0; x < d.depth.cols; ++x) {
      if (!std::isfinite(row[x]) || row[x] <= 0.0f) {
        row[x] = std::numeric_limits<float>::quiet_NaN();
        continue;
      }
      if (row[x] < 0.05f || row[x] > 1e4f)
        root.fail("depth", "pixel (" + std::to_string(x) + ", " + std::to_string(y) + ") holds " +
                               std::to_string(row[x]) + " m, outside [0.05, 10000] m");
      ++valid;
    }
  }
  if (valid == 0) root.fail("depth", "has no pixel with a surface (all NaN, infinite or <= 0)");
  d.slices = root.get<int>("slices", d.slices, {1, 1000});  // 0 (absent) = automatic
  return d;
}

// The rendering keys: psf (+ psf_table for a measured one) and breathing.
void parse_rendering(YamlSection& root, const std::string& base_dir, Scene& s) {
  const std::string shape =
      root.choice("psf", {"gaussian", "pillbox", "pillbox_gaussian", "measured"}, "gaussian");
  s.psf.shape = parse_psf_shape(shape);
  if (s.psf.shape == PsfShape::measured) {
    const std::string table = resolve(base_dir, root.require<std::string>("psf_table"));
    s.psf.measured = std::make_shared<const MeasuredPsf>(MeasuredPsf::load(table));
  } else if (root.has("psf_table")) {
    root.fail("psf_table", "is only used with psf: measured");
  }
  // The optics block's `breathing` (what the depth pipeline corrects) and the scene's are one switch.
  s.breathing = root.get<bool>("breathing", s.optics && s.optics->breathing);
  if (s.optics) s.optics->breathing = s.breathing;
  if (s.breathing && s.depth_map) root.fail("breathing", "is only supported for `layers` scenes");
}

}  // namespace

double SceneLayer::distance_at(double time_s) const {
  const double d = distance_m - approach_speed_mps * time_s;
  if (approach_speed_mps > 0.0) return std::max(d, min_distance_m);
  return std::max(d, 1e-3);  // receding or static; the floor only guards a negative time
}

double SceneLayer::nearest_distance_m() const {
  return approach_speed_mps > 0.0 ? std::min(distance_m, min_distance_m) : distance_m;
}

Scene Scene::load(const std::string& yaml_path) {
  YamlSection root = YamlSection::load_file(yaml_path);
  Scene s = from_yaml(root, std::filesystem::path(yaml_path).parent_path().string());
  s.path = yaml_path;
  return s;
}

Scene Scene::from_yaml(YamlSection& root, const std::string& base_dir) {
  Scene s;
  const bool has_layers = root.has("layers");
  const bool has_aif = root.has("all_in_focus") || root.has("depth");
  if (has_layers == has_aif)
    root.fail(has_layers ? "layers" : "all_in_focus",
              "a scene needs either `layers` or `all_in_focus` + `depth`, not both and not neither");

  YamlSection optics = root.section("optics");
  if (root.has("optics")) s.optics = OpticsParams::from_yaml(optics);
  YamlSection noise = root.section("noise");
  s.noise = SensorNoiseParams::from_yaml(noise);
  s.seed = static_cast<std::uint64_t>(
      root.get<std::int64_t>("seed", 0, {0, std::numeric_limits<std::int64_t>::max()}));

  const bool has_image = root.has("image");
  YamlSection image = root.section("image");
  s.image_size.width = image.get<int>("width", s.image_size.width, {16, 16384});
  s.image_size.height = image.get<int>("height", s.image_size.height, {16, 16384});
  image.finish();

  if (has_aif) {
    if (root.has("camera")) root.fail("camera", "is only used with `layers` (the image fixes the projection)");
    s.depth_map = parse_depth_map(root, base_dir);
    const cv::Size file_size = s.depth_map->all_in_focus.size();
    if (has_image && file_size != s.image_size)
      root.fail("image", "size " + size_text(s.image_size) + " differs from all_in_focus " + size_text(file_size));
    s.image_size = file_size;
  } else {
    YamlSection camera = root.section("camera");
    if (camera.has("hfov_deg")) {
      s.hfov_deg = camera.require<double>("hfov_deg", {0.1, 170.0});
    } else {
      // The pinhole at the effective focal length: an in-focus object's image scale (two_lens_optics.hpp).
      const TwoLensOptics o(s.optics.value_or(OpticsParams{}));
      const double half_width_m = 0.5 * s.image_size.width * o.params().pixel_pitch_um * 1e-6;
      s.hfov_deg = 2.0 * std::atan(half_width_m / o.effective_focal_length_m()) * 180.0 / kPi;
    }
    camera.finish();
    auto list = root.sections("layers", true);
    if (list.empty()) root.fail("layers", "needs at least one layer");
    for (std::size_t i = 0; i < list.size(); ++i) s.layers.push_back(parse_layer(list[i], base_dir, s.seed + i + 1));
  }
  parse_rendering(root, base_dir, s);
  root.finish();
  return s;
}

double Scene::focal_length_px() const {
  return 0.5 * image_size.width / std::tan(0.5 * hfov_deg * kPi / 180.0);
}

void Scene::set_layer_distance(std::size_t index, double distance_m) {
  if (index >= layers.size())
    throw std::out_of_range("Scene::set_layer_distance: no layer " + std::to_string(index) + " (the scene has " +
                            std::to_string(layers.size()) + ")");
  if (!(distance_m > 0.0) || !std::isfinite(distance_m))
    throw std::invalid_argument("Scene::set_layer_distance: distance must be positive and finite");
  SceneLayer& l = layers[index];
  l.distance_m = distance_m;
  l.min_distance_m = std::min(l.min_distance_m, distance_m);
}

std::size_t Scene::layer_index(const std::string& name) const {
  for (std::size_t i = 0; i < layers.size(); ++i)
    if (layers[i].name == name) return i;
  throw std::out_of_range("Scene: no layer named '" + name + "'");
}

}  // namespace focusdepth
