#include "depth/heisenberg/heisenberg_accumulator.hpp"

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <limits>
#include <optional>
#include <sstream>
#include <string>

#include <opencv2/core/hal/intrin.hpp>

#include "config/config_error.hpp"
#include "depth/gaussian_peak.hpp"
#include "depth/plane_distances.hpp"
#include "depth/plane_position.hpp"

namespace focusdepth {
namespace {

constexpr float kUnset = -1.0f;  // focus values are >= 0, so −1 marks "not received"
constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
// A peak narrower than this many planes is refined by the three-point Gaussian, which is exact for a sampled
// Gaussian; from here the centroid, unbiased for any symmetric shape (chosen on all PSFs and both optics of eval).
constexpr double kCentroidPlanes = 3.0;
bool auto_accepts(float max, float floor, const PeakMoments& m) { return DepthThreshold::accepts_peak(max, floor, m); }

// One row of the running state, folded with one plane's row of focus values. GCC 12 does not if-convert these
// selects, so the body uses OpenCV's universal intrinsics (SSE2 on x86-64, NEON on ARM ECUs) and a scalar tail does
// the last width % 4 cells with the same operations; a cell always takes the same path, whatever the plane order.
// The plane number is held as a float (exact up to 2^24) so that every lane has the same width.
struct FoldRow {
  const float* fm;
  float* max_fm;
  float* arg;
  float* below;
  float* above;
  float* s0;
  float* s1;
  float* s2;
  float* last;
  float* p0;  // peak moments, see State
  float* p1;
  float* p2;
  float* low;
};

// One plane's place on the diopter axis: its spacing weight w and the centred abscissa x (PeakMoments).
struct PlaneAbscissa {
  float w, wx, wx2;
};

template <bool kPrevIsNeighbour>
void fold_row(const FoldRow& r, int width, float plane, float c, PlaneAbscissa ax) {
  const float c2 = c * c;
  const float before = plane - 1;
  int x = 0;
#if CV_SIMD128
  const cv::v_float32x4 vc = cv::v_setall_f32(c), vc2 = cv::v_setall_f32(c2), vplane = cv::v_setall_f32(plane),
                        vbefore = cv::v_setall_f32(before), vunset = cv::v_setall_f32(kUnset);
  const cv::v_float32x4 vw = cv::v_setall_f32(ax.w), vwx = cv::v_setall_f32(ax.wx), vwx2 = cv::v_setall_f32(ax.wx2),
                        vzero = cv::v_setzero_f32(), vtiny = cv::v_setall_f32(FLT_MIN);
  for (; x + 4 <= width; x += 4) {
    const cv::v_float32x4 v = cv::v_load(r.fm + x), m = cv::v_load(r.max_fm + x), a = cv::v_load(r.arg + x);
    const cv::v_float32x4 v2 = v * v;
    {
      // Peak moments relative to the running maximum: q = (smaller / larger)⁸ either rescales the sums to a new
      // maximum or is this plane's relative weight.
      const cv::v_float32x4 q1 = cv::v_max(cv::v_min(v, m), vzero) / cv::v_max(cv::v_max(v, m), vtiny);
      const cv::v_float32x4 q2 = q1 * q1, q4 = q2 * q2, q8 = q4 * q4;
      const cv::v_float32x4 new_max = v > m;
      const cv::v_float32x4 p0 = cv::v_load(r.p0 + x), p1 = cv::v_load(r.p1 + x), p2 = cv::v_load(r.p2 + x);
      cv::v_store(r.p0 + x, cv::v_select(new_max, p0 * q8 + vw, p0 + vw * q8));
      cv::v_store(r.p1 + x, cv::v_select(new_max, p1 * q8 + vwx, p1 + vwx * q8));
      cv::v_store(r.p2 + x, cv::v_select(new_max, p2 * q8 + vwx2, p2 + vwx2 * q8));
      cv::v_store(r.low + x, cv::v_min(cv::v_load(r.low + x), v));
    }
    cv::v_store(r.s0 + x, cv::v_load(r.s0 + x) + v2);
    cv::v_store(r.s1 + x, cv::v_load(r.s1 + x) + vc * v2);
    cv::v_store(r.s2 + x, cv::v_load(r.s2 + x) + vc2 * v2);
    const cv::v_float32x4 up = v > m;
    const cv::v_float32x4 next_above = cv::v_select(a == vbefore, v, cv::v_load(r.above + x));
    cv::v_store(r.above + x, cv::v_select(up, vunset, next_above));
    const cv::v_float32x4 lo = kPrevIsNeighbour ? cv::v_load(r.last + x) : vunset;
    cv::v_store(r.below + x, cv::v_select(up, lo, cv::v_load(r.below + x)));
    cv::v_store(r.max_fm + x, cv::v_select(up, v, m));
    cv::v_store(r.arg + x, cv::v_select(up, vplane, a));
    cv::v_store(r.last + x, v);
  }
#endif
  for (; x < width; ++x) {
    const float v = r.fm[x];
    const float v2 = v * v;
    {
      const float m = r.max_fm[x];
      const float q1 = std::max(std::min(v, m), 0.0f) / std::max(std::max(v, m), FLT_MIN);
      const float q2 = q1 * q1, q4 = q2 * q2, q8 = q4 * q4;
      const bool new_max = v > m;
      r.p0[x] = new_max ? r.p0[x] * q8 + ax.w : r.p0[x] + ax.w * q8;
      r.p1[x] = new_max ? r.p1[x] * q8 + ax.wx : r.p1[x] + ax.wx * q8;
      r.p2[x] = new_max ? r.p2[x] * q8 + ax.wx2 : r.p2[x] + ax.wx2 * q8;
      r.low[x] = std::min(r.low[x], v);
    }
    r.s0[x] += v2;
    r.s1[x] += c * v2;
    r.s2[x] += c2 * v2;
    const bool up = v > r.max_fm[x];  // strict: ties keep the lower plane
    const float next_above = r.arg[x] == before ? v : r.above[x];
    r.above[x] = up ? kUnset : next_above;
    if (up) {
      r.below[x] = kPrevIsNeighbour ? r.last[x] : kUnset;
      r.max_fm[x] = v;
      r.arg[x] = plane;
    }
    r.last[x] = v;
  }
}

// The first value of a CV_32F map that is negative, NaN or above `limit` (so also infinite). (cv::checkRange does the
// same one value at a time and cost as much as folding the map.)
std::optional<cv::Point> first_bad_value(const cv::Mat& fm, float limit) {
  for (int y = 0; y < fm.rows; ++y) {
    const float* f = fm.ptr<float>(y);
    int x = 0;
    bool row_ok = true;
#if CV_SIMD128
    const cv::v_float32x4 zero = cv::v_setzero_f32(), top = cv::v_setall_f32(limit);
    cv::v_float32x4 all_ok = zero == zero;
    for (; x + 4 <= fm.cols; x += 4) {
      const cv::v_float32x4 v = cv::v_load(f + x);
      all_ok = all_ok & (v >= zero) & (v <= top);  // both false for NaN
    }
    row_ok = cv::v_check_all(all_ok);
#endif
    for (; x < fm.cols; ++x) row_ok = row_ok && f[x] >= 0 && f[x] <= limit;
    if (row_ok) continue;
    for (x = 0; x < fm.cols; ++x) {
      if (!(f[x] >= 0 && f[x] <= limit)) return cv::Point(x, y);
    }
  }
  return std::nullopt;
}

std::string size_text(cv::Size s) { return std::to_string(s.width) + "x" + std::to_string(s.height); }

std::string type_text(int type) { return cv::typeToString(type); }

[[noreturn]] void fail_plane(int plane, const std::string& why) {
  throw InputError("HeisenbergAccumulator: plane " + std::to_string(plane) + ": " + why);
}

// A full-resolution side `frame` fits a focus grid side `cells` at stride s when it lies within s−1 of cells·s
// (the focus measure may round the grid up or down).
bool fits(int frame, int cells, int s) { return std::abs(frame - cells * s) <= s - 1; }

}  // namespace

HeisenbergAccumulator::HeisenbergAccumulator(cv::Size fm_size, int num_planes, std::vector<double> focus_distance_m)
    : fm_size_(fm_size), num_planes_(num_planes), distance_m_(std::move(focus_distance_m)) {
  if (fm_size_.width <= 0 || fm_size_.height <= 0) {
    throw InputError("HeisenbergAccumulator: focus-measure size " + size_text(fm_size_) + " is empty");
  }
  if (num_planes_ < 1 || num_planes_ > 65535) {
    throw InputError("HeisenbergAccumulator: number of planes " + std::to_string(num_planes_) +
                     " is outside 1..65535");
  }
  if (auto why = check_plane_distances(distance_m_, num_planes_)) throw InputError("HeisenbergAccumulator: " + *why);
  for (double d : distance_m_) diopters_.push_back(1.0 / d);
  centre_ = 0.5 * (num_planes_ + 1);
  set_peak_axis();
  // S2 <= n · (N/2)² · FM²max must stay finite in float, with a factor 4 to spare.
  const double half = 0.5 * num_planes_ + 1;
  max_focus_value_ = static_cast<float>(std::sqrt(FLT_MAX / (4.0 * num_planes_ * half * half)));
  reset();
}

void HeisenbergAccumulator::reset() {
  init_state(state_);
  next_plane_ = 1;
  for (auto& [plane, held] : held_) spare_.push_back(std::move(held));
  held_.clear();
  received_.assign(static_cast<std::size_t>(num_planes_) + 1, false);
  received_count_ = 0;
  frames_given_ = false;
  frame_size_ = cv::Size();
  frame_type_ = -1;
  stride_ = 0;
}

void HeisenbergAccumulator::init_state(State& s) const {
  s.max_fm.create(fm_size_, CV_32F);
  s.max_fm.setTo(kUnset);
  s.arg = cv::Mat::zeros(fm_size_, CV_32F);
  s.below.create(fm_size_, CV_32F);
  s.below.setTo(kUnset);
  s.above.create(fm_size_, CV_32F);
  s.above.setTo(kUnset);
  s.s0 = cv::Mat::zeros(fm_size_, CV_32F);
  s.s1 = cv::Mat::zeros(fm_size_, CV_32F);
  s.s2 = cv::Mat::zeros(fm_size_, CV_32F);
  s.p0 = cv::Mat::zeros(fm_size_, CV_32F);
  s.p1 = cv::Mat::zeros(fm_size_, CV_32F);
  s.p2 = cv::Mat::zeros(fm_size_, CV_32F);
  s.low.create(fm_size_, CV_32F);
  s.low.setTo(FLT_MAX);
  s.last_fm.create(fm_size_, CV_32F);
  s.aif.release();
  s.last_plane = 0;
  s.n = s.q1 = s.q2 = 0;
}

std::vector<int> HeisenbergAccumulator::missing_planes() const {
  std::vector<int> missing;
  for (int p = 1; p <= num_planes_; ++p) {
    if (!received_[static_cast<std::size_t>(p)]) missing.push_back(p);
  }
  return missing;
}

void HeisenbergAccumulator::validate(int plane, const cv::Mat& fm, const cv::Mat& frame) const {
  if (plane < 1 || plane > num_planes_) {
    fail_plane(plane, "outside 1.." + std::to_string(num_planes_));
  }
  if (received_[static_cast<std::size_t>(plane)]) fail_plane(plane, "added twice");
  if (fm.type() != CV_32FC1 || fm.size() != fm_size_) {
    fail_plane(plane, "focus-measure map is " + size_text(fm.size()) + " " + type_text(fm.type()) + ", expected " +
                          size_text(fm_size_) + " CV_32FC1");
  }
  if (const auto bad = first_bad_value(fm, max_focus_value_)) {
    std::ostringstream what;
    what << "focus-measure value " << fm.at<float>(*bad) << " at (" << bad->x << "," << bad->y << ") is "
         << (fm.at<float>(*bad) > max_focus_value_ ? "above " + std::to_string(max_focus_value_) +
                                                         ", whose square the float sums cannot hold"
                                                   : std::string("negative or not finite"));
    fail_plane(plane, what.str());
  }
  if (received_count_ > 0 && frame.empty() == frames_given_) {
    fail_plane(plane, frames_given_ ? "no frame, but earlier planes came with one"
                                    : "a frame, but earlier planes came without one");
  }
  if (frame.empty()) return;
  const int depth = frame.depth();
  if (frame.channels() != 1 || (depth != CV_8U && depth != CV_16U && depth != CV_32F)) {
    fail_plane(plane, "frame type " + type_text(frame.type()) + " is not single-channel CV_8U, CV_16U or CV_32F");
  }
  if (frames_given_ && received_count_ > 0) {
    if (frame.size() != frame_size_ || frame.type() != frame_type_) {
      fail_plane(plane, "frame is " + size_text(frame.size()) + " " + type_text(frame.type()) + ", earlier frames " +
                            size_text(frame_size_) + " " + type_text(frame_type_));
    }
    return;
  }
  const int s = std::max(1, (frame.cols + fm_size_.width / 2) / fm_size_.width);
  if (!fits(frame.cols, fm_size_.width, s) || !fits(frame.rows, fm_size_.height, s)) {
    fail_plane(plane, "frame " + size_text(frame.size()) + " is not the focus-measure grid " + size_text(fm_size_) +
                          " at any whole stride");
  }
}

void HeisenbergAccumulator::add(int plane, const cv::Mat& fm, const cv::Mat& frame) {
  validate(plane, fm, frame);  // throws before anything changes
  if (received_count_ == 0 && !frame.empty()) {
    frames_given_ = true;
    frame_size_ = frame.size();
    frame_type_ = frame.type();
    stride_ = std::max(1, (frame.cols + fm_size_.width / 2) / fm_size_.width);
  }
  received_[static_cast<std::size_t>(plane)] = true;
  ++received_count_;
  if (plane != next_plane_) {  // early: keep a copy until its predecessors are folded
    HeldPlane h = take_spare();
    fm.copyTo(h.fm);
    if (!frame.empty()) frame.copyTo(h.frame);
    held_.emplace(plane, std::move(h));
    return;
  }
  fold(state_, plane, fm, frame);
  ++next_plane_;
  for (auto it = held_.begin(); it != held_.end() && it->first == next_plane_; it = held_.erase(it)) {
    fold(state_, it->first, it->second.fm, it->second.frame);
    spare_.push_back(std::move(it->second));
    ++next_plane_;
  }
}

// One plane into the running state. Planes come in ascending order; a gap (only inside finish()) just means the
// previous map is not this plane's neighbour.
void HeisenbergAccumulator::fold(State& s, int plane, const cv::Mat& fm, const cv::Mat& frame) const {
  const float c = static_cast<float>(plane - centre_);
  const bool prev_is_neighbour = s.last_plane == plane - 1 && plane > 1;
  const auto i = static_cast<std::size_t>(plane - 1);
  const float w = static_cast<float>(weight_[i]), xc = static_cast<float>(abscissa_[i]);
  const PlaneAbscissa ax{w, w * xc, w * xc * xc};
  for (int y = 0; y < fm_size_.height; ++y) {
    const FoldRow row{fm.ptr<float>(y),        s.max_fm.ptr<float>(y), s.arg.ptr<float>(y), s.below.ptr<float>(y),
                      s.above.ptr<float>(y),   s.s0.ptr<float>(y),     s.s1.ptr<float>(y),  s.s2.ptr<float>(y),
                      s.last_fm.ptr<float>(y), s.p0.ptr<float>(y),     s.p1.ptr<float>(y),  s.p2.ptr<float>(y),
                      s.low.ptr<float>(y)};
    if (prev_is_neighbour) {
      fold_row<true>(row, fm_size_.width, static_cast<float>(plane), c, ax);
    } else {
      fold_row<false>(row, fm_size_.width, static_cast<float>(plane), c, ax);
    }
  }
  s.last_plane = plane;
  s.n += 1;
  s.q1 += c;
  s.q2 += static_cast<double>(c) * c;
  if (frame.empty()) return;

  // All-in-focus: where this plane became the sharpest, its pixels replace the cell's block.
  if (s.aif.empty()) s.aif = cv::Mat::zeros(frame_size_, frame_type_);
  const int st = stride_;
  const std::size_t elem = frame.elemSize();
  for (int cy = 0; cy < fm_size_.height; ++cy) {
    const float* arg = s.arg.ptr<float>(cy);
    const int y0 = cy * st;
    const int y1 = cy == fm_size_.height - 1 ? frame.rows : std::min(frame.rows, y0 + st);
    for (int cx = 0; cx < fm_size_.width; ++cx) {
      if (arg[cx] != static_cast<float>(plane)) continue;
      const int x0 = cx * st;
      const int x1 = cx == fm_size_.width - 1 ? frame.cols : std::min(frame.cols, x0 + st);
      if (x0 >= x1) continue;
      for (int y = y0; y < y1; ++y) {
        std::copy_n(frame.ptr<std::uint8_t>(y) + x0 * elem, (x1 - x0) * elem, s.aif.ptr<std::uint8_t>(y) + x0 * elem);
      }
    }
  }
}

// A buffer for a held map: a recycled one when there is one, because fresh memory costs a page fault per 4 KiB
// (on the reference machine more than the copy itself).
HeisenbergAccumulator::HeldPlane HeisenbergAccumulator::take_spare() {
  if (spare_.empty()) return HeldPlane{};
  HeldPlane h = std::move(spare_.back());
  spare_.pop_back();
  return h;
}

const HeisenbergAccumulator::State& HeisenbergAccumulator::folded_view(State& scratch) const {
  if (held_.empty()) return state_;
  scratch.max_fm = state_.max_fm.clone();
  scratch.arg = state_.arg.clone();
  scratch.below = state_.below.clone();
  scratch.above = state_.above.clone();
  scratch.s0 = state_.s0.clone();
  scratch.s1 = state_.s1.clone();
  scratch.s2 = state_.s2.clone();
  scratch.p0 = state_.p0.clone();
  scratch.p1 = state_.p1.clone();
  scratch.p2 = state_.p2.clone();
  scratch.low = state_.low.clone();
  scratch.last_fm = state_.last_fm.clone();
  scratch.aif = state_.aif.clone();
  scratch.last_plane = state_.last_plane;
  scratch.n = state_.n;
  scratch.q1 = state_.q1;
  scratch.q2 = state_.q2;
  for (const auto& [plane, held] : held_) fold(scratch, plane, held.fm, held.frame);
  return scratch;
}

DepthMap HeisenbergAccumulator::finish(const DepthThreshold& threshold, bool refine) const {
  DepthMap out;
  finish(threshold, refine, out);
  return out;
}

void HeisenbergAccumulator::finish(const DepthThreshold& threshold, bool refine, DepthMap& out) const {
  if (received_count_ == 0) throw InputError("HeisenbergAccumulator: finish() before any plane was added");
  State scratch;
  const State& s = folded_view(scratch);

  // Σ (i − i0)² over the planes received, for every candidate peak i0 (in centred units c = i − centre).
  std::vector<double> spread(static_cast<std::size_t>(num_planes_) + 1, 0.0);
  for (int k = 1; k <= num_planes_; ++k) {
    const double c0 = k - centre_;
    spread[static_cast<std::size_t>(k)] = s.q2 - 2 * c0 * s.q1 + s.n * c0 * c0;
  }

  // 1 / (diopters of plane k±1 − diopters of plane k): fractional plane index of a refined peak without a division.
  std::vector<double> inv_gap_up(spread.size(), 0.0), inv_gap_down(spread.size(), 0.0);
  for (int k = 2; k < num_planes_ && metric(); ++k) {
    const double xk = diopters_[static_cast<std::size_t>(k - 1)];
    inv_gap_up[static_cast<std::size_t>(k)] = 1.0 / (diopters_[static_cast<std::size_t>(k)] - xk);
    inv_gap_down[static_cast<std::size_t>(k)] = 1.0 / (diopters_[static_cast<std::size_t>(k - 2)] - xk);
  }

  // ln(FM(k∓1) / FM(k)) for the refinement, in whole-map vectorised passes (a scalar log per cell would cost more
  // than everything else in finish()). The floor keeps the logs finite; cells whose neighbour is not positive are
  // not refined anyway.
  cv::Mat& log_below = log_below_;
  cv::Mat& log_above = log_above_;
  if (refine) {
    cv::divide(s.below, s.max_fm, log_below);
    cv::divide(s.above, s.max_fm, log_above);
    cv::max(log_below, FLT_MIN, log_below);
    cv::max(log_above, FLT_MIN, log_above);
    cv::log(log_below, log_below);
    cv::log(log_above, log_above);
  }

  out.metric = metric();
  out.depth.create(fm_size_, CV_32F);
  out.confidence.create(fm_size_, CV_32F);
  out.sigma2.create(fm_size_, CV_32F);
  out.peak_index.create(fm_size_, CV_32F);
  std::size_t known = 0;
  for (int y = 0; y < fm_size_.height; ++y) {
    const float* mx = s.max_fm.ptr<float>(y);
    const float* arg = s.arg.ptr<float>(y);
    const float* below = s.below.ptr<float>(y);
    const float* above = s.above.ptr<float>(y);
    const float* s0 = s.s0.ptr<float>(y);
    const float* s1 = s.s1.ptr<float>(y);
    const float* s2 = s.s2.ptr<float>(y);
    float* depth = out.depth.ptr<float>(y);
    float* conf = out.confidence.ptr<float>(y);
    float* sig = out.sigma2.ptr<float>(y);
    float* peak = out.peak_index.ptr<float>(y);
    const float* l_below = refine ? log_below.ptr<float>(y) : nullptr;
    const float* l_above = refine ? log_above.ptr<float>(y) : nullptr;
    const float* p0 = s.p0.ptr<float>(y);
    const float* p1 = s.p1.ptr<float>(y);
    const float* p2 = s.p2.ptr<float>(y);
    const float* low = s.low.ptr<float>(y);
    for (int x = 0; x < fm_size_.width; ++x) {
      if (!(mx[x] > 0)) {  // all-zero curve: nothing to localise
        depth[x] = sig[x] = peak[x] = kNaN;
        conf[x] = 0;
        continue;
      }
      const int k = static_cast<int>(arg[x]);
      // Eq. 3.13 times n, from the running sums.
      const double c0 = k - centre_;
      const double num = s2[x] - 2 * c0 * s1[x] + c0 * c0 * s0[x];
      const double den = static_cast<double>(s0[x]) * spread[static_cast<std::size_t>(k)];
      const double sigma2 = den > 0 ? std::max(0.0, s.n * num / den) : 1.0;  // one plane: nothing is localised

      double d = out.metric ? distance_m_[static_cast<std::size_t>(k - 1)] : k;
      double p = k;
      const PeakMoments peak_moments{p0[x], p1[x], p2[x]};
      if (refine && k > 1 && k < num_planes_ &&
          peak_moments.planes_wide(weight_[static_cast<std::size_t>(k - 1)]) >= kCentroidPlanes) {
        const double u = peak_moments.centroid() + axis_mid_;
        p = fractional_plane_index_near(peak_axis_, u, k);
        d = out.metric ? 1.0 / u : p;
      } else if (refine && k > 1 && k < num_planes_ && below[x] > 0 && above[x] > 0) {
        if (out.metric) {
          const double xk = diopters_[static_cast<std::size_t>(k - 1)];
          const double xl = diopters_[static_cast<std::size_t>(k - 2)];
          const double xh = diopters_[static_cast<std::size_t>(k)];
          if (const auto v = gaussian_vertex(xl, l_below[x], xk, xh, l_above[x])) {
            d = 1.0 / *v;
            // Back to a fractional plane index, linearly in diopters toward the neighbour the peak moved to.
            // The side is a coin toss to the branch predictor, so it is selected by arithmetic.
            const double shift = *v - xk;
            const double up = shift * (xh - xk) > 0 ? 1.0 : 0.0;
            p = k + shift * (up * inv_gap_up[static_cast<std::size_t>(k)] -
                             (1.0 - up) * inv_gap_down[static_cast<std::size_t>(k)]);
          }
        } else if (const auto v = gaussian_vertex(k - 1, l_below[x], k, k + 1, l_above[x])) {
          d = p = *v;
        }
      }
      sig[x] = static_cast<float>(sigma2);
      peak[x] = static_cast<float>(p);
      // Selects rather than branches: whether a cell passes is as good as random to the branch predictor.
      const bool keep = threshold.kind == DepthThreshold::Kind::automatic
                            ? auto_accepts(mx[x], low[x], peak_moments) && !std::isnan(d)
                            : threshold.accepts(sigma2, d);
      const double c = std::clamp(1.0 - std::sqrt(sigma2), 0.0, 1.0);
      depth[x] = keep ? static_cast<float>(d) : kNaN;
      conf[x] = keep ? static_cast<float>(c) : 0.0f;
      known += keep;
    }
  }
  out.coverage = static_cast<double>(known) / static_cast<double>(fm_size_.area());
}

void HeisenbergAccumulator::set_peak_axis() {
  const int n = num_planes_;
  peak_axis_.resize(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) peak_axis_[static_cast<std::size_t>(i)] = metric() ? diopters_[i] : i + 1;
  axis_mid_ = 0.5 * (peak_axis_.front() + peak_axis_.back());
  abscissa_.resize(peak_axis_.size());
  weight_.resize(peak_axis_.size());
  for (int i = 0; i < n; ++i) {
    const auto at = [&](int j) { return peak_axis_[static_cast<std::size_t>(std::clamp(j, 0, n - 1))]; };
    abscissa_[static_cast<std::size_t>(i)] = at(i) - axis_mid_;
    // Half the gap to each neighbour: the span of the axis this plane samples (a trapezoid rule on the axis).
    weight_[static_cast<std::size_t>(i)] = n == 1 ? 1.0 : 0.5 * std::abs(at(i + 1) - at(i - 1));
  }
}

cv::Mat HeisenbergAccumulator::all_in_focus() const {
  if (!frames_given_) return cv::Mat();
  State scratch;
  return folded_view(scratch).aif.clone();
}

}  // namespace focusdepth
