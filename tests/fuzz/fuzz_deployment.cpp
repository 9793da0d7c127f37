// A deployment file, through the top-level check and every section parser of the core libraries, as the services
// read them at start-up.
#include "acquisition/acquisition_params.hpp"
#include "camera/camera_settings.hpp"
#include "config/deployment_file.hpp"
#include "depth_fit/depth_fit_core.hpp"
#include "focus_measure/focus_measure_core.hpp"
#include "fuzz_support.hpp"
#include "optics/focal_sweep_plan.hpp"
#include "optics/optics_params.hpp"
#include "optics/two_lens_optics.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace focusdepth;
  const std::string text(fuzz::text(data, size));
  auto parse = [&](auto&& read) {
    fuzz::refuse_or_accept([&] {
      YamlSection root = deployment_from_string(text, "deployment.yaml");
      read(root);
    });
  };
  parse([](YamlSection& root) { DepthFitConfig::from_deployment(root); });
  parse([](YamlSection& root) { FocusSetup::from_deployment(root); });
  parse([](YamlSection& root) {
    YamlSection s = root.section("focus_measure");
    FocusWorkerConfig::from_yaml(s);
  });
  parse([](YamlSection& root) {
    YamlSection s = root.section("acquisition");
    AcquisitionParams::from_yaml(s);
  });
  parse([](YamlSection& root) {
    YamlSection s = root.section("camera");
    CameraSettings::from_yaml(s);
  });
  parse([](YamlSection& root) {
    YamlSection optics = root.section("optics");
    YamlSection sweep = root.section("sweep");
    FocalSweepPlan::from_yaml(sweep, TwoLensOptics(OpticsParams::from_yaml(optics)));
  });
  return 0;
}
