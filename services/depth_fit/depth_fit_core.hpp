#pragma once
// depth_fit's pure core: sweep bookkeeping around the depth estimator chosen per sweep (depth_method.hpp). Sweeps are kept apart by id
// (several can be in flight), measures may arrive in any order and even before their SweepInfo, and a sweep that
// does not complete within its timeout is finished as incomplete with its missing planes — never passed off as
// complete. The clock is injected, so timeouts are tested without sleeping.
#include <chrono>
#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "calibration/calibration_file.hpp"
#include "config/yaml_section.hpp"
#include "depth/depth_estimator.hpp"
#include "depth/depth_map.hpp"
#include "depth/depth_method.hpp"
#include "depth/depth_threshold.hpp"
#include "depth/model/focus_curve_fitter.hpp"
#include "optics/optics_params.hpp"

namespace focusdepth {

// The largest sweep SweepInfo and FocusMeasure can describe: 256 planes of 307200 float values (640×480 at stride
// 1), 300 MiB of maps if an estimator holds them all.
inline constexpr int kMaxSweepPlanes = 256;
inline constexpr std::size_t kLargestSweepBytes = std::size_t{kMaxSweepPlanes} * 307200 * sizeof(float);

struct DepthFitConfig {
  // The estimator: empty = auto, choose_depth_method per sweep (model below 60 planes when the SweepInfo has
  // distances, else heisenberg). An explicit model or gauss on a sweep it cannot run on (no distances, too few
  // planes) is not replaced by another method: that sweep is refused (counted, reported, no DepthMap).
  std::optional<DepthMethod> method;
  FocusCurveFitOptions model;               // the `model:` block of the section (model method only)
  std::optional<OpticsParams> optics;       // the deployment's optics (acquisition's); model needs them
  // `calibration_file:` (a `focusdepth calibrate` file, relative to the configuration file): its optics replace
  // `optics` for the estimate (the SweepInfo's distances, computed by acquisition with the deployment's optics,
  // are converted to the calibrated planes), and the model fits its measured focus response for the sweep's first
  // wavelet level (sweep_focus_level.hpp, as the focus workers' `first_level: auto`). The focus breathing stays the
  // deployment's unless the file says (CalibrationFile::optics_for); the two differing is a ConfigError at start.
  std::shared_ptr<const CalibrationFile> calibration;
  DepthThreshold threshold;  // Heisenberg rejection; none here (tests, benches), auto when read from YAML
  bool refine = true;                       // sub-plane peak refinement
  // Threads the Heisenberg method's finish runs on (HeisenbergAccumulator::set_threads; the model's are
  // model.threads): the map stands between a sweep's last frame and its DepthMap. The same map for any count.
  int threads = 2;
  // With a threshold, cells peaking at the first or last plane are rejected too (end_peaks.hpp), as by
  // `focusdepth depth`: their curve is cut off by the sweep.
  bool reject_end_peaks = true;
  double sweep_timeout_s = 2.0;             // from the sweep's first sign of life to giving up on missing planes
  int max_sweeps_in_flight = 4;             // more → the oldest is finished incomplete
  int max_pending_measures = 256;           // measures held while their SweepInfo has not arrived
  // Memory budgets for the focus maps held: those an estimator keeps until its sweep finishes (a model fit keeps
  // every map; Heisenberg and gauss fold maps in plane order and hold those after a missing plane) and the measures
  // waiting for their SweepInfo. Per sweep (`max_sweep_mb`) and over all sweeps (`max_held_mb`); defaults: the
  // largest legal sweep, and two of them. A measure that would pass either is refused (measures_over_budget); its
  // sweep goes on and finishes with what it has. Without them 16 sweeps × 255 planes with plane 1 withheld held 4.9 GB.
  std::size_t max_sweep_bytes = kLargestSweepBytes;
  std::size_t max_held_bytes = 2 * kLargestSweepBytes;
  // A SweepInfo with more planes is refused: the deployment's plan (from_deployment: its sweep's plane count in
  // stepped mode, 256 in continuous mode), or `max_planes`.
  int max_planes = kMaxSweepPlanes;
  std::string png_dir;                      // colour depth maps written here when not empty
  double health_period_s = 1.0;
  // The `depth_fit:` section (method auto|heisenberg|model|gauss, threshold, ..., an optional `model:` block as
  // FocusCurveFitOptions::from_yaml reads it); calls finish(). optics: the deployment's `optics:` block, as the
  // acquisition that computed the sweeps' distances read it.
  static DepthFitConfig from_yaml(YamlSection& section, std::optional<OpticsParams> optics = std::nullopt);
  // The service's configuration from its deployment: the `depth_fit:` section, the `optics:` acquisition computes
  // distances with, max_planes from the `sweep:` plan (unless the section gives it), and a check that
  // sweep_timeout_s leaves time for a lost worker's frames to be resent (acquisition.worker_timeout_ms +
  // kResendMarginS), else resent frames arrive after their sweep was given up: ConfigError naming both keys.
  static constexpr double kResendMarginS = 1.0;
  static DepthFitConfig from_deployment(YamlSection& deployment);
};

// What depth_fit needs of a SweepInfo.
struct SweepPlanInfo {
  std::uint32_t sweep_id = 0;
  int plane_count = 0;
  std::vector<double> distance_m;  // plane order, empty or plane_count long
};

// What depth_fit needs of a FocusMeasure sample.
struct PlaneMeasure {
  std::uint32_t sweep_id = 0;
  int plane_index = 0;             // 1-based
  cv::Mat fm;                      // CV_32F
  std::uint64_t frame_stamp_ns = 0;
  int stride = 1;  // full-resolution pixels per cell (places the optical centre for breathing)
};

struct SweepResult {
  std::uint32_t sweep_id = 0;
  DepthMap map;
  bool complete = false;
  std::vector<int> missing_planes;
  int frames_used = 0;
  int frames_expected = 0;
  std::uint64_t first_frame_stamp_ns = 0;  // earliest frame stamp seen (system clock), for latency
  std::uint64_t last_frame_stamp_ns = 0;   // latest frame stamp seen
  std::string reason;                      // why it ended: "complete", "timeout", "evicted"
  DepthMethod method = DepthMethod::heisenberg;  // the estimator that made `map`
  std::string error;                       // not empty: the estimator could not finish (map empty), e.g. a model
                                           // fit of an incomplete sweep with fewer than 5 planes
  // The map buffers the estimator kept (a model fit's, handed over by on_measure(PlaneMeasure&&)), for the caller
  // to receive the next measures into: no allocation per frame once warm. Dropped with the result otherwise.
  std::vector<cv::Mat> spare_maps;
};

struct DepthFitCounters {
  std::uint64_t measures = 0;     // accepted into a sweep
  std::uint64_t sweeps_complete = 0;
  std::uint64_t sweeps_incomplete = 0;
  std::uint64_t errors = 0;       // rejected samples (each also throws InputError from its call)
  std::uint64_t sweeps_refused = 0;   // SweepInfo the configured method cannot run on (also counted in errors)
  std::uint64_t measures_dropped = 0; // measures of refused sweeps
  std::uint64_t finish_errors = 0;    // sweeps whose estimator could not finish (SweepResult::error)
  std::uint64_t measures_over_budget = 0;  // refused: their maps would pass max_sweep_bytes or max_held_bytes
  std::uint64_t sweeps_by_method[3] = {0, 0, 0};  // finished with a map, by DepthMethod
};

class DepthFitCore {
 public:
  using Clock = std::chrono::steady_clock;
  explicit DepthFitCore(DepthFitConfig config);

