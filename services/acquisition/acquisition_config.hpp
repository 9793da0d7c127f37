#pragma once
// Everything acquisition reads from a deployment file: `dds:`, `acquisition:`, `camera:`, `optics:`, `sweep:`.
#include <string>

#include "acquisition/acquisition_params.hpp"
#include "camera/camera_settings.hpp"
#include "dds/dds_settings.hpp"
#include "optics/focal_sweep_plan.hpp"
#include "optics/optics_params.hpp"

namespace focusdepth {

struct AcquisitionConfig {
  DdsSettings dds;
  AcquisitionParams params;
  CameraSettings camera;
  OpticsParams optics;
  FocalSweepPlan plan;
  std::string plan_kind = "depth_of_field";  // the sweep: block's `plan`
  bool subsampled = false;

  // Throws ConfigError naming the file and key.
  static AcquisitionConfig load(const std::string& deployment_path);
};

}  // namespace focusdepth
