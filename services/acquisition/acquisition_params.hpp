#pragma once
// The `acquisition:` block of a deployment: how many sweeps, how long to wait for the lens and the camera, and how
// frames are spread over the focus workers.
#include <cstdint>

#include "config/yaml_section.hpp"

namespace focusdepth {

// stepped: one LensCommand, settle and software trigger per plane (the thesis's sweep). continuous: the lens runs
// its triangle over the plan's focal-power range, the camera runs free, and each rising ramp is one sweep
// (ramp_sweeper.hpp); the camera must then be free_run with a frame_rate_hz.
enum class AcquisitionMode { stepped, continuous };

struct AcquisitionParams {
  AcquisitionMode mode = AcquisitionMode::stepped;
  // continuous only:
  double period_s = 0.4;            // the triangle's full cycle (`period_ms`): a sweep every period
  double lag_s = 0.0;               // the lens behind the drive, plus any offset of the frame stamps (`lag_ms`)
  bool camera_stamp = true;         // `frame_stamp: camera` (exposure start, clock synchronised to the host's) or
                                    // `system` (the host's arrival stamp minus the exposure)
  int min_ramp_frames = 5;          // a ramp with fewer frames is no sweep
  bool both_ramps = false;          // `ramps: rising` (one sweep a cycle) | `both` (the falling ramp too: two)
  int sweeps = 0;                   // sweeps to run, 0 = until stopped
  int sweep_interval_ms = 0;        // start-to-start period; 0 = the next sweep starts when one ends
  int lens_timeout_ms = 200;        // LensCommand → settled LensState; then resend the command …
  int lens_retries = 1;             // … this many times, then abort the sweep
  double power_tolerance_dpt = 0.05;  // an applied power further than this from the target is a lens error
  int grab_retries = 1;             // a trigger that brought no frame is repeated this many times, then the sweep aborts
  int min_workers = 1;              // the first sweep waits for this many live focus workers; later ones for one
  int worker_timeout_ms = 1000;     // a worker not heard from (WorkerStatus) for this long is dropped
  int worker_status_period_ms = 250;  // how often workers report; on a liveliness loss, 2 periods of silence = lost
  int keep_sweeps = 2;              // frames of the last N sweeps are kept, to resend those of a worker that vanishes
  std::uint32_t first_sweep_id = 1;
  std::uint32_t instance = 0;       // ServiceHealth instance
  double health_period_s = 1.0;

  // Range-checked; calls section.finish().
  static AcquisitionParams from_yaml(YamlSection& section);
};

}  // namespace focusdepth
