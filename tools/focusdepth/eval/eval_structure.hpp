#pragma once
// The real-structure scene of `focusdepth eval --structure`: a measured dense depth with its own photograph, not
// planes. Middlebury's "Aloe" (a plant before a textured background: leaves at many depths, thin stems, occlusion
// edges), as Debian's opencv-doc ships it: the left view aloeL.jpg and its structured-light ground-truth disparity
// aloeGT.png. Why this one: the depth and the photograph are of the same real scene, and it is a Debian package, so
// the scene is built at run time from installed files (nothing copied into the repository, nothing downloaded).
#include <opencv2/core.hpp>

#include <cstdio>
#include <string>
#include <vector>

#include "focusdepth/eval/eval_experiments.hpp"
#include "sim/scene.hpp"

namespace focusdepth {

inline constexpr const char* kStructurePhoto = "/usr/share/doc/opencv-doc/examples/data/aloeL.jpg";
inline constexpr const char* kStructureDisparity = "/usr/share/doc/opencv-doc/examples/data/aloeGT.png";
// The range: the structure rescaled to 1.2-4 m (inverse depth is affine in disparity, as Z = f·B/d).
inline constexpr double kStructureNearM = 1.2, kStructureFarM = 4.0;

struct StructureScene {
  Scene scene;    // a depth-map scene (kind 2) of `width` px; its holes filled so that they render as surfaces
  cv::Mat truth;  // CV_32F metres, NaN where the disparity is unknown (occluded or unmatched): not compared
};
// The photograph and the disparity (8-bit, 0 = unknown) resized to `width` px wide; the largest disparity at
// near_m, the smallest at far_m, linear in inverse depth between. InputError naming the file if one is unreadable,
// of different sizes or without any known disparity.
StructureScene make_structure_scene(const std::string& photo, const std::string& disparity, int width,
                                    double near_m = kStructureNearM, double far_m = kStructureFarM);

struct StructureResult {
  std::string label;        // "heisenberg 191 planes, auto"
  double compared = 0;      // pixels with a known truth / all pixels
  double coverage = 0;      // kept / compared pixels
  double mean_abs_rel = 0;  // mean |depth − truth| / truth over the kept ones (NaN if none)
  double median_abs_rel = 0;
  double seconds = 0;
};
// Renders `s` along `plan` with `options` (noise seed `seed`) and compares the depth with the truth per pixel.
StructureResult run_structure_scene(const StructureScene& s, const FocalSweepPlan& plan,
                                    const SweepDepthOptions& options, std::uint64_t seed);

// The table: each row beside the target (≤ 10 % at ≥ 70 % coverage). Returns how many rows meet it.
int print_structure_table(std::FILE* out, const std::string& simulator, const std::vector<StructureResult>& rows);

}  // namespace focusdepth
