#pragma once
// The experiments of `focusdepth eval`: each renders (or loads) one sweep, runs the streaming depth estimate on it and
// measures the result against ground truth. Each call is self-contained (its own renderer, focus measure and
// accumulator), so calls may run on several threads at once.
#include <optional>
#include <string>
#include <vector>

#include "focusdepth/eval/eval_metrics.hpp"
#include "optics/focal_sweep_plan.hpp"
#include "optics/two_lens_optics.hpp"
#include "sim/defocus_psf.hpp"
#include "sim/scene.hpp"
#include "offline/sweep_depth.hpp"

namespace focusdepth {

// What `focusdepth eval --psf / --optics / --breathing` change in the simulated scenes: each stays the scene's own
// unless given. Estimating with a PSF or optics the scene files were not written for is how the tables show whether
// an estimator holds beyond the simulator it was developed on.
struct SimulatorOverrides {
  std::optional<DefocusPsf> psf;
  std::optional<OpticsParams> optics;
  std::optional<bool> breathing;
  void apply(Scene& scene) const;
};
// "psf pillbox, optics f1 25.2 mm D1 49 mm D2 100 mm R 2.5 mm pitch 4.8 um floor 0.6 px, breathing off"
std::string describe_simulator(const Scene& scene);
// --psf's value: gaussian | pillbox | pillbox_gaussian | measured:FILE (the table of defocus_psf.hpp). InputError
// naming the choices, or the table's ConfigError.
DefocusPsf parse_psf_option(const std::string& value);
// An optics YAML file whose top level is the optics block (the keys of OpticsParams). ConfigError on bad content.
OpticsParams load_optics_file(const std::string& path);

// Renders `scene` (its optics, else the defaults) along `plan` and estimates depth; also returns the GT depth.
struct SimulatedRun {
  SweepDepth result;
  cv::Mat gt_depth;  // CV_32F metres, NaN where no surface
  TwoLensOptics optics;
};
SimulatedRun run_simulated_sweep(const Scene& scene, const FocalSweepPlan& plan, const SweepDepthOptions& options,
                                 std::uint64_t seed);

// Thesis Appendix B: the target layer moved to `distance_m`; statistics over the pixels where the GT is the target.
struct TargetDistanceResult {
  double distance_m = 0;
  RoiStats stats;
  DepthOfField depth_of_field{0, 0};
};
TargetDistanceResult run_target_at_distance(Scene scene, std::size_t target_layer, double distance_m,
                                            const FocalSweepPlan& plan, const SweepDepthOptions& options,
                                            std::uint64_t seed);

// Thesis Table 3.1: statistics for each object whose GT distance is one of `object_distances_m`.
std::vector<RoiStats> object_stats(const SimulatedRun& run, const std::vector<double>& object_distances_m);

// One HCI14 scene folder (sweep.yaml, gt_index.tiff): agreement of the depth (frame-index units) with the GT index,
// at the GT's resolution, with and without the Heisenberg rejection.
struct Hci14Result {
  std::string scene;
  Agreement full;         // threshold none: every pixel
  Agreement thresholded;  // with the given threshold (its coverage says how many pixels kept a depth)
};
Hci14Result run_hci14_scene(const std::string& scene_dir, const SweepDepthOptions& options,
                            const DepthThreshold& rejection);

// The same for several rejections from one pass over the frames (auto among them): kept[i] is rejections[i]'s.
struct Hci14Rejections {
  std::string scene;
  Agreement full;
  std::vector<Agreement> kept;
};
// options.filter (depth_filter.hpp) runs on every map, the full-coverage one and each rejection's.
Hci14Rejections run_hci14_scene_rejections(const std::string& scene_dir, const SweepDepthOptions& options,
                                           const std::vector<DepthThreshold>& rejections);
// The same for several post-filters, still from one pass over the frames: result[f] is filters[f]'s.
std::vector<Hci14Rejections> run_hci14_scene_filters(const std::string& scene_dir, const SweepDepthOptions& options,
                                                     const std::vector<DepthThreshold>& rejections,
                                                     const std::vector<DepthFilter>& filters);

// The HCI14 scene folders under `root` (those with a sweep.yaml), sorted by name.
std::vector<std::string> hci14_scene_dirs(const std::string& root);

}  // namespace focusdepth
