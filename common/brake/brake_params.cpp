#include "brake/brake_params.hpp"

namespace focusdepth {

BrakeParams BrakeParams::from_yaml(YamlSection& s) {
  BrakeParams p;
  const Range<double> unit{0.0, 1.0};
  RoiFraction& r = p.obstacle.roi;
  r.x0 = s.get<double>("roi_x0", r.x0, unit);
  r.y0 = s.get<double>("roi_y0", r.y0, unit);
  r.x1 = s.get<double>("roi_x1", r.x1, unit);
  r.y1 = s.get<double>("roi_y1", r.y1, unit);
  if (r.x1 <= r.x0) s.fail("roi_x1", "must be greater than roi_x0");
  if (r.y1 <= r.y0) s.fail("roi_y1", "must be greater than roi_y0");
  ObstacleParams& o = p.obstacle;
  o.min_pixels = s.get<int>("min_pixels", o.min_pixels, {1, 10'000'000});
  o.outlier_fraction = s.get<double>("outlier_fraction", o.outlier_fraction, {0.0, 0.5});
  o.min_confidence = s.get<double>("min_confidence", o.min_confidence, unit);
  o.max_range_m = s.get<double>("max_range_m", o.max_range_m, {0.1, 1000.0});
  o.min_observed_fraction = s.get<double>("min_observed_fraction", o.min_observed_fraction, {0.01, 1.0});
  StoppingParams& st = p.stopping;
  st.reaction_time_s = s.get<double>("reaction_time_s", st.reaction_time_s, {0.0, 10.0});
  st.deceleration_mps2 = s.get<double>("deceleration_mps2", st.deceleration_mps2, {0.1, 15.0});
  st.margin_m = s.get<double>("margin_m", st.margin_m, {0.0, 100.0});
  st.warn_lead_s = s.get<double>("warn_lead_s", st.warn_lead_s, {0.0, 10.0});
  return p;
}

}  // namespace focusdepth
