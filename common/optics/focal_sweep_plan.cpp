#include "optics/focal_sweep_plan.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

namespace focusdepth {
namespace {

// More planes than this is a configuration mistake (a sweep of 0.5–10 m at 1 mm steps is 9501).
constexpr std::size_t kMaxPlanes = 20000;

void check_range(double near_m, double far_m) {
  if (!(near_m > 0.0) || !std::isfinite(near_m))
    throw std::invalid_argument("FocalSweepPlan: near_m must be a positive finite distance");
  if (!(far_m > near_m) || !std::isfinite(far_m))
    throw std::invalid_argument("FocalSweepPlan: far_m must be finite and greater than near_m");
}

FocalSweepPlan from_distances(const TwoLensOptics& optics, const std::vector<double>& distances) {
  FocalSweepPlan plan;
  plan.planes.reserve(distances.size());
  for (std::size_t k = 0; k < distances.size(); ++k)
    plan.planes.push_back({static_cast<int>(k + 1), distances[k], optics.focal_power_dpt(distances[k])});
  return plan;
}

}  // namespace

FocalSweepPlan FocalSweepPlan::uniform_distance(const TwoLensOptics& optics, double near_m, double far_m,
                                                double step_m) {
  check_range(near_m, far_m);
  if (!(step_m > 0.0)) throw std::invalid_argument("FocalSweepPlan: step_m must be > 0");
  // The small tolerance keeps far itself when (far − near)/step is an integer up to rounding.
  const double steps = std::floor((far_m - near_m) / step_m + 1e-9);
  if (steps + 1 > static_cast<double>(kMaxPlanes))
    throw std::invalid_argument("FocalSweepPlan: step_m gives more than " + std::to_string(kMaxPlanes) + " planes");
  std::vector<double> d;
  for (int k = 0; k <= static_cast<int>(steps); ++k) d.push_back(near_m + k * step_m);
  return from_distances(optics, d);
}

FocalSweepPlan FocalSweepPlan::uniform_diopters(const TwoLensOptics& optics, double near_m, double far_m, int count) {
  check_range(near_m, far_m);
  if (count < 2 || static_cast<std::size_t>(count) > kMaxPlanes)
    throw std::invalid_argument("FocalSweepPlan: count must be in [2, " + std::to_string(kMaxPlanes) + "]");
  const double p_near = 1.0 / near_m, p_far = 1.0 / far_m;
  std::vector<double> d;
  for (int k = 0; k < count; ++k) {
    const double p = p_near + (p_far - p_near) * k / (count - 1);
    d.push_back(k == 0 ? near_m : k == count - 1 ? far_m : 1.0 / p);
  }
  return from_distances(optics, d);
}

FocalSweepPlan FocalSweepPlan::depth_of_field_stepped(const TwoLensOptics& optics, double near_m, double far_m,
                                                      double blur_threshold_px) {
  check_range(near_m, far_m);
  // Previous far edge 1/i_k − Δfar equals the next near edge 1/i_{k+1} − Δnear (eq. 3.8), so the step in diopters is
  // Δfar − Δnear, the same for every plane.
  const double step_dpt =
      optics.depth_of_field_far_dpt(blur_threshold_px) - optics.depth_of_field_near_dpt(blur_threshold_px);
  const double p_far = 1.0 / far_m;
  std::vector<double> d{near_m};
  double p = 1.0 / near_m;
  while (true) {
    p -= step_dpt;
    if (p <= p_far * (1.0 + 1e-9)) {
      d.push_back(far_m);
      break;
    }
    d.push_back(1.0 / p);
    if (d.size() >= kMaxPlanes)
      throw std::invalid_argument("FocalSweepPlan: blur_threshold_px gives more than " +
                                  std::to_string(kMaxPlanes) + " planes");
  }
  return from_distances(optics, d);
}

FocalSweepPlan FocalSweepPlan::subsampled(int count) const {
  if (count < 2) throw std::invalid_argument("FocalSweepPlan::subsampled: count must be >= 2");
  if (static_cast<std::size_t>(count) >= planes.size()) return *this;
  FocalSweepPlan out;
  const std::size_t last = planes.size() - 1;
  for (int k = 0; k < count; ++k) {
    // Rounded even spread; strictly increasing because count <= size().
    const auto src = static_cast<std::size_t>(std::llround(static_cast<double>(k) * last / (count - 1)));
    FocalPlane p = planes[src];
    p.index = k + 1;
    out.planes.push_back(p);
  }
  return out;
}

FocalSweepPlan FocalSweepPlan::from_yaml(YamlSection& section, const TwoLensOptics& optics) {
  const std::string plan = section.choice("plan", {"uniform_distance", "uniform_diopters", "depth_of_field"},
                                          "depth_of_field");
  const double near_m = section.get<double>("near_m", 0.5, {1e-3, 1e4});
  const double far_m = section.get<double>("far_m", 10.0, {1e-3, 1e4});
  if (!(far_m > near_m)) {
    std::ostringstream m;
    m << "must be greater than near_m (" << near_m << "), got " << far_m;
    section.fail("far_m", m.str());
  }
  // Keys that belong to another plan are rejected rather than silently ignored.
  const auto only_for = [&](const char* key, const char* owner) {
    if (plan != owner && section.has(key)) section.fail(key, std::string("is only used with plan: ") + owner);
  };
  only_for("step_m", "uniform_distance");
  only_for("count", "uniform_diopters");
  only_for("blur_threshold_px", "depth_of_field");

  FocalSweepPlan result;
  if (plan == "uniform_distance") {
    const double step_m = section.get<double>("step_m", 0.05, {1e-3, 1e4});
    if ((far_m - near_m) / step_m + 1 > static_cast<double>(kMaxPlanes))
      section.fail("step_m", "gives more than " + std::to_string(kMaxPlanes) + " planes");
    result = uniform_distance(optics, near_m, far_m, step_m);
  } else if (plan == "uniform_diopters") {
    const int count = section.get<int>("count", 40, {2, static_cast<int>(kMaxPlanes)});
    result = uniform_diopters(optics, near_m, far_m, count);
  } else {
    const double threshold = section.get<double>("blur_threshold_px", 1.0, {0.05, 1000.0});
    try {
      result = depth_of_field_stepped(optics, near_m, far_m, threshold);
    } catch (const std::invalid_argument& e) {
      section.fail("blur_threshold_px", e.what());
    }
  }
  const int subsample = section.get<int>("subsample", 0, {0, static_cast<int>(kMaxPlanes)});
  if (subsample != 0) {
    if (subsample < 2) section.fail("subsample", "must be 0 (none) or at least 2");
    if (static_cast<std::size_t>(subsample) > result.size())
      section.fail("subsample", "asks for " + std::to_string(subsample) + " planes but the plan has only " +
                                    std::to_string(result.size()));
    result = result.subsampled(subsample);
  }
  section.finish();
  return result;
}

std::vector<double> FocalSweepPlan::distances_m() const {
  std::vector<double> d;
  d.reserve(planes.size());
  for (const auto& p : planes) d.push_back(p.distance_m);
  return d;
}

}  // namespace focusdepth
