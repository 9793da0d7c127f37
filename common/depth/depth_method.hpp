#pragma once
// Which estimator turns a sweep's focus curves into depth:
//   heisenberg  argmax + Heisenberg uncertainty (§3.2.1), HeisenbergAccumulator: for dense sweeps;
//   model       per-pixel fit of the focus-curve model (§3.3.4), ModelFitAccumulator: needs distances and optics;
//   gauss       closed-form weighted log-parabola over all frames, GaussAccumulator: needs distances.
// The default depends on the frame count: below kModelDefaultBelowPlanes planes the plane spacing is wider than the
// focus response, so the argmax's quantisation dominates and the model wins (measured with `focusdepth eval
// --method`, docs/decisions.md); with dense sweeps Heisenberg is as accurate and far cheaper. A sweep without
// focus distances or optics can only run Heisenberg (in frame-index units), so that is its default; asking for
// model or gauss explicitly on such a sweep is an error, never a silently different method.
#include <optional>
#include <string>

#include "config/config_error.hpp"

namespace focusdepth {

enum class DepthMethod { heisenberg, model, gauss };

inline constexpr int kModelDefaultBelowPlanes = 60;

inline DepthMethod default_depth_method(int num_planes, bool has_distances, bool has_optics) {
  const bool model_can_run = has_distances && has_optics && num_planes >= 5;
  return model_can_run && num_planes < kModelDefaultBelowPlanes ? DepthMethod::model : DepthMethod::heisenberg;
}

// The method a sweep runs: the one asked for (configuration or --method), else (auto) the default above. The one rule
// for `focusdepth depth/eval` and the depth_fit service.
inline DepthMethod choose_depth_method(std::optional<DepthMethod> requested, int num_planes, bool has_distances,
                                       bool has_optics) {
  return requested.value_or(default_depth_method(num_planes, has_distances, has_optics));
}

// Why `method` cannot run on a sweep of num_planes planes with / without distances and optics; empty when it can.
// (model fits 4 parameters per cell, FocusCurveFitter::kParameters, so it needs at least 5 planes.)
inline std::optional<std::string> depth_method_unusable(DepthMethod method, int num_planes, bool has_distances,
                                                        bool has_optics) {
  if (method == DepthMethod::heisenberg) return std::nullopt;
  const std::string name = method == DepthMethod::model ? "model" : "gauss";
  if (!has_distances) return "the " + name + " method needs the focus distance of every frame; this sweep has none";
  if (method == DepthMethod::gauss) {
    if (num_planes < 3) return "the gauss method needs at least 3 frames; this sweep has " + std::to_string(num_planes);
    return std::nullopt;
  }
  if (!has_optics) return std::string("the model method needs the camera's optics; none are configured");
  if (num_planes < 5) {
    return "the model method needs at least 5 frames (it fits 4 parameters per pixel); this sweep has " +
           std::to_string(num_planes);
  }
  return std::nullopt;
}

inline DepthMethod parse_depth_method(const std::string& name) {
  if (name == "heisenberg") return DepthMethod::heisenberg;
  if (name == "model") return DepthMethod::model;
  if (name == "gauss") return DepthMethod::gauss;
  throw InputError("depth method '" + name + "' is not one of heisenberg, model, gauss");
}

inline std::string depth_method_name(DepthMethod m) {
  switch (m) {
    case DepthMethod::heisenberg: return "heisenberg";
    case DepthMethod::model: return "model";
    case DepthMethod::gauss: return "gauss";
  }
  return "heisenberg";
}

}  // namespace focusdepth
