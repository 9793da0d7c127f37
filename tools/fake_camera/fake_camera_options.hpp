#pragma once
// What fake_camera serves and how: the `scene:` section of a deployment file (plus `camera.device`, the address it
// serves on, and `optics:`), overridden by the command line.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "optics/optics_params.hpp"
#include "program/command_line.hpp"
#include "fake_camera/scene_camera.hpp"

namespace focusdepth {

struct FakeCameraOptions {
  std::string scene_file;                 // deploy/scenes/*.yaml
  std::string config_file;                // a deployment file: its scene:, camera:, optics: and dds: sections
  std::string address = "127.0.0.1";      // the interface address the GigE Vision camera serves on
  std::string serial = "FD01";
  std::optional<double> focal_power_dpt;  // initial (or, without DDS, fixed) focal power
  std::optional<double> focus_m;          // the same given as the focal plane (converted through the optics)
  SceneClock clock = SceneClock::since_first_frame;
  std::optional<std::uint64_t> fixed_seed;
  double trigger_frequency_hz = 1000.0;   // how often the fake polls its software trigger register
  double vehicle_rate_hz = 20.0;          // VehicleState publication rate
  double lens_lag_s = 0.0;                // continuous sweep: the simulated lens follows the triangle this late
  int malformed_every = 0;                // fault injection: after every N frames one 16 px narrower than asked
  bool dds = true;                        // subscribe to LensState and publish VehicleState
  std::string render_only;                // write one frame to this PNG and exit (no camera, no DDS)
  double render_time_s = 0.0;             // scene time of that frame
  std::optional<OpticsParams> optics;     // from the config's optics: section

  static std::string usage();
  static const std::vector<OptionSpec>& options();  // the command line's
  // Throws InputError/ConfigError naming the option or key.
  static FakeCameraOptions from(const CommandLine& cl);
  static FakeCameraOptions parse(const std::vector<std::string>& args) { return from(CommandLine(args, options())); }
};

}  // namespace focusdepth