  // Starts (or completes the plan of) a sweep and chooses its method. May finish it at once if all its measures were
  // pending. Throws InputError for a bad plan (zero or too many planes, distance count mismatch, repeated id of a live
  // sweep), and for a plan the configured method cannot run on: that sweep is then refused — its held measures and
  // any later ones are dropped (measures_dropped), it is never published.
  std::vector<SweepResult> on_sweep_info(const SweepPlanInfo& info, Clock::time_point now);

  // Adds one plane's measure; returns the sweep's result when this measure completes it. Throws InputError (and
  // counts it) for a plane outside the plan, a repeated plane, a size differing from the sweep's first measure, an
  // empty or non-CV_32F map, or a measure of a sweep already finished.
  std::vector<SweepResult> on_measure(const PlaneMeasure& m, Clock::time_point now);
  // The same, taking m.fm's buffer instead of a copy when nothing else refers to it: a model fit keeps it until its
  // sweep finishes, then hands it back in SweepResult::spare_maps.
  std::vector<SweepResult> on_measure(PlaneMeasure&& m, Clock::time_point now);

  // Finishes every sweep whose timeout has passed, as incomplete.
  std::vector<SweepResult> on_timer(Clock::time_point now);

  // Finishes everything in flight (shutdown), as incomplete.
  std::vector<SweepResult> flush();

  std::size_t sweeps_in_flight() const { return sweeps_.size(); }
  std::size_t held_bytes() const { return held_total_; }  // the maps held now, as the budgets count them
  const DepthFitCounters& counters() const { return counters_; }
  const DepthFitConfig& config() const { return config_; }

 private:
  struct Sweep {
    std::optional<SweepPlanInfo> plan;
    std::vector<PlaneMeasure> pending;               // held until the plan (and so the accumulator) exists
    DepthMethod method = DepthMethod::heisenberg;    // chosen when the plan arrives
    std::unique_ptr<DepthEstimator> acc;
    cv::Size fm_size;
    std::vector<bool> received;
    Clock::time_point deadline;
    std::uint64_t first_stamp = 0, last_stamp = 0;
    int frames = 0;
    int folded = 0;                 // planes 1..folded all received: what an in-order estimator no longer holds
    std::size_t held_bytes = 0;     // maps the estimator holds plus the pending ones (the budgets' count)
  };

  [[noreturn]] void reject(const std::string& message);
  // m.fm is handed to the estimator (DepthEstimator::add), which copies it unless nothing else refers to it.
  void accept(Sweep& s, PlaneMeasure&& m);
  // config_.calibration for one sweep's estimator: its optics and planes, and the model's measured response.
  void calibrate(DepthMethod method, std::optional<OpticsParams>& optics, std::vector<double>& distances,
                 FocusCurveFitOptions& model) const;
  // Throws (counted, naming m's sweep and plane) when holding `bytes` for sweep `s` instead of what it holds now
  // would pass a budget.
  void check_budget(const Sweep& s, std::size_t bytes, const PlaneMeasure& m);
  SweepResult finish_sweep(std::uint32_t id, const std::string& reason);
  void evict_if_full(std::vector<SweepResult>& out);
  bool recently_finished(std::uint32_t id) const;
  bool refused(std::uint32_t id) const;

  DepthFitConfig config_;
  std::map<std::uint32_t, Sweep> sweeps_;
  std::vector<std::uint32_t> finished_;               // ring of recent ids, to reject late measures
  std::vector<std::uint32_t> refused_;                // ring of refused sweeps' ids, whose measures are dropped
  std::size_t pending_total_ = 0;
  std::size_t held_total_ = 0;                        // Σ Sweep::held_bytes
  DepthFitCounters counters_;
};

}  // namespace focusdepth
