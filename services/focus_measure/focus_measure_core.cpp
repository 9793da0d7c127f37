#include "focus_measure_core.hpp"

#include "config/config_error.hpp"

namespace focusdepth {

FocusWorkerConfig FocusWorkerConfig::from_yaml(YamlSection& s) {
  FocusWorkerConfig c;
  c.queue_capacity = s.get<int>("queue_capacity", c.queue_capacity, {1, 1024});
  c.status_period_s = s.get<double>("status_period_s", c.status_period_s, {0.01, 60.0});
  c.health_period_s = s.get<double>("health_period_s", c.health_period_s, {0.05, 60.0});
  s.finish();
  return c;
}

FocusWorkerCore::FocusWorkerCore(const FocusMeasureParams& params)
    : params_(params), measure_(make_focus_measure(params)) {}

void FocusWorkerCore::count_error(const std::string& message) {
  ++counters_.received;
  ++counters_.errors;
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
