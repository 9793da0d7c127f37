#include "calibration/calibration_file.hpp"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <cstdio>

#include "config/config_error.hpp"
#include "config/yaml_section.hpp"
#include "focus/wavelet.hpp"
#include "optics/two_lens_optics.hpp"

namespace focusdepth {
namespace {

void write_focus(YAML::Emitter& y, const FocusMeasureParams& f) {
  y << YAML::Flow << YAML::BeginMap;
  y << YAML::Key << "measure" << YAML::Value << focus_measure_kind_name(f.kind);
  y << YAML::Key << "levels" << YAML::Value << f.levels;
  y << YAML::Key << "first_level" << YAML::Value << f.first_level;
  y << YAML::Key << "window" << YAML::Value << f.window;
  y << YAML::Key << "stride" << YAML::Value << f.stride;
  y << YAML::Key << "wavelet" << YAML::Value << wavelet_name(f.wavelet);
  y << YAML::Key << "level2_weight" << YAML::Value << f.level2_weight;
  y << YAML::EndMap;
}

void write_list(YAML::Emitter& y, const char* key, const std::vector<double>& v) {
  y << YAML::Key << key << YAML::Value << YAML::Flow << YAML::BeginSeq;
  for (double x : v) y << x;
  y << YAML::EndSeq;
}

FocusResponse read_response(YamlSection& s) {
  FocusResponse r;
  YamlSection focus = s.section("focus", true);
  r.focus = FocusMeasureParams::from_yaml(focus);
  if (r.focus.first_level_auto) focus.fail("first_level", "a measured response is for one level, not auto");
  r.cells = static_cast<std::size_t>(s.get<int>("cells", 0, {0, 1 << 30}));
  r.samples = static_cast<std::size_t>(s.get<int>("samples", 0, {0, 1 << 30}));
  r.rms_residual = s.get<double>("rms_residual", 0.0, {0.0, 1e6});
  s.get<double>("half_width_px", 0.0, {0.0, 1e6});  // written for the reader; the table's own is used
  r.sigma_px = s.list<double>("sigma_px", {0.0, 1e6});
  r.response = s.list<double>("response", {0.0, 1.0});
  r.uncertainty = s.list<double>("uncertainty", {0.0, 1e6});
  if (r.sigma_px.empty()) s.fail("sigma_px", "required: the blur nodes of the response");
  if (r.uncertainty.size() != r.sigma_px.size()) {
    s.fail("uncertainty",
           std::to_string(r.uncertainty.size()) + " values for " + std::to_string(r.sigma_px.size()) + " blur nodes");
  }
  try {
    static_cast<void>(r.table());
  } catch (const InputError& e) {
    s.fail("response", e.what());
  }
  s.finish();
  return r;
}

bool same_measure(const FocusMeasureParams& a, const FocusMeasureParams& b) {
  return a.kind == b.kind && a.levels == b.levels && a.first_level == b.first_level && a.window == b.window &&
         a.wavelet == b.wavelet && std::abs(a.level2_weight - b.level2_weight) <= 1e-9 * (1.0 + a.level2_weight);
}

}  // namespace

std::string focus_settings_text(const FocusMeasureParams& f) {
  char text[160];
  std::snprintf(text, sizeof text, "%s levels %d first_level %d window %d %s level2_weight %g",
                focus_measure_kind_name(f.kind).c_str(), f.levels, f.first_level, f.window,
                wavelet_name(f.wavelet).c_str(), f.level2_weight);
  return text;
}

CalibrationFile CalibrationFile::load(const std::string& path) {
  YamlSection root = YamlSection::load_file(path);
  CalibrationFile out;
  out.path = path;
  YamlSection optics = root.section("optics", true);
  const bool says_breathing = optics.has("breathing");
  out.optics = OpticsParams::from_yaml(optics);
  if (says_breathing) out.breathing = out.optics.breathing;
  for (YamlSection& s : root.sections("focus_response")) out.responses.push_back(read_response(s));
  root.finish();
  return out;
}

const FocusResponse* CalibrationFile::response_for(const FocusMeasureParams& focus) const {
  for (const FocusResponse& r : responses)
    if (same_measure(r.focus, focus)) return &r;
  return nullptr;
}

const FocusResponse* CalibrationFile::response_for_level(int first_level) const {
  for (const FocusResponse& r : responses)
    if (r.focus.first_level == first_level) return &r;
  return nullptr;
}

OpticsParams CalibrationFile::optics_for(const std::optional<OpticsParams>& recorded,
                                         const std::string& recorded_where) const {
  OpticsParams out = optics;
  if (!recorded) return out;
  if (breathing && *breathing != recorded->breathing) {
    const auto on_off = [](bool b) { return std::string(b ? "on" : "off"); };
    throw InputError(path + ": optics: breathing: " + on_off(*breathing) + ", but " + recorded_where + " say " +
                     on_off(recorded->breathing) +
                     ": the sweep's frames breathe or not; correct the file that is wrong (breathing: on|off)");
  }
  out.breathing = recorded->breathing;
  // The optical axis: the file's when it places one (a refinement of where it is), else the recording's.
  if (!out.optical_center_px) out.optical_center_px = recorded->optical_center_px;
  return out;
}

std::vector<double> calibrated_distances(const std::vector<double>& distances_m, const OpticsParams& recorded,
                                         const OpticsParams& calibrated) {
  const TwoLensOptics from(recorded), to(calibrated);
  std::vector<double> out;
  for (double d : distances_m) out.push_back(to.plane_for_focal_power_m(from.focal_power_dpt(d)));
  return out;
}

std::string CalibrationFile::response_settings() const {
  std::string out;
  for (const FocusResponse& r : responses) out += (out.empty() ? "" : "; ") + focus_settings_text(r.focus);
  return out.empty() ? "none" : out;
}

std::string calibration_yaml(const OpticsParams& optics, const std::vector<FocusResponse>& responses) {
  YAML::Emitter y;
  y << YAML::BeginMap << YAML::Key << "optics" << YAML::Value;
  optics.write_yaml(y);
  y.SetDoublePrecision(6);  // the tables: far below their uncertainty; the optics above at full precision
  if (!responses.empty()) {
    y << YAML::Key << "focus_response" << YAML::Value << YAML::BeginSeq;
    for (const FocusResponse& r : responses) {
      y << YAML::BeginMap;
      y << YAML::Key << "focus" << YAML::Value;
      write_focus(y, r.focus);
      y << YAML::Key << "cells" << YAML::Value << r.cells;
      y << YAML::Key << "samples" << YAML::Value << r.samples;
      y << YAML::Key << "rms_residual" << YAML::Value << r.rms_residual;
      y << YAML::Key << "half_width_px" << YAML::Value << r.table()->half_width_px();
      write_list(y, "sigma_px", r.sigma_px);
      write_list(y, "response", r.response);
      write_list(y, "uncertainty", r.uncertainty);
      y << YAML::EndMap;
    }
    y << YAML::EndSeq;
  }
  y << YAML::EndMap;
  return std::string(y.c_str()) + "\n";
}

}  // namespace focusdepth
