#pragma once
// The tunables of the emergency-brake decision: where to look (ROI), how much evidence makes an obstacle, and the
// vehicle's stopping model. Read from the `brake:` keys of the brake_monitor section; every value range-checked.
#include "config/yaml_section.hpp"

namespace focusdepth {

// Region of interest as fractions of the map's width and height, so one setting fits every map resolution.
struct RoiFraction {
  double x0 = 0.25, y0 = 0.25, x1 = 0.75, y1 = 1.0;
};

struct ObstacleParams {
  RoiFraction roi;
  // An obstacle is the nearest depth that at least k valid ROI pixels reach, k = max(min_pixels, outlier_fraction·valid):
  // fewer pixels than that nearer are treated as outliers (a few wrong peaks must not brake the car).
  int min_pixels = 150;
  double outlier_fraction = 0.02;
  double min_confidence = 0.0;   // pixels below this confidence are not evidence
  double max_range_m = 20.0;     // depths beyond this are far: observed free, never an obstacle
  // CLEAR needs at least this fraction of the ROI observed free (beyond the warning distance, or beyond the sweep):
  // no depth is no evidence (a blind lens, a textureless wall, an obstacle nearer than the near plane).
  double min_observed_fraction = 0.25;
};

struct StoppingParams {
  double reaction_time_s = 0.5;      // system latency until the brake acts
  double deceleration_mps2 = 6.0;    // assured braking deceleration
  double margin_m = 1.0;             // distance left between bumper and obstacle after stopping
  double warn_lead_s = 1.0;          // WARN this much travel time before BRAKE would trigger
};

struct BrakeParams {
  ObstacleParams obstacle;
  StoppingParams stopping;
  // Reads roi_x0..roi_y1, min_pixels, outlier_fraction, min_confidence, max_range_m, min_observed_fraction,
  // reaction_time_s,
  // deceleration_mps2, margin_m, warn_lead_s (all optional with the defaults above). Does not call finish():
  // the caller owns the section and may read more keys from it.
  static BrakeParams from_yaml(YamlSection& section);
};

}  // namespace focusdepth
