#include "focus_measure/focus_measure_core.hpp"

#include <iomanip>
#include <sstream>

#include "config/config_error.hpp"
#include "depth/sweep_focus_level.hpp"
#include "optics/focal_sweep_plan.hpp"
#include "optics/optics_params.hpp"

namespace focusdepth {

FocusWorkerConfig FocusWorkerConfig::from_yaml(YamlSection& s) {
  FocusWorkerConfig c;
  c.queue_capacity = s.get<int>("queue_capacity", c.queue_capacity, {1, 1024});
  c.status_period_s = s.get<double>("status_period_s", c.status_period_s, {0.01, 60.0});
  c.health_period_s = s.get<double>("health_period_s", c.health_period_s, {0.05, 60.0});
  s.finish();
  return c;
}

FocusSetup FocusSetup::from_deployment(YamlSection& deployment) {
  YamlSection focus = deployment.section("focus");
  const bool window_given = focus.has("window");
  FocusSetup setup{FocusMeasureParams::from_yaml(focus), ""};
  FocusMeasureParams& p = setup.params;
  if (!p.first_level_auto) return setup;
  p.first_level_auto = false;
  YamlSection acquisition = deployment.section("acquisition");
  const YAML::Node mode = acquisition.node()["mode"];
  if (mode && mode.IsScalar() && mode.Scalar() == "continuous") {
    setup.why = "first_level auto: 1 (continuous sweep: the frames are not the plan's planes)";
    return setup;
  }
  YamlSection optics_section = deployment.section("optics");
  const TwoLensOptics optics(OpticsParams::from_yaml(optics_section));
  YamlSection sweep = deployment.section("sweep");
  const std::vector<double> planes = FocalSweepPlan::from_yaml(sweep, optics).distances_m();
  const double gap_px = median_plane_gap_px(BlurProfile::from_optics(optics), planes);
  p.first_level = focus_first_level_for_gap(gap_px);
  std::ostringstream why;
  why << "first_level auto: " << p.first_level << " (" << planes.size() << " planes, median gap " << std::fixed
      << std::setprecision(1) << gap_px << " px of blur)";
  setup.why = why.str();
  if (p.window < p.min_vwc_window()) {
    if (window_given) {
      focus.fail("window", std::to_string(p.window) + " is too small for the levels " + setup.why +
                               " chose; give at least " + std::to_string(p.min_vwc_window()));
    }
    p.window = p.min_vwc_window();
    setup.why += ", window " + std::to_string(p.window);
  }
  p.validate();
  return setup;
}

FocusWorkerCore::FocusWorkerCore(const FocusMeasureParams& params)
    : params_(params), measure_(make_focus_measure(params)) {}

void FocusWorkerCore::count_error(const std::string& message) {
  ++counters_.received;
  ++counters_.errors;
  counters_.last_error = message;
}

void FocusWorkerCore::count_lost(std::uint64_t n, const std::string& message) {
  counters_.lost += n;
  counters_.errors += n;
  counters_.last_error = message;
}

std::optional<std::string> FocusWorkerCore::process(const cv::Mat& frame, const std::string& label, cv::Mat& fm) {
  ++counters_.received;
  try {
    measure_->compute(frame, fm);
  } catch (const InputError& e) {
    ++counters_.errors;
    counters_.last_error = label + ": " + e.what();
    return counters_.last_error;
  }
  ++counters_.processed;
  return std::nullopt;
}

}  // namespace focusdepth
