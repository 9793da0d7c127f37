#include "acquisition/acquisition_params.hpp"

namespace focusdepth {

AcquisitionParams AcquisitionParams::from_yaml(YamlSection& section) {
  AcquisitionParams p;
  p.sweeps = section.get<int>("sweeps", p.sweeps, {0, 1000000000});
  p.mode = section.choice("mode", {"stepped", "continuous"}, "stepped") == "continuous" ? AcquisitionMode::continuous
                                                                                         : AcquisitionMode::stepped;
  p.period_s = section.get<double>("period_ms", p.period_s * 1000.0, {10.0, 600000.0}) / 1000.0;
  p.lag_s = section.get<double>("lag_ms", p.lag_s * 1000.0, {-1000.0, 1000.0}) / 1000.0;
  p.camera_stamp = section.choice("frame_stamp", {"camera", "system"}, "camera") == "camera";
  p.min_ramp_frames = section.get<int>("min_ramp_frames", p.min_ramp_frames, {2, 256});
  p.both_ramps = section.choice("ramps", {"rising", "both"}, "rising") == "both";
  p.sweep_interval_ms = section.get<int>("sweep_interval_ms", p.sweep_interval_ms, {0, 3600000});
  p.lens_timeout_ms = section.get<int>("lens_timeout_ms", p.lens_timeout_ms, {1, 60000});
  p.lens_retries = section.get<int>("lens_retries", p.lens_retries, {0, 100});
  p.power_tolerance_dpt = section.get<double>("power_tolerance_dpt", p.power_tolerance_dpt, {0.0, 10.0});
  p.grab_retries = section.get<int>("grab_retries", p.grab_retries, {0, 100});
  p.min_workers = section.get<int>("min_workers", p.min_workers, {0, 1024});
  p.worker_timeout_ms = section.get<int>("worker_timeout_ms", p.worker_timeout_ms, {10, 600000});
  p.worker_status_period_ms = section.get<int>("worker_status_period_ms", p.worker_status_period_ms, {1, 60000});
  if (2 * p.worker_status_period_ms > p.worker_timeout_ms) {
    section.fail("worker_status_period_ms", "two status periods must fit in worker_timeout_ms (" +
                                                std::to_string(p.worker_timeout_ms) + ")");
  }
  p.keep_sweeps = section.get<int>("keep_sweeps", p.keep_sweeps, {1, 64});
  p.first_sweep_id = static_cast<std::uint32_t>(
      section.get<std::int64_t>("first_sweep_id", p.first_sweep_id, {1, 4294967295LL}));
  p.instance = static_cast<std::uint32_t>(section.get<std::int64_t>("instance", p.instance, {0, 4294967295LL}));
  p.health_period_s = section.get<double>("health_period_s", p.health_period_s, {0.05, 60.0});
  section.finish();
  return p;
}

}  // namespace focusdepth
