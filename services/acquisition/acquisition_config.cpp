#include "acquisition/acquisition_config.hpp"

#include "config/deployment_file.hpp"

namespace focusdepth {

AcquisitionConfig AcquisitionConfig::load(const std::string& deployment_path) {
  AcquisitionConfig c;
  YamlSection root = load_deployment(deployment_path);
  YamlSection dds = root.section("dds", true);
  c.dds = DdsSettings::from_yaml(dds);
  YamlSection acquisition = root.section("acquisition");
  c.params = AcquisitionParams::from_yaml(acquisition);
  YamlSection camera = root.section("camera");
  c.camera = CameraSettings::from_yaml(camera);
  YamlSection optics = root.section("optics");
  c.optics = OpticsParams::from_yaml(optics);
  YamlSection sweep = root.section("sweep");
  // SweepInfo names the kind of plan; FocalSweepPlan validates the block (and rejects a bad `plan`) itself.
  if (sweep.node()["plan"] && sweep.node()["plan"].IsScalar()) c.plan_kind = sweep.node()["plan"].as<std::string>();
  if (sweep.node()["subsample"] && sweep.node()["subsample"].IsScalar()) {
    c.subsampled = sweep.node()["subsample"].as<std::string>() != "0";
  }
  c.plan = FocalSweepPlan::from_yaml(sweep, TwoLensOptics(c.optics));
  if (c.plan.planes.size() > 256) {
    root.fail("sweep", "the plan has " + std::to_string(c.plan.planes.size()) +
                           " planes; SweepInfo carries at most 256 (use subsample)");
  }
  if (c.params.mode == AcquisitionMode::continuous) {
    if (c.camera.trigger != TriggerMode::free_run || !c.camera.frame_rate_hz) {
      root.fail("camera", "acquisition.mode: continuous needs trigger: free_run and a frame_rate_hz");
    }
    if (*c.camera.frame_rate_hz * c.params.period_s / 2.0 > 256.0) {  // a ramp is half a cycle
      root.fail("acquisition", "period_ms: a rising ramp would hold more than the 256 frames SweepInfo carries");
    }
  }
  return c;
}

}  // namespace focusdepth
