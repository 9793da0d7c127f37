#include "depth_fit/depth_fit_core.hpp"

#include <algorithm>
#include <cstdio>
#include <filesystem>

#include "acquisition/acquisition_params.hpp"
#include "config/config_error.hpp"
#include "optics/focal_sweep_plan.hpp"
#include "depth/plane_distances.hpp"
#include "depth/sweep_focus_level.hpp"
#include "optics/two_lens_optics.hpp"

namespace focusdepth {
namespace {

constexpr std::size_t kFinishedMemory = 64;
constexpr double kMiB = 1024.0 * 1024.0;

std::string sweep_name(std::uint32_t id) { return "sweep " + std::to_string(id); }
// Made only for a message: "sweep 12 plane 30" is past the short-string buffer, an allocation for every plane.
std::string plane_name(const PlaneMeasure& m) {
  return sweep_name(m.sweep_id) + " plane " + std::to_string(m.plane_index);
}

std::string mib(std::size_t bytes) {
  char text[32];
  std::snprintf(text, sizeof text, "%.1f MiB", static_cast<double>(bytes) / kMiB);
  return text;
}

std::size_t map_bytes(const cv::Mat& fm) { return fm.total() * fm.elemSize(); }

}  // namespace

DepthFitConfig DepthFitConfig::from_yaml(YamlSection& s, std::optional<OpticsParams> optics) {
  DepthFitConfig c;
  const std::string method = s.choice("method", {"auto", "heisenberg", "model", "gauss"}, "auto");
  if (method != "auto") c.method = parse_depth_method(method);
  if (s.has("model")) {
    YamlSection model = s.section("model");
    c.model = FocusCurveFitOptions::from_yaml(model);
  }
  c.optics = std::move(optics);
  if (const auto file = s.optional<std::string>("calibration_file")) {
    const std::filesystem::path path(*file);
    const std::string resolved =
        path.is_absolute() ? *file : (std::filesystem::path(s.file()).parent_path() / path).string();
    try {
      c.calibration = std::make_shared<const CalibrationFile>(CalibrationFile::load(resolved));
      c.calibration->optics_for(c.optics, s.file() + "'s optics:");  // a contradiction: refused here, not per sweep
    } catch (const InputError& e) {
      s.fail("calibration_file", e.what());
    }
  }
  const std::string threshold = s.get<std::string>("threshold", "auto");  // the sweep's own rule (DepthThreshold)
  try {
    c.threshold = DepthThreshold::parse(threshold);
  } catch (const InputError& e) {
    s.fail("threshold", e.what());
  }
  c.refine = s.get<bool>("refine", c.refine);
  c.threads = s.get<int>("threads", c.threads, {1, 64});
  c.reject_end_peaks = s.get<bool>("reject_end_peaks", c.reject_end_peaks);
  c.sweep_timeout_s = s.get<double>("sweep_timeout_s", c.sweep_timeout_s, {0.01, 600.0});
  c.max_sweeps_in_flight = s.get<int>("max_sweeps_in_flight", c.max_sweeps_in_flight, {1, 64});
  c.max_pending_measures = s.get<int>("max_pending_measures", c.max_pending_measures, {0, 100000});
  c.png_dir = s.get<std::string>("png_dir", c.png_dir);
  c.health_period_s = s.get<double>("health_period_s", c.health_period_s, {0.05, 60.0});
  const double largest_mb = static_cast<double>(kLargestSweepBytes) / kMiB;
  c.max_sweep_bytes = static_cast<std::size_t>(s.get<double>("max_sweep_mb", largest_mb, {1.0, 65536.0}) * kMiB);
  c.max_held_bytes = static_cast<std::size_t>(s.get<double>("max_held_mb", 2 * largest_mb, {1.0, 65536.0}) * kMiB);
  if (c.max_held_bytes < c.max_sweep_bytes) s.fail("max_held_mb", "must be at least max_sweep_mb");
  c.max_planes = s.get<int>("max_planes", c.max_planes, {1, kMaxSweepPlanes});
  s.finish();
  return c;
}

DepthFitConfig DepthFitConfig::from_deployment(YamlSection& deployment) {
  YamlSection own = deployment.section("depth_fit", true);
  const bool planes_given = own.has("max_planes");
  YamlSection optics_section = deployment.section("optics");
  const OpticsParams optics = OpticsParams::from_yaml(optics_section);
  DepthFitConfig c = from_yaml(own, optics);
  YamlSection acquisition_section = deployment.section("acquisition");
  const AcquisitionParams acquisition = AcquisitionParams::from_yaml(acquisition_section);
  if (!planes_given && acquisition.mode == AcquisitionMode::stepped) {
    YamlSection sweep = deployment.section("sweep");
    c.max_planes = std::min<int>(kMaxSweepPlanes,
                                 static_cast<int>(FocalSweepPlan::from_yaml(sweep, TwoLensOptics(optics)).planes.size()));
  }
  const double resend_s = acquisition.worker_timeout_ms / 1000.0 + kResendMarginS;
  if (c.sweep_timeout_s < resend_s) {
    char message[256];
    std::snprintf(message, sizeof message,
                  "%.3g s is shorter than acquisition.worker_timeout_ms (%d ms) + %.1f s: the frames of a lost "
                  "worker would be resent after their sweep was given up; give at least %.3g s",
                  c.sweep_timeout_s, acquisition.worker_timeout_ms, kResendMarginS, resend_s);
    own.fail("sweep_timeout_s", message);
  }
  return c;
}

DepthFitCore::DepthFitCore(DepthFitConfig config) : config_(std::move(config)) {}

void DepthFitCore::reject(const std::string& message) {
  ++counters_.errors;
  throw InputError(message);
}

bool DepthFitCore::recently_finished(std::uint32_t id) const {
  return std::find(finished_.begin(), finished_.end(), id) != finished_.end();
}

bool DepthFitCore::refused(std::uint32_t id) const {
  return std::find(refused_.begin(), refused_.end(), id) != refused_.end();
}

void DepthFitCore::evict_if_full(std::vector<SweepResult>& out) {
  while (static_cast<int>(sweeps_.size()) >= config_.max_sweeps_in_flight) {
    auto oldest = std::min_element(sweeps_.begin(), sweeps_.end(),
                                   [](const auto& a, const auto& b) { return a.second.deadline < b.second.deadline; });
    out.push_back(finish_sweep(oldest->first, "evicted"));
  }
}

std::vector<SweepResult> DepthFitCore::on_sweep_info(const SweepPlanInfo& info, Clock::time_point now) {
  const std::string where = sweep_name(info.sweep_id) + " SweepInfo";
  if (info.plane_count < 1 || info.plane_count > config_.max_planes) {
    reject(where + ": plane_count " + std::to_string(info.plane_count) + " outside 1.." +
           std::to_string(config_.max_planes) + " (the deployment's plan; depth_fit.max_planes)");
  }
  if (recently_finished(info.sweep_id) || refused(info.sweep_id)) {
    reject(where + ": arrived after the sweep was finished");
  }
  if (auto why = check_plane_distances(info.distance_m, info.plane_count)) reject(where + ": " + *why);
  std::vector<SweepResult> out;
  auto it = sweeps_.find(info.sweep_id);
  if (it != sweeps_.end() && it->second.plan) reject(where + ": repeated for a sweep in flight");
  // Optics are the deployment's, so only the distances and the plane count vary per sweep.
  const DepthMethod method =
      choose_depth_method(config_.method, info.plane_count, !info.distance_m.empty(), config_.optics.has_value());
  if (auto why = depth_method_unusable(method, info.plane_count, !info.distance_m.empty(),
                                       config_.optics.has_value())) {
    if (it != sweeps_.end()) {
      counters_.measures_dropped += it->second.pending.size();
      pending_total_ -= it->second.pending.size();
      held_total_ -= it->second.held_bytes;
      sweeps_.erase(it);
    }
    refused_.push_back(info.sweep_id);
    if (refused_.size() > kFinishedMemory) refused_.erase(refused_.begin());
    ++counters_.sweeps_refused;
    reject(where + ": refused, depth_fit.method " + depth_method_name(method) + ": " + *why);
  }
  if (it == sweeps_.end()) {
    evict_if_full(out);
    it = sweeps_.emplace(info.sweep_id, Sweep{}).first;
    it->second.deadline = now + std::chrono::duration_cast<Clock::duration>(
                                    std::chrono::duration<double>(config_.sweep_timeout_s));
  }
  Sweep& s = it->second;
  s.plan = info;
  s.method = method;
  s.received.assign(static_cast<std::size_t>(info.plane_count), false);
  std::vector<PlaneMeasure> pending = std::move(s.pending);
  s.pending.clear();
  pending_total_ -= pending.size();
  held_total_ -= s.held_bytes;  // the pending maps are counted again as the estimator takes them
  s.held_bytes = 0;
  for (PlaneMeasure& m : pending) {
    try {
      accept(s, std::move(m));
    } catch (const InputError&) {
      // counted by accept(); the other pending measures still count
    }
  }
  if (s.frames == info.plane_count) out.push_back(finish_sweep(info.sweep_id, "complete"));
  return out;
}

void DepthFitCore::check_budget(const Sweep& s, std::size_t bytes, const PlaneMeasure& m) {
  if (bytes <= s.held_bytes) return;  // holding no more than before passes whatever the budgets
  const std::size_t total = held_total_ - s.held_bytes + bytes;
  if (bytes > config_.max_sweep_bytes || total > config_.max_held_bytes) {
    ++counters_.measures_over_budget;
    reject(plane_name(m) + ": refused, the sweep would hold " + mib(bytes) + " of focus maps (depth_fit.max_sweep_mb " +
           mib(config_.max_sweep_bytes) + "), all sweeps " + mib(total) + " (depth_fit.max_held_mb " +
           mib(config_.max_held_bytes) + ")");
  }
}

void DepthFitCore::calibrate(DepthMethod method, std::optional<OpticsParams>& optics, std::vector<double>& distances,
                             FocusCurveFitOptions& model) const {
  const CalibrationFile& c = *config_.calibration;
  if (!distances.empty()) distances = calibrated_distances(distances, optics.value_or(OpticsParams{}), c.optics);
  optics = c.optics_for(optics, "the deployment's optics:");
  if (method != DepthMethod::model) return;
  const int level = focus_first_level_for_sweep(BlurProfile::from_optics(TwoLensOptics(c.optics)), distances);
  const FocusResponse* r = c.response_for_level(level);
  if (!r) {
    throw InputError(c.path + ": focus_response: no response for first wavelet level " + std::to_string(level) +
                     " (the file has: " + c.response_settings() + ")");
  }
  model.response = r->table();
}

void DepthFitCore::accept(Sweep& s, PlaneMeasure&& m) {
  if (m.plane_index < 1 || m.plane_index > s.plan->plane_count) {
    reject(plane_name(m) + ": outside the plan's 1.." + std::to_string(s.plan->plane_count));
  }
  if (s.received[static_cast<std::size_t>(m.plane_index - 1)]) reject(plane_name(m) + ": received twice");
  if (!s.acc) {
    s.fm_size = m.fm.size();
    try {
      std::optional<OpticsParams> optics = config_.optics;
      std::vector<double> distances = s.plan->distance_m;
      FocusCurveFitOptions model = config_.model;
      if (config_.calibration) calibrate(s.method, optics, distances, model);
      s.acc = std::make_unique<DepthEstimator>(s.method, s.fm_size, s.plan->plane_count, distances, optics, model,
                                               config_.refine, config_.reject_end_peaks, m.stride);
      s.acc->set_threads(config_.threads);
    } catch (const InputError& e) {
      reject(plane_name(m) + ": " + e.what());
    }
  } else if (m.fm.size() != s.fm_size) {
    reject(plane_name(m) + ": focus measure " + std::to_string(m.fm.cols) + "x" + std::to_string(m.fm.rows) +
           " differs from the sweep's " + std::to_string(s.fm_size.width) + "x" + std::to_string(s.fm_size.height));
  }
  // What the estimator holds with this map: a model fit every map, the in-order folds those past a missing plane.
  int folded = s.folded;
  if (m.plane_index == folded + 1) {
    ++folded;
    while (folded < s.plan->plane_count && s.received[static_cast<std::size_t>(folded)]) ++folded;
  }
  const int held_maps = s.method == DepthMethod::model ? s.frames + 1 : s.frames + 1 - folded;
  const std::size_t held = static_cast<std::size_t>(held_maps) * map_bytes(m.fm);
  check_budget(s, held, m);
  try {
    s.acc->add(m.plane_index, std::move(m.fm));
  } catch (const InputError& e) {
    reject(plane_name(m) + ": " + e.what());
  }
  s.received[static_cast<std::size_t>(m.plane_index - 1)] = true;
  ++s.frames;
  s.folded = folded;
  held_total_ = held_total_ - s.held_bytes + held;
  s.held_bytes = held;
  ++counters_.measures;
  s.first_stamp = s.first_stamp == 0 ? m.frame_stamp_ns : std::min(s.first_stamp, m.frame_stamp_ns);
  s.last_stamp = std::max(s.last_stamp, m.frame_stamp_ns);
}

std::vector<SweepResult> DepthFitCore::on_measure(const PlaneMeasure& m, Clock::time_point now) {
  return on_measure(PlaneMeasure(m), now);  // the copy shares m's buffer, so the estimators copy the map
}

std::vector<SweepResult> DepthFitCore::on_measure(PlaneMeasure&& m, Clock::time_point now) {
  if (m.fm.empty() || m.fm.type() != CV_32FC1) reject(plane_name(m) + ": focus measure must be a non-empty CV_32F map");
  std::vector<SweepResult> out;
  if (refused(m.sweep_id)) {
    ++counters_.measures_dropped;  // its SweepInfo was reported; one error per sweep, not per plane
    return out;
  }
  if (recently_finished(m.sweep_id)) reject(plane_name(m) + ": arrived after the sweep was finished");
  auto it = sweeps_.find(m.sweep_id);
  if (it == sweeps_.end()) {
    evict_if_full(out);
    it = sweeps_.emplace(m.sweep_id, Sweep{}).first;
    it->second.deadline = now + std::chrono::duration_cast<Clock::duration>(
                                    std::chrono::duration<double>(config_.sweep_timeout_s));
  }
  Sweep& s = it->second;
  if (!s.plan) {
    if (static_cast<int>(pending_total_) >= config_.max_pending_measures) {
      reject(plane_name(m) + ": no SweepInfo yet and " + std::to_string(pending_total_) + " measures already waiting");
    }
    check_budget(s, s.held_bytes + map_bytes(m.fm), m);
    const std::size_t bytes = map_bytes(m.fm);
    // Unless it is the core's alone, the caller's map may be a view into a sample it reuses.
    if (!m.fm.u || m.fm.u->refcount != 1) m.fm = m.fm.clone();
    s.pending.push_back(std::move(m));
    ++pending_total_;
    s.held_bytes += bytes;
    held_total_ += bytes;
    return out;
  }
  accept(s, std::move(m));
  if (s.frames == s.plan->plane_count) out.push_back(finish_sweep(m.sweep_id, "complete"));
  return out;
}

std::vector<SweepResult> DepthFitCore::on_timer(Clock::time_point now) {
  std::vector<std::uint32_t> due;
  for (const auto& [id, s] : sweeps_) {
    if (now >= s.deadline) due.push_back(id);
  }
  std::vector<SweepResult> out;
  for (std::uint32_t id : due) out.push_back(finish_sweep(id, "timeout"));
  return out;
}

std::vector<SweepResult> DepthFitCore::flush() {
  std::vector<std::uint32_t> ids;
  for (const auto& kv : sweeps_) ids.push_back(kv.first);
  std::vector<SweepResult> out;
  for (std::uint32_t id : ids) out.push_back(finish_sweep(id, "shutdown"));
  return out;
}

SweepResult DepthFitCore::finish_sweep(std::uint32_t id, const std::string& reason) {
  auto it = sweeps_.find(id);
  Sweep& s = it->second;
  SweepResult r;
  r.sweep_id = id;
  r.reason = reason;
  r.frames_used = s.frames;
  r.first_frame_stamp_ns = s.first_stamp;
  r.last_frame_stamp_ns = s.last_stamp;
  if (s.plan) {
    r.frames_expected = s.plan->plane_count;
    for (int i = 0; i < s.plan->plane_count; ++i) {
      if (!s.received[static_cast<std::size_t>(i)]) r.missing_planes.push_back(i + 1);
    }
  } else {
    // Without a plan nothing is known to be complete: the held measures are dropped and the sweep reported empty.
    r.frames_used = 0;
    r.reason += " (no SweepInfo)";
    pending_total_ -= s.pending.size();
  }
  r.complete = s.plan && r.missing_planes.empty();
  r.method = s.method;
  if (s.acc && s.plan) {
    try {
      r.map = s.acc->finish(config_.threshold);
      ++counters_.sweeps_by_method[static_cast<int>(s.method)];
    } catch (const InputError& e) {
      // An incomplete sweep with too few planes for its fit: reported, the map left empty (never another method's).
      r.error = sweep_name(id) + ": " + depth_method_name(s.method) + " with " + std::to_string(s.frames) + " of " +
                std::to_string(s.plan->plane_count) + " planes: " + e.what();
      ++counters_.finish_errors;
    }
  }
  if (s.acc) s.acc->release_maps(r.spare_maps);
  if (r.complete) {
    ++counters_.sweeps_complete;
  } else {
    ++counters_.sweeps_incomplete;
  }
  held_total_ -= s.held_bytes;
  sweeps_.erase(it);
  finished_.push_back(id);
  if (finished_.size() > kFinishedMemory) finished_.erase(finished_.begin());
  return r;
}

}  // namespace focusdepth
