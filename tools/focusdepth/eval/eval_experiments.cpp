#include "focusdepth/eval/eval_experiments.hpp"

#include <algorithm>
#include <filesystem>
#include <opencv2/imgproc.hpp>
#include <sstream>

#include "config/config_error.hpp"
#include "focusdepth/eval/eval_reliability.hpp"
#include "io/float_tiff.hpp"
#include "io/frame_io.hpp"
#include "io/sweep_manifest.hpp"
#include "sim/sweep_renderer.hpp"
#include "focusdepth/sweep_plan_options.hpp"

namespace fs = std::filesystem;

namespace focusdepth {
namespace {

// GT pixels within this many metres of a layer's distance belong to that layer (layers are metres apart).
constexpr double kLayerTolerance_m = 1e-4;

}  // namespace

void SimulatorOverrides::apply(Scene& scene) const {
  if (psf) scene.psf = *psf;
  if (optics) scene.optics = *optics;
  if (breathing) scene.breathing = *breathing;
}

std::string describe_simulator(const Scene& scene) {
  const OpticsParams o = scene.optics.value_or(OpticsParams{});
  std::ostringstream s;
  s << "psf " << psf_shape_name(scene.psf.shape) << ", optics f1 " << o.focal_length_mm << " mm D1 "
    << o.sensor_distance_mm << " mm D2 " << o.lens_separation_mm << " mm R " << o.aperture_radius_mm << " mm pitch "
    << o.pixel_pitch_um << " um floor " << o.blur_floor_px << " px, breathing " << (scene.breathing ? "on" : "off");
  return s.str();
}

DefocusPsf parse_psf_option(const std::string& value) {
  const std::string measured = "measured:";
  if (value.rfind(measured, 0) == 0) {
    const std::string file = value.substr(measured.size());
    if (file.empty()) throw InputError("--psf measured:FILE needs the profile table's file");
    return {PsfShape::measured, std::make_shared<const MeasuredPsf>(MeasuredPsf::load(file))};
  }
  if (value == "measured") throw InputError("--psf measured needs its table: measured:FILE");
  try {
    return {parse_psf_shape(value), nullptr};
  } catch (const std::invalid_argument& e) {
    throw InputError(std::string("--psf: ") + e.what() + " (measured as measured:FILE)");
  }
}

OpticsParams load_optics_file(const std::string& path) {
  YamlSection root = YamlSection::load_file(path);
  return OpticsParams::from_yaml(root);
}

SimulatedRun run_simulated_sweep(const Scene& scene, const FocalSweepPlan& plan, const SweepDepthOptions& options,
                                 std::uint64_t seed) {
  const SweepRenderer renderer(scene);
  SweepDepthOptions o = options;
  if (!o.optics) o.optics = renderer.optics().params();  // the simulated camera is known exactly
  o.optics->breathing = scene.breathing;  // the estimate corrects the breathing the frames are rendered with
  FrameSource frames;
  frames.load = [&](int plane) {
    const auto& p = plan.planes.at(static_cast<std::size_t>(plane - 1));
    return renderer.render(p.distance_m, frame_seed(seed, p.index));
  };
  frames.name = [&](int plane) { return scene.path + ": rendered plane " + std::to_string(plane); };
  // The truth in the outputs' geometry: the first plane's (the same as every frame's without breathing).
  std::optional<double> first_power;
  if (!plan.planes.empty()) first_power = renderer.optics().focal_power_dpt(plan.planes.front().distance_m);
  SimulatedRun run{estimate_sweep_depth(static_cast<int>(plan.size()), frames, plan.distances_m(), o),
                   renderer.ground_truth_depth(0.0, first_power), renderer.optics()};
  eval_reliability_table(o.method_for(static_cast<int>(plan.size()), true))
      .add(run.result.depth, run.result.confidence, run.gt_depth);
  return run;
}

TargetDistanceResult run_target_at_distance(Scene scene, std::size_t target_layer, double distance_m,
                                            const FocalSweepPlan& plan, const SweepDepthOptions& options,
                                            std::uint64_t seed) {
  scene.set_layer_distance(target_layer, distance_m);
  SweepDepthOptions o = options;
  o.all_in_focus = false;
  const SimulatedRun run = run_simulated_sweep(scene, plan, o, seed);
  TargetDistanceResult r;
  r.distance_m = distance_m;
  r.stats = roi_stats(run.result.depth, mask_where_equal(run.gt_depth, distance_m, kLayerTolerance_m), distance_m);
  r.depth_of_field = run.optics.depth_of_field(distance_m);
  return r;
}

std::vector<RoiStats> object_stats(const SimulatedRun& run, const std::vector<double>& object_distances_m) {
  std::vector<RoiStats> out;
  for (double d : object_distances_m)
    out.push_back(roi_stats(run.result.depth, mask_where_equal(run.gt_depth, d, kLayerTolerance_m), d));
  return out;
}

std::vector<Hci14Rejections> run_hci14_scene_filters(const std::string& scene_dir, const SweepDepthOptions& options,
                                                     const std::vector<DepthThreshold>& rejections,
                                                     const std::vector<DepthFilter>& filters) {
  const SweepManifest sweep = SweepManifest::load((fs::path(scene_dir) / "sweep.yaml").string());
  const cv::Mat gt = read_float_tiff((fs::path(scene_dir) / "gt_index.tiff").string());
  FrameSizeCheck sizes;
  FrameSource frames;
  frames.name = [&](int plane) { return sweep.frame_path(static_cast<std::size_t>(plane - 1)); };
  frames.load = [&](int plane) {
    cv::Mat f = load_frame_gray(frames.name(plane));
    sizes.check(f, frames.name(plane));
    return f;
  };
  // One pass over the frames, with the automatic rule (decided in the accumulator, where the curve is known): without
  // focus distances the depth is the refined peak index, so peak_index is the full-coverage map and the σ² rules
  // are applied to it afterwards; each filter then runs on every one of those maps, as `depth --filter` runs on
  // its output after the rejection.
  SweepDepthOptions o = options;
  o.threshold = DepthThreshold::parse("auto");
  o.reject_end_peaks = false;  // see below
  o.all_in_focus = false;
  o.filter = DepthFilter{};
  const SweepDepth run = estimate_sweep_depth(static_cast<int>(sweep.frames.size()), frames, {}, o);
  DepthMap full = run.grid;
  full.depth = run.grid.peak_index;
  const auto at_gt = [&](const cv::Mat& grid) {
    cv::Mat m = upsample_nearest(grid, run.frame_size, run.stride);
    if (m.size() != gt.size()) cv::resize(m, m, gt.size(), 0, 0, cv::INTER_NEAREST);
    return m;
  };
  // No end-peak rule here: gt_index is min-max normalised over the stack, so its nearest and farthest surfaces
  // are in focus exactly at the first and last frames.
  std::vector<cv::Mat> kept;
  for (const auto& r : rejections)
    kept.push_back(r.kind == DepthThreshold::Kind::automatic ? run.grid.depth
                                                             : rejected_depth(full, r, run.num_planes, false));
  const std::string scene = fs::path(scene_dir).filename().string();
  std::vector<Hci14Rejections> out;
  for (const auto& f : filters) {
    Hci14Rejections one{scene, agreement(at_gt(filter_depth(full.depth, f)), gt), {}};
    for (const auto& k : kept) one.kept.push_back(agreement(at_gt(filter_depth(k, f)), gt));
    out.push_back(std::move(one));
  }
  return out;
}

Hci14Rejections run_hci14_scene_rejections(const std::string& scene_dir, const SweepDepthOptions& options,
                                           const std::vector<DepthThreshold>& rejections) {
  return run_hci14_scene_filters(scene_dir, options, rejections, {options.filter}).front();
}

Hci14Result run_hci14_scene(const std::string& scene_dir, const SweepDepthOptions& options,
                            const DepthThreshold& rejection) {
  Hci14Rejections r = run_hci14_scene_rejections(scene_dir, options, {rejection});
  return {r.scene, r.full, r.kept.front()};
}

std::vector<std::string> hci14_scene_dirs(const std::string& root) {
  std::vector<std::string> out;
  for (const auto& e : fs::directory_iterator(root))
    if (e.is_directory() && fs::exists(e.path() / "sweep.yaml")) out.push_back(e.path().string());
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace focusdepth
