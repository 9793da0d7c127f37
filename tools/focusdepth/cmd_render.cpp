// focusdepth render SCENE.yaml -o DIR: a simulated focal sweep as frames + sweep.yaml + ground truth.
#include <opencv2/core/utility.hpp>

#include <cstdio>
#include <iostream>

#include "focusdepth/command.hpp"
#include "program/command_line.hpp"
#include "io/atomic_output.hpp"
#include "io/sweep_manifest.hpp"
#include "optics/focal_sweep_plan.hpp"
#include "program/progress.hpp"
#include "sim/scene.hpp"
#include "sim/sweep_renderer.hpp"
#include "focusdepth/sweep_plan_options.hpp"

namespace focusdepth {
namespace {

const char* const kUsage =
    "usage: focusdepth render SCENE.yaml -o DIR [options]\n"
    "Renders a focal sweep of SCENE.yaml through the two-lens optics (the scene's optics block, else the defaults):\n"
    "DIR/frame_001.png ... (8-bit grey), DIR/sweep.yaml (focus distances and the optics block) and DIR/gt_depth.tiff\n"
    "(float32 metres, NaN = no surface; with the scene's breathing in the first frame's geometry, as `focusdepth\n"
    "depth` outputs it). DIR appears whole or not at all. Progress on stderr on a terminal only\n"
    "(FOCUSDEPTH_PROGRESS=1 forces it on, 0 off).\n\n"
    "options:\n"
    "  -o DIR                                    output folder (required)\n";

int run(const std::vector<std::string>& args) {
  std::vector<OptionSpec> specs = sweep_plan_option_specs();
  specs.push_back({"-o", true});
  specs.push_back({"--seed", true});
  specs.push_back({"--time", true});
  const CommandLine cl(args, specs);
  cl.expect_positional(1, "SCENE.yaml");
  const std::string out_dir = cl.required("-o");
  const std::uint64_t seed = cl.uint64_value("--seed", 1);
  const double time_s = cl.double_value("--time", 0.0, 0.0, 3600.0);

  const SweepRenderer renderer(Scene::load(cl.positional()[0]));
  const FocalSweepPlan plan = sweep_plan_from(cl, renderer.optics());

  AtomicOutputDir out(out_dir);
  SweepManifest manifest;
  manifest.optics = renderer.optics().params();
  manifest.optics->breathing = renderer.scene().breathing;  // so `focusdepth depth` corrects what was rendered
  const int digits = plan.size() >= 1000 ? 4 : 3;
  for (const auto& p : plan.planes) {
    char name[32];
    std::snprintf(name, sizeof name, "frame_%0*d.png", digits, p.index);
    manifest.frames.push_back({name, p.index, p.distance_m});
  }
  // Frames render and encode in parallel: render() is const and stateless, each file is its own.
  for (const auto& f : manifest.frames) out.staged_path(f.file);  // register every name before the threads start
  ProgressDisplay progress("render: frames", plan.size());
  cv::parallel_for_(cv::Range(0, static_cast<int>(plan.size())), [&](const cv::Range& r) {
    for (int i = r.start; i < r.end; ++i) {
      const auto& p = plan.planes[static_cast<std::size_t>(i)];
      const cv::Mat frame = renderer.render(p.distance_m, frame_seed(seed, p.index), time_s);
      out.write_image(manifest.frames[static_cast<std::size_t>(i)].file, frame);
      progress.advance();
    }
  });
  progress.finish();
  manifest.save(out.staged_path("sweep.yaml"));
  // In the first frame's geometry, as `focusdepth depth` outputs a breathing sweep (the same without breathing).
  out.write_image("gt_depth.tiff", renderer.ground_truth_depth(
                                       time_s, renderer.optics().focal_power_dpt(plan.planes.front().distance_m)));
  out.commit();

  std::cout << "focusdepth render: " << plan.size() << " frames " << renderer.image_size().width << "×"
            << renderer.image_size().height << ", focus " << plan.planes.front().distance_m << "–"
            << plan.planes.back().distance_m << " m (" << describe(plan, cl) << "), seed " << seed << "\n"
            << "wrote " << out.dir() << "/{frame_*.png, sweep.yaml, gt_depth.tiff}\n";
  return 0;
}

const RegisterCommand kRegister{
    {"render", "render a simulated focal sweep of a scene (frames, sweep.yaml, gt_depth.tiff)",
     kUsage + std::string(kSweepPlanOptionsUsage) +
         "  --seed S                                  noise seed (default 1)\n"
         "  --time T                                  scene time in seconds, for moving layers (default 0)\n",
     run}};

}  // namespace
}  // namespace focusdepth
