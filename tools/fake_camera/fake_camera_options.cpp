#include "fake_camera_options.hpp"

#include <filesystem>
#include <limits>

#include "camera/camera_settings.hpp"
#include "config/config_error.hpp"
#include "config/deployment_file.hpp"
#include "config/yaml_section.hpp"

namespace focusdepth {
namespace {

double parse_double(const std::string& option, const std::string& value) {
  try {
    std::size_t used = 0;
    const double v = std::stod(value, &used);
    if (used == value.size()) return v;
  } catch (const std::exception&) {
  }
  throw InputError("fake_camera: " + option + " needs a number, got '" + value + "'");
}

SceneClock parse_clock(const std::string& value) {
  if (value == "start") return SceneClock::since_start;
  if (value == "first-frame") return SceneClock::since_first_frame;
  throw InputError("fake_camera: --clock must be start or first-frame, got '" + value + "'");
}

// The deployment's sections, below the command line: `scene:` (the simulated world and the camera that shows it),
// `camera:` (whose device address the fake serves on, so acquisition finds it), `optics:`.
void apply_config(FakeCameraOptions& o) {
  YamlSection root = load_deployment(o.config_file);
  if (root.has("optics")) {
    YamlSection optics = root.section("optics");
    o.optics = OpticsParams::from_yaml(optics);
  }
  if (root.has("camera")) {
    YamlSection camera = root.section("camera");
    o.address = CameraSettings::from_yaml(camera).device;
  }
  YamlSection s = root.section("scene");
  const std::filesystem::path base = std::filesystem::path(o.config_file).parent_path();
  if (auto scene = s.optional<std::string>("file")) o.scene_file = (base / *scene).lexically_normal().string();
  o.serial = s.get<std::string>("serial", o.serial);
  o.clock = s.choice("clock", {"start", "first-frame"}, "first-frame") == "start" ? SceneClock::since_start
                                                                                 : SceneClock::since_first_frame;
  o.trigger_frequency_hz = s.get<double>("trigger_frequency_hz", o.trigger_frequency_hz, {1.0, 100000.0});
  o.vehicle_rate_hz = s.get<double>("vehicle_rate_hz", o.vehicle_rate_hz, {0.1, 1000.0});
  o.lens_lag_s = s.get<double>("lens_lag_ms", o.lens_lag_s * 1000.0, {0.0, 1000.0}) / 1000.0;
  if (auto seed = s.optional<std::int64_t>("fixed_seed", {0, std::numeric_limits<std::int64_t>::max()})) {
    o.fixed_seed = static_cast<std::uint64_t>(*seed);
  }
  s.finish();
}

}  // namespace

std::string FakeCameraOptions::usage() {
  return "usage: fake_camera [--config DEPLOY.yaml] [--scene SCENE.yaml] [--address 127.0.0.1] [--serial FD01]\n"
         "                   [--focal-power DPT | --focus-m M] [--clock start|first-frame] [--fixed-seed N]\n"
         "                   [--trigger-frequency HZ] [--vehicle-rate HZ] [--no-dds] [--malformed-every N]\n"
         "       fake_camera --scene SCENE.yaml [--config DEPLOY.yaml] --focal-power DPT|--focus-m M --render-only "
         "OUT.png\n"
         "                   [--time S] [--fixed-seed N]\n"
         "Serves a GigE Vision camera whose frames are the scene rendered at the lens's current focal power\n"
         "(LensState over DDS; --focal-power until the first one, or always with --no-dds). Prints \"ready\".\n";
}

FakeCameraOptions FakeCameraOptions::parse(const std::vector<std::string>& args) {
  FakeCameraOptions o;
  // The config is read first so that every command-line option overrides it, wherever it stands.
  for (std::size_t i = 0; i + 1 < args.size(); ++i) {
    if (args[i] == "--config") o.config_file = args[i + 1];
  }
  if (!o.config_file.empty()) apply_config(o);
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    auto value = [&]() -> const std::string& {
      if (i + 1 >= args.size()) throw InputError("fake_camera: " + a + " needs a value");
      return args[++i];
    };
    if (a == "--config") {
      value();
    } else if (a == "--scene") {
      o.scene_file = value();
    } else if (a == "--address") {
      o.address = value();
    } else if (a == "--serial") {
      o.serial = value();
    } else if (a == "--focal-power") {
      o.focal_power_dpt = parse_double(a, value());
    } else if (a == "--focus-m") {
      o.focus_m = parse_double(a, value());
      if (!(*o.focus_m > 0.0)) throw InputError("fake_camera: --focus-m must be > 0");
    } else if (a == "--clock") {
      o.clock = parse_clock(value());
    } else if (a == "--fixed-seed") {
      const double seed = parse_double(a, value());
      if (seed < 0 || seed != static_cast<double>(static_cast<std::uint64_t>(seed))) {
        throw InputError("fake_camera: --fixed-seed needs a non-negative integer");
      }
      o.fixed_seed = static_cast<std::uint64_t>(seed);
    } else if (a == "--trigger-frequency") {
      o.trigger_frequency_hz = parse_double(a, value());
      if (!(o.trigger_frequency_hz >= 1.0)) throw InputError("fake_camera: --trigger-frequency must be >= 1 Hz");
    } else if (a == "--vehicle-rate") {
      o.vehicle_rate_hz = parse_double(a, value());
      if (!(o.vehicle_rate_hz > 0.0)) throw InputError("fake_camera: --vehicle-rate must be > 0");
    } else if (a == "--malformed-every") {
      const double n = parse_double(a, value());
      if (!(n >= 1 && n <= 1e6) || n != static_cast<double>(static_cast<int>(n))) {
        throw InputError("fake_camera: --malformed-every needs an integer from 1 to 1000000");
      }
      o.malformed_every = static_cast<int>(n);
    } else if (a == "--no-dds") {
      o.dds = false;
    } else if (a == "--render-only") {
      o.render_only = value();
    } else if (a == "--time") {
      o.render_time_s = parse_double(a, value());
      if (!(o.render_time_s >= 0.0)) throw InputError("fake_camera: --time must be >= 0");
    } else {
      throw InputError("fake_camera: unknown option '" + a + "'\n" + usage());
    }
  }
  if (o.scene_file.empty()) throw InputError("fake_camera: no scene (--scene, or scene.file in --config)");
  if (o.focus_m && o.focal_power_dpt) throw InputError("fake_camera: give --focal-power or --focus-m, not both");
  const bool focus_given = o.focal_power_dpt || o.focus_m;
  if (!o.dds && !focus_given) throw InputError("fake_camera: --no-dds needs --focal-power or --focus-m");
  if (!o.render_only.empty() && !focus_given) {
    throw InputError("fake_camera: --render-only needs --focal-power or --focus-m");
  }
  if (o.dds && o.config_file.empty() && o.render_only.empty()) {
    throw InputError("fake_camera: DDS needs --config (its dds: section); use --no-dds --focal-power DPT without");
  }
  return o;
}

}  // namespace focusdepth
