#pragma once
// focus_measure's pure core: one worker's frame → focus-measure step, with the counters its WorkerStatus and
// ServiceHealth report. Malformed frames are rejected here (decode_frame's checks), counted, and remembered as the
// last error; nothing is produced for them.
#include <cstdint>
#include <memory>
#include <optional>
#include <string>

#include <opencv2/core.hpp>

#include "config/yaml_section.hpp"
#include "focus/focus_measure.hpp"

namespace focusdepth {

struct FocusWorkerConfig {
  int queue_capacity = 16;         // frames held between DDS and the operator; a full queue holds DDS back
  double status_period_s = 0.2;    // WorkerStatus at least this often (and after every frame)
  double health_period_s = 1.0;    // ServiceHealth heartbeat
  // The `focus_measure:` section; calls finish().
  static FocusWorkerConfig from_yaml(YamlSection& section);
};

// The worker's focus measure from a deployment: its `focus:` block, with `first_level: auto` resolved for the sweep
// the deployment's acquisition runs (sweep_focus_level.hpp: the plan's `sweep:` block through its `optics:`, as
// acquisition reads them). A sparse plan gets the coarser level and, when the block gives no window, the smallest
// window those levels take (a given window too small for them is a ConfigError naming it). In continuous mode
// (acquisition.mode) the frames are not the plan's planes, so auto is level 1. `why` says what auto chose and why
// ("" without auto), for the worker's ready line.
struct FocusSetup {
  FocusMeasureParams params;
  std::string why;
  static FocusSetup from_deployment(YamlSection& deployment);
};

struct FocusWorkerCounters {
  std::uint64_t received = 0;
  std::uint64_t processed = 0;
  std::uint64_t errors = 0;  // rejected, and lost
  std::uint64_t lost = 0;    // sent to this worker but never received (count_lost)
  std::string last_error;
};

class FocusWorkerCore {
 public:
  explicit FocusWorkerCore(const FocusMeasureParams& params);

  // The focus measure of one decoded frame into `fm` (CV_32F, reused between calls): nullopt when done, else the
  // error message (counted) when the operator rejects the frame (smaller than the window, non-finite pixels…).
  // `label` names the frame in that message ("sweep 3 plane 7").
  std::optional<std::string> process(const cv::Mat& frame, const std::string& label, cv::Mat& fm);

  // A frame rejected before it reached process() (its bytes did not decode: size ≠ width×height×bytes per pixel,
  // zero size, unknown encoding…). Counted as received and as an error.
  void count_error(const std::string& message);
  // `n` frames sent to this worker that it never received (a gap in the zero-copy serials): errors, not received,
  // so that processed + errors still counts every frame the source sent.
  void count_lost(std::uint64_t n, const std::string& message);

  // The size of the map process() makes of a frame of this size (a caller may hand it a buffer of that size).
  cv::Size output_size(cv::Size frame) const { return measure_->output_size(frame); }
  const FocusWorkerCounters& counters() const { return counters_; }
  const FocusMeasureParams& params() const { return params_; }
  int stride() const { return params_.stride; }

 private:
  FocusMeasureParams params_;
  std::unique_ptr<FocusMeasure> measure_;
  FocusWorkerCounters counters_;
};

}  // namespace focusdepth
