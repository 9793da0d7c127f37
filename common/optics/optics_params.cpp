#include "optics/optics_params.hpp"

#include <sstream>

namespace focusdepth {

OpticsParams OpticsParams::from_yaml(YamlSection& section) {
  OpticsParams p;
  p.focal_length_mm = section.get<double>("focal_length_mm", p.focal_length_mm, {1.0, 1000.0});
  p.sensor_distance_mm = section.get<double>("sensor_distance_mm", p.sensor_distance_mm, {1.0, 2000.0});
  p.lens_separation_mm = section.get<double>("lens_separation_mm", p.lens_separation_mm, {0.1, 5000.0});
  p.aperture_radius_mm = section.get<double>("aperture_radius_mm", p.aperture_radius_mm, {0.01, 200.0});
  p.pixel_pitch_um = section.get<double>("pixel_pitch_um", p.pixel_pitch_um, {0.1, 100.0});
  p.blur_floor_px = section.get<double>("blur_floor_px", p.blur_floor_px, {0.0, 100.0});
  p.breathing = section.get<bool>("breathing", p.breathing);
  if (section.has("optical_center_px")) {
    const auto c = section.list<double>("optical_center_px", {-100000.0, 100000.0});
    if (c.size() != 2) section.fail("optical_center_px", "expected [x, y] in pixels");
    p.optical_center_px = std::array<double, 2>{c[0], c[1]};
  }
  if (section.has("stop_distance_mm"))
    p.stop_distance_mm = section.get<double>("stop_distance_mm", p.lens_separation_mm, {0.1, 5000.0});
  section.finish();

  if (p.sensor_distance_mm <= p.focal_length_mm) {
    std::ostringstream m;
    m << "must exceed focal_length_mm (" << p.focal_length_mm
      << ") for the ordinary lens to form a real image on the sensor";
    section.fail("sensor_distance_mm", m.str());
  }
  // Eq. 3.11: β = 1 / (D2 − D1·f1/(D1−f1)); D2 at or below that conjugate distance leaves no real intermediate image.
  const double conjugate_mm =
      p.sensor_distance_mm * p.focal_length_mm / (p.sensor_distance_mm - p.focal_length_mm);
  if (p.lens_separation_mm <= conjugate_mm) {
    std::ostringstream m;
    m << "must exceed D1*f1/(D1-f1) = " << conjugate_mm
      << " mm so that the active lens's image lies between the two lenses (beta of eq. 3.11 > 0)";
    section.fail("lens_separation_mm", m.str());
  }
  return p;
}

void OpticsParams::write_yaml(YAML::Emitter& out) const {
  out << YAML::BeginMap;
  out << YAML::Key << "focal_length_mm" << YAML::Value << focal_length_mm;
  out << YAML::Key << "sensor_distance_mm" << YAML::Value << sensor_distance_mm;
  out << YAML::Key << "lens_separation_mm" << YAML::Value << lens_separation_mm;
  out << YAML::Key << "aperture_radius_mm" << YAML::Value << aperture_radius_mm;
  out << YAML::Key << "pixel_pitch_um" << YAML::Value << pixel_pitch_um;
  out << YAML::Key << "blur_floor_px" << YAML::Value << blur_floor_px;
  if (breathing) out << YAML::Key << "breathing" << YAML::Value << "on";
  if (optical_center_px) {
    out << YAML::Key << "optical_center_px" << YAML::Value << YAML::Flow << YAML::BeginSeq << (*optical_center_px)[0]
        << (*optical_center_px)[1] << YAML::EndSeq;
  }
  if (stop_distance_mm) out << YAML::Key << "stop_distance_mm" << YAML::Value << *stop_distance_mm;
  out << YAML::EndMap;
}

}  // namespace focusdepth
