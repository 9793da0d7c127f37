#include "fake_camera/fake_camera_options.hpp"

#include <filesystem>
#include <limits>

#include "camera/camera_settings.hpp"
#include "config/config_error.hpp"
#include "config/deployment_file.hpp"
#include "config/yaml_section.hpp"

namespace focusdepth {
namespace {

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

const std::vector<OptionSpec>& FakeCameraOptions::options() {
  static const std::vector<OptionSpec> specs = [] {
    std::vector<OptionSpec> all = {{"--no-dds", false}};
    for (const char* name :
         {"--config", "--scene", "--address", "--serial", "--focal-power", "--focus-m", "--clock", "--fixed-seed",
          "--trigger-frequency", "--vehicle-rate", "--malformed-every", "--render-only", "--time"})
      all.push_back({name, true});
    return all;
  }();
  return specs;
}

FakeCameraOptions FakeCameraOptions::from(const CommandLine& cl) {
  cl.expect_positional(0, "");
  FakeCameraOptions o;
  // The config is read first so that every command-line option overrides it, wherever it stands.
  o.config_file = cl.value_or("--config", "");
  if (!o.config_file.empty()) apply_config(o);
  o.scene_file = cl.value_or("--scene", o.scene_file);
  o.address = cl.value_or("--address", o.address);
  o.serial = cl.value_or("--serial", o.serial);
  if (cl.value("--focal-power")) o.focal_power_dpt = cl.double_value("--focal-power", 0);
  if (cl.value("--focus-m")) o.focus_m = cl.double_value("--focus-m", 0, 1e-6);
  if (cl.value("--clock"))
    o.clock = cl.choice("--clock", {"start", "first-frame"}, "") == "start" ? SceneClock::since_start
                                                                            : SceneClock::since_first_frame;
  if (cl.value("--fixed-seed")) o.fixed_seed = cl.uint64_value("--fixed-seed", 0);
  o.trigger_frequency_hz = cl.double_value("--trigger-frequency", o.trigger_frequency_hz, 1.0);
  o.vehicle_rate_hz = cl.double_value("--vehicle-rate", o.vehicle_rate_hz, 1e-3);
  o.malformed_every = cl.int_value("--malformed-every", o.malformed_every, 1, 1000000);
  o.dds = !cl.flag("--no-dds");
  o.render_only = cl.value_or("--render-only", "");
  o.render_time_s = cl.double_value("--time", o.render_time_s, 0.0);
  if (o.scene_file.empty()) throw UsageError("no scene (--scene, or scene.file in --config)");
  if (o.focus_m && o.focal_power_dpt) throw UsageError("give --focal-power or --focus-m, not both");
  const bool focus_given = o.focal_power_dpt || o.focus_m;
  if (!o.dds && !focus_given) throw UsageError("--no-dds needs --focal-power or --focus-m");
  if (!o.render_only.empty() && !focus_given) throw UsageError("--render-only needs --focal-power or --focus-m");
  if (o.dds && o.config_file.empty() && o.render_only.empty()) {
    throw UsageError("DDS needs --config (its dds: section); use --no-dds --focal-power DPT without");
  }
  return o;
}

}  // namespace focusdepth
