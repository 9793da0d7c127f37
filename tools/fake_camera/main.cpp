// fake_camera: a GigE Vision camera on 127.0.0.1 whose frames are the simulator's rendering of a scene at the lens's
// current focal power. Exit 0 on SIGINT/SIGTERM, 2 on bad input.
#include <csignal>
#include <cstdlib>
#include <ctime>
#include <iostream>
#include <memory>
#include <sstream>

#include "config/deployment_file.hpp"
#include "dds/dds_settings.hpp"
#include "fake_camera/fake_camera_link.hpp"
#include "fake_camera/fake_camera_options.hpp"
#include "fake_camera/gv_camera_host.hpp"
#include "io/atomic_output.hpp"
#include "program/log.hpp"
#include "program/program_main.hpp"

using namespace focusdepth;

namespace {

SweepRenderer make_renderer(const FakeCameraOptions& o) {
  Scene scene = Scene::load(o.scene_file);
  // The deployment's optics are the lens acquisition plans with; a scene's own block applies only without one.
  if (o.optics) return SweepRenderer(std::move(scene), TwoLensOptics(*o.optics));
  return SweepRenderer(std::move(scene));
}

int serve(const FakeCameraOptions& o, SceneCamera& camera) {
  sigset_t stop;
  sigemptyset(&stop);
  sigaddset(&stop, SIGINT);
  sigaddset(&stop, SIGTERM);
  pthread_sigmask(SIG_BLOCK, &stop, nullptr);  // before any thread starts: only sigtimedwait below sees them

  std::unique_ptr<FakeCameraLink> link;
  if (o.dds) {
    YamlSection root = load_deployment(o.config_file);
    YamlSection dds = root.section("dds", true);
    link = std::make_unique<FakeCameraLink>(DdsSettings::from_yaml(dds), camera);
  }
  GvCameraHost host(camera, o.address, o.serial, o.trigger_frequency_hz, o.malformed_every);
  std::cout << "ready " << o.address << " " << camera.image_size().width << "x" << camera.image_size().height
            << std::endl;

  const long period_ns = static_cast<long>(1e9 / o.vehicle_rate_hz);
  const timespec period{period_ns / 1000000000L, period_ns % 1000000000L};
  for (;;) {
    const int sig = sigtimedwait(&stop, nullptr, &period);
    if (sig == SIGINT || sig == SIGTERM) break;
    if (link) link->publish_vehicle_state();
  }
  std::ostringstream line;
  line << "fake_camera: stopping after " << camera.frames() << " frames";
  if (link) {
    line << ", " << link->lens_states_applied() << " lens states applied, " << link->lens_states_ignored()
         << " ignored";
  }
  if (camera.frames_from_lens_optics() > 0)
    line << ", " << camera.frames_from_lens_optics() << " at the emulated lens's power";
  if (camera.frames_while_moving() > 0) line << ", " << camera.frames_while_moving() << " with the lens moving";
  if (host.fill_errors() > 0) line << ", " << host.fill_errors() << " frames not rendered";
  if (o.malformed_every > 0) line << ", " << host.malformed_sent() << " sent malformed";
  log_info(line.str());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  const std::string usage = FakeCameraOptions::usage();
  return run_program("fake_camera", argc, argv, usage, FakeCameraOptions::options(), [](const CommandLine& cl) {
    const FakeCameraOptions o = FakeCameraOptions::from(cl);
    SceneCamera camera(make_renderer(o), o.clock, o.fixed_seed);
    camera.set_lens_lag(o.lens_lag_s);
    // Following the lens (DDS), the emulated lens's own state on this host comes first (emulated_lens_optics.hpp).
    if (const char* path = std::getenv(kEmulatedLensOpticsEnv); o.dds && path && *path)
      camera.set_lens_optics_source(path);
    if (o.focal_power_dpt) camera.set_focal_power(*o.focal_power_dpt);
    if (o.focus_m) camera.set_focal_power(camera.renderer().optics().focal_power_dpt(*o.focus_m));
    if (!o.render_only.empty()) {
      const cv::Mat frame = camera.renderer().render(camera.plane_for_power_m(camera.focal_power()),
                                                     o.fixed_seed.value_or(0), o.render_time_s);
      write_image_atomically(o.render_only, frame);
      return 0;
    }
    return serve(o, camera);
  });
}
