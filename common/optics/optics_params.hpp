#pragma once
// The camera's optical constants: the thesis's two-thin-lens system (fig. 3-1) of an ordinary lens f1 at D1 from the
// sensor and an active (liquid) lens D2 in front of it, seen through a sensor of pixel pitch d.
//
// f1 = 25.2 mm and D1 = 49 mm are the thesis's values (section 3.1.1). D2 and R are ASSUMPTIONS: the thesis gives
// neither. D2 = 110 mm keeps the active lens's focal power (eq. 3.11) at ~17.3 dpt for 10 m and ~19.2 dpt for 0.5 m,
// a span an Optotune EL-10-30-C covers. R = 3.2 mm makes the depth-of-field-stepped plan at a 1 px threshold need
// ~40 planes from 0.5 m to 10 m, as the thesis's 40 variable-interval frames (fig. 3-26).
#include <yaml-cpp/yaml.h>

#include <array>
#include <optional>

#include "config/yaml_section.hpp"

namespace focusdepth {

struct OpticsParams {
  double focal_length_mm = 25.2;     // f1, the ordinary lens (thesis)
  double sensor_distance_mm = 49.0;  // D1, ordinary lens to sensor (thesis)
  double lens_separation_mm = 110.0; // D2, active lens to ordinary lens (assumption)
  double aperture_radius_mm = 3.2;   // R, aperture radius at the ordinary lens (assumption)
  double pixel_pitch_um = 4.8;       // d, Basler acA640-750um
  double blur_floor_px = 0.8;        // blur left in focus (diffraction, pixel integration), a Gaussian sigma
  // Focus breathing (depth/focus_breathing.hpp): whether the frames' image scale follows the active lens's power,
  // so that the depth pipeline brings every frame's focus measure to the sweep's first frame's geometry. Off by
  // default: the simulator renders without breathing unless its scene says `breathing: on` (and then `focusdepth
  // render` writes `breathing: on` here); a real two-lens camera's deployment sets it on.
  bool breathing = false;
  // The optical axis on the sensor, pixels (x right, y down, pixel centres at integers); absent = the image centre.
  std::optional<std::array<double, 2>> optical_center_px;
  // The active lens to the aperture stop, mm, as the chief ray sees it: what the breathing's scale law depends on
  // (focus_breathing.hpp). Absent = lens_separation_mm (the thesis's stop is the ordinary lens's iris);
  // `focusdepth calibrate --measure-breathing` writes the distance it measured from the target's image scale.
  std::optional<double> stop_distance_mm;

  // The `optics:` block: each key optional (default above), range-checked, and physically consistent:
  // D1 > f1 (a real image on the sensor) and D2 > D1·f1/(D1−f1) (the active lens's image lies between the lenses,
  // so β of eq. 3.11 is finite and positive). Throws ConfigError naming the key. Calls section.finish().
  static OpticsParams from_yaml(YamlSection& section);

  // Emits a map with the six lens keys (and breathing / optical_center_px / stop_distance_mm when not the default), so
  // a manifest written with it reads back through from_yaml.
  void write_yaml(YAML::Emitter& out) const;

  bool operator==(const OpticsParams&) const = default;
};

}  // namespace focusdepth
