#pragma once
// Where the focal planes of one sweep lie: uniform in distance (the thesis's 5 cm steps), uniform in diopters, or
// stepped by depth of field (fig. 3-26), optionally sub-sampled. Plane 1 is the nearest; the sweep runs near → far.
#include <vector>

#include "config/yaml_section.hpp"
#include "optics/two_lens_optics.hpp"

namespace focusdepth {

struct FocalPlane {
  int index;          // 1-based, in sweep order
  double distance_m;  // from the active lens
  double power_dpt;   // active-lens focal power for it, eq. 3.11
};

struct FocalSweepPlan {
  std::vector<FocalPlane> planes;  // sweep order, index 1..N

  // near, near+step, … up to the last step not beyond far (0.5–10 m every 5 cm: 191 planes).
  static FocalSweepPlan uniform_distance(const TwoLensOptics& optics, double near_m, double far_m, double step_m);
  // `count` planes (>= 2) evenly spaced in 1/distance, the first at near and the last at far.
  static FocalSweepPlan uniform_diopters(const TwoLensOptics& optics, double near_m, double far_m, int count);
  // Fig. 3-26: the first plane at near; each next plane where the previous plane's far depth-of-field edge is the
  // new plane's near edge; the last plane at far once the next step would pass it. Because the depth of field is
  // constant in diopters (eq. 3.8), the steps are equal in diopters except the last, which is shorter.
  static FocalSweepPlan depth_of_field_stepped(const TwoLensOptics& optics, double near_m, double far_m,
                                               double blur_threshold_px = 1.0);

  // `count` planes spread evenly over this plan's indices, the first and last kept, re-indexed 1..count.
  // count >= size() returns the plan unchanged; count < 2 throws std::invalid_argument.
  FocalSweepPlan subsampled(int count) const;

  // The `sweep:` block:
  //   plan: uniform_distance | uniform_diopters | depth_of_field   (default depth_of_field)
  //   near_m: 0.5, far_m: 10.0
  //   step_m: 0.05              (uniform_distance only)
  //   count: 40                 (uniform_diopters only)
  //   blur_threshold_px: 1.0    (depth_of_field only)
  //   subsample: 0              (0 = none, else 2..number of planes)
  // A key that the chosen plan does not use, near >= far, or a subsample above the plan's size is a ConfigError
  // naming the key. Calls section.finish().
  static FocalSweepPlan from_yaml(YamlSection& section, const TwoLensOptics& optics);

  std::vector<double> distances_m() const;
  std::size_t size() const { return planes.size(); }
};

}  // namespace focusdepth
