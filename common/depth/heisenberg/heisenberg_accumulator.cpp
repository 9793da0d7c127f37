#include "depth/heisenberg/heisenberg_accumulator.hpp"

#include <algorithm>
#include <array>
#include <atomic>
#include <cfloat>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <optional>
#include <stdexcept>
#include <sstream>
#include <string>

#include <opencv2/core/hal/intrin.hpp>

#include "config/config_error.hpp"
#include "depth/confidence_calibration.hpp"
#include "depth/gaussian_peak.hpp"
#include "depth/plane_distances.hpp"
#include "depth/plane_position.hpp"
#include "depth/heisenberg/row_team.hpp"

namespace focusdepth {
namespace {

constexpr float kUnset = -1.0f;  // focus values are >= 0, so −1 marks "not received"
constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
// A peak narrower than this many planes is refined by the three-point Gaussian, which is exact for a sampled
// Gaussian; from here the centroid, unbiased for any symmetric shape (chosen on all PSFs and both optics of eval).
constexpr double kCentroidPlanes = 3.0;
// Planes folded per pass over the state (fold()). 8 held maps of 320×240 are 2.5 MB; the last add() of a sweep folds
// up to 8.
constexpr std::size_t kFoldBatch = HeisenbergAccumulator::kFoldBatch;
int batch_of(int plane) { return (plane - 1) / static_cast<int>(kFoldBatch); }

// The running state's rows (see State). The fold uses OpenCV's universal intrinsics (SSE2 on x86-64, NEON on ARM
// ECUs; GCC 12 does not if-convert these selects) and a scalar tail does the last width % 4 cells with the same
// operations; a cell always takes the same path, whatever the plane order. The plane number is held as a float
// (exact up to 2^24) so that every lane has the same width.
struct StateRow {
  float *max_fm, *arg, *below, *above, *s0, *s1, *s2, *p0, *p1, *p2, *low;
};

// One plane of a batch: its number, its centred index c = i − centre, whether the plane folded before it is its
// neighbour, and its spacing weight w and centred abscissa x on the peak axis (PeakMoments).
struct PlaneStep {
  float plane, c, c2;
  bool prev_is_neighbour;
  float w, wx, wx2;
#if CV_SIMD128
  // The same in every lane, once per batch: broadcasting them per cell group cost a third of the fold.
  cv::v_float32x4 v_plane, v_before, v_c, v_c2, v_w, v_wx, v_wx2;
  void broadcast() {
    v_plane = cv::v_setall_f32(plane), v_before = cv::v_setall_f32(plane - 1), v_c = cv::v_setall_f32(c);
    v_c2 = cv::v_setall_f32(c2), v_w = cv::v_setall_f32(w), v_wx = cv::v_setall_f32(wx);
    v_wx2 = cv::v_setall_f32(wx2);
  }
#endif
};

// Peak moments without a division. They are kept relative to 2^e, the power of two at or below the running maximum
// (its float exponent), instead of relative to the maximum itself: q = FM · 2^−e is an exact multiplication (q in
// [0, 2)), and when the maximum's exponent rises the sums are rescaled by 2^(8·(e_old − e_new)), exact too. So the
// sums' mantissas do not depend on when the rescaling happens (once per batch, below); finish() turns them into
// moments relative to the maximum with one factor (2^e / max)^8 per cell. The integer lanes read and build those
// powers of two from the exponent bits.
inline std::int32_t exponent_bits(float v) {  // v >= 0: the biased exponent
  std::int32_t b;
  std::memcpy(&b, &v, sizeof b);
  return b >> 23;
}
inline float power_of_two_bits(std::int32_t biased) {  // 2^(biased − 127); 0 for biased <= 0
  const std::int32_t b = std::max(biased, 0) << 23;
  float v;
  std::memcpy(&v, &b, sizeof v);
  return v;
}

// The factor (2^e / max)^8 that turns the moments kept relative to 2^e (e the maximum's exponent) into moments
// relative to the maximum, for a whole map in one vectorised pass (a division per cell inside finish()'s branchy
// loop sat on its critical path). max <= 0 (no peak) gives a finite factor that is never used.
void moments_factor(const cv::Mat& max_fm, cv::Mat& out) {
  out.create(max_fm.size(), CV_32F);
  for (int y = 0; y < max_fm.rows; ++y) {
    const float* m = max_fm.ptr<float>(y);
    float* f = out.ptr<float>(y);
    int x = 0;
#if CV_SIMD128
    const cv::v_int32x4 i254 = cv::v_setall_s32(254);
    const cv::v_float32x4 one = cv::v_setall_f32(1.0f), zero = cv::v_setzero_f32();
    for (; x + 4 <= max_fm.cols; x += 4) {
      const cv::v_float32x4 v = cv::v_max(cv::v_load(m + x), zero);
      const cv::v_float32x4 inv =
          cv::v_reinterpret_as_f32(cv::v_shl<23>(i254 - cv::v_shr<23>(cv::v_reinterpret_as_s32(v))));
      const cv::v_float32x4 t = cv::v_max(v * inv, one), t2 = t * t, t4 = t2 * t2;  // max / 2^e in [1, 2), exact
      cv::v_store(f + x, one / (t4 * t4));
    }
#endif
    for (; x < max_fm.cols; ++x) {
      const float v = std::max(m[x], 0.0f);
      const float t = std::max(v * power_of_two_bits(254 - exponent_bits(v)), 1.0f), t2 = t * t, t4 = t2 * t2;
      f[x] = 1.0f / (t4 * t4);
    }
  }
}

#if CV_SIMD128
// Four cells' argmax state through a batch: the maximum, its plane, its neighbours' values, the previous value.
struct ArgmaxLanes {
  cv::v_float32x4 m, a, below, above, pv;
  ArgmaxLanes(const StateRow& r, const float* prev, int x)
      : m(cv::v_load(r.max_fm + x)),
        a(cv::v_load(r.arg + x)),
        below(cv::v_load(r.below + x)),
        above(cv::v_load(r.above + x)),
        pv(cv::v_load(prev + x)) {}
  void step(const cv::v_float32x4& v, const PlaneStep& st, const cv::v_float32x4& vunset) {
    const cv::v_float32x4 up = v > m;  // strict: ties keep the lower plane
    above = cv::v_select(up, vunset, cv::v_select(a == st.v_before, v, above));
    below = cv::v_select(up, st.prev_is_neighbour ? pv : vunset, below);
    m = cv::v_max(v, m);  // v > m ? v : m
    a = cv::v_select(up, st.v_plane, a);
    pv = v;
  }
  void store(const StateRow& r, int x) const {
    cv::v_store(r.max_fm + x, m);
    cv::v_store(r.arg + x, a);
    cv::v_store(r.below + x, below);
    cv::v_store(r.above + x, above);
  }
};

// Four cells' sums and peak moments through a batch, scaled to its final maximum m (m0: the maximum before it).
void moments_lanes(const StateRow& r, const float* const* fm, const PlaneStep* steps, int n, int x,
                   const cv::v_float32x4& m0, const cv::v_float32x4& m) {
  const cv::v_int32x4 izero = cv::v_setzero_s32(), i254 = cv::v_setall_s32(254), i127 = cv::v_setall_s32(127);
  const cv::v_int32x4 e_new = cv::v_shr<23>(cv::v_reinterpret_as_s32(m));
  const cv::v_int32x4 e_old = cv::v_shr<23>(cv::v_reinterpret_as_s32(cv::v_max(m0, cv::v_setzero_f32())));
  const cv::v_float32x4 inv = cv::v_reinterpret_as_f32(cv::v_shl<23>(i254 - e_new));
  const cv::v_float32x4 rescale =
      cv::v_reinterpret_as_f32(cv::v_shl<23>(cv::v_max(i127 + cv::v_shl<3>(e_old - e_new), izero)));
  cv::v_float32x4 p0 = cv::v_load(r.p0 + x) * rescale, p1 = cv::v_load(r.p1 + x) * rescale,
                  p2 = cv::v_load(r.p2 + x) * rescale, low = cv::v_load(r.low + x), s0 = cv::v_load(r.s0 + x),
                  s1 = cv::v_load(r.s1 + x), s2 = cv::v_load(r.s2 + x);
  for (int j = 0; j < n; ++j) {
    const PlaneStep& st = steps[j];
    const cv::v_float32x4 v = cv::v_load(fm[j] + x);
    const cv::v_float32x4 q1 = v * inv, q2 = q1 * q1, q4 = q2 * q2, q8 = q4 * q4;
    p0 = p0 + st.v_w * q8;
    p1 = p1 + st.v_wx * q8;
    p2 = p2 + st.v_wx2 * q8;
    low = cv::v_min(low, v);
    const cv::v_float32x4 v2 = v * v;
    s0 = s0 + v2;
    s1 = s1 + st.v_c * v2;
    s2 = s2 + st.v_c2 * v2;
  }
  cv::v_store(r.p0 + x, p0);
  cv::v_store(r.p1 + x, p1);
  cv::v_store(r.p2 + x, p2);
  cv::v_store(r.low + x, low);
  cv::v_store(r.s0 + x, s0);
  cv::v_store(r.s1 + x, s1);
  cv::v_store(r.s2 + x, s2);
}
#endif

// A batch of planes (fm[j] is plane steps[j]'s row; prev the row of the plane folded before the batch) into one row
// of the state. Each group of cells keeps its state in registers for the whole batch: one load and one store per
// batch instead of per plane. First the argmax and its neighbours plane by plane, then the sums and the peak moments
// scaled to the batch's final maximum.
void fold_rows(const StateRow& r, const float* const* fm, const float* prev, const PlaneStep* steps, int n, int width) {
  int x = 0;
#if CV_SIMD128
  const cv::v_float32x4 vunset = cv::v_setall_f32(kUnset);
  // Each plane's argmax step depends on the previous one's, so two groups of four cells run side by side to keep
  // the pipeline busy (one group alone is bound by that chain's latency).
  for (; x + 4 <= width; x += 4) {
    const bool pair = x + 8 <= width;
    const cv::v_float32x4 m0 = cv::v_load(r.max_fm + x), m0_pair = pair ? cv::v_load(r.max_fm + x + 4) : m0;
    ArgmaxLanes g0(r, prev, x), g1 = pair ? ArgmaxLanes(r, prev, x + 4) : g0;
    if (pair) {
      for (int j = 0; j < n; ++j) {
        g0.step(cv::v_load(fm[j] + x), steps[j], vunset);
        g1.step(cv::v_load(fm[j] + x + 4), steps[j], vunset);
      }
      g1.store(r, x + 4);
    } else {
      for (int j = 0; j < n; ++j) g0.step(cv::v_load(fm[j] + x), steps[j], vunset);
    }
    g0.store(r, x);
    moments_lanes(r, fm, steps, n, x, m0, g0.m);
    if (pair) {
      moments_lanes(r, fm, steps, n, x + 4, m0_pair, g1.m);
      x += 4;
    }
  }
#endif
  for (; x < width; ++x) {
    const float m0 = r.max_fm[x];
    float m = m0, a = r.arg[x], below = r.below[x], above = r.above[x], pv = prev[x];
    for (int j = 0; j < n; ++j) {
      const PlaneStep& st = steps[j];
      const float v = fm[j][x];
      const bool up = v > m;
      above = up ? kUnset : (a == st.plane - 1 ? v : above);
      if (up) {
        below = st.prev_is_neighbour ? pv : kUnset;
        m = v;
        a = st.plane;
      }
      pv = v;
    }
    r.max_fm[x] = m, r.arg[x] = a, r.below[x] = below, r.above[x] = above;
    const float inv = power_of_two_bits(254 - exponent_bits(m));
    const float rescale = power_of_two_bits(127 + 8 * (exponent_bits(std::max(m0, 0.0f)) - exponent_bits(m)));
    float p0 = r.p0[x] * rescale, p1 = r.p1[x] * rescale, p2 = r.p2[x] * rescale;
    for (int j = 0; j < n; ++j) {
      const PlaneStep& st = steps[j];
      const float v = fm[j][x];
      const float q1 = v * inv, q2 = q1 * q1, q4 = q2 * q2, q8 = q4 * q4;
      p0 = p0 + st.w * q8;
      p1 = p1 + st.wx * q8;
      p2 = p2 + st.wx2 * q8;
      r.low[x] = std::min(r.low[x], v);
      const float v2 = v * v;
      r.s0[x] += v2;
      r.s1[x] += st.c * v2;
      r.s2[x] += st.c2 * v2;
    }
    r.p0[x] = p0, r.p1[x] = p1, r.p2[x] = p2;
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
  batch_planes_.reserve(kFoldBatch);
  batch_maps_.reserve(kFoldBatch);
  // In-order arrival holds at most one batch: its buffers now, so that no plane of the first sweep allocates either
  // (depth_fit makes an accumulator per sweep).
  spare_.reserve(2 * kFoldBatch);
  for (std::size_t i = 0; i < kFoldBatch; ++i) {
    auto node = new_held_node(0);
    node.mapped().fm.create(fm_size_, CV_32F);
    spare_.push_back(std::move(node));
  }
  reset();
}

void HeisenbergAccumulator::reset() {
  init_state(state_);
  next_plane_ = 1;
  while (!held_.empty()) spare_.push_back(held_.extract(held_.begin()));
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
  // Every map is copied (the caller may reuse its buffer) and held until a batch of consecutive planes is there.
  auto node = take_spare(plane);
  fm.copyTo(node.mapped().fm);
  if (!frame.empty()) frame.copyTo(node.mapped().frame);
  held_.insert(std::move(node));
  fold_ready();
}

// The batches of planes (kFoldBatch, fixed by the plane numbers alone, so that the result does not depend on the
// arrival order) whose maps have all arrived, from next_plane_ on.
void HeisenbergAccumulator::fold_ready() {
  std::vector<const HeldPlane*>& batch = batch_maps_;
  std::vector<int>& planes = batch_planes_;
  for (;;) {
    const int last = std::min(num_planes_, next_plane_ + static_cast<int>(kFoldBatch) - 1);
    if (next_plane_ > num_planes_ || held_.count(last) == 0) return;
    batch.clear();
    planes.clear();
    for (int p = next_plane_; p <= last; ++p) {
      const auto it = held_.find(p);
      if (it == held_.end()) return;  // a hole in the batch: wait for it
      planes.push_back(p);
      batch.push_back(&it->second);
    }
    // The batch that completes the sweep stands between its last measure and the depth map: on every thread.
    fold(state_, planes, batch, complete() ? finish_threads() : 1);
    next_plane_ = last + 1;
    // The batch's last map is the next batch's previous plane: keep its buffer, recycle the old one.
    std::swap(state_.last_fm, held_.at(last).fm);
    for (int p : planes) {
      spare_.push_back(held_.extract(p));
    }
  }
}

// Planes into the running state, in ascending order, row by row: each row of the state is loaded once for the whole
// batch (it stays in the L1 cache), where folding one map at a time streamed the whole state through memory for
// every plane. A gap (only inside finish()) just means the previous map is not that plane's neighbour.
void HeisenbergAccumulator::fold(State& s, const std::vector<int>& planes, const std::vector<const HeldPlane*>& maps,
                                 int threads) const {
  const std::size_t n = planes.size();
  // At most one batch (fold_ready and finish group by batch_of): on the stack, so a plane allocates nothing.
  if (n == 0 || n > kFoldBatch) throw std::logic_error("HeisenbergAccumulator::fold: not one batch of planes");
  std::array<PlaneStep, kFoldBatch> steps;
  for (std::size_t j = 0; j < n; ++j) {
    const int plane = planes[j];
    const int prev = j == 0 ? s.last_plane : planes[j - 1];
    const auto i = static_cast<std::size_t>(plane - 1);
    const float w = static_cast<float>(weight_[i]), xc = static_cast<float>(abscissa_[i]);
    const float c = static_cast<float>(plane - centre_);
    PlaneStep& st = steps[j];
    st.plane = static_cast<float>(plane), st.c = c, st.c2 = c * c,
    st.prev_is_neighbour = prev == plane - 1 && plane > 1;
    st.w = w, st.wx = w * xc, st.wx2 = w * xc * xc;
#if CV_SIMD128
    st.broadcast();
#endif
  }
  RowTeam::shared().run(fm_size_.height, threads, [&](int first_row, int end_row) {  // each row on its own
    std::array<const float*, kFoldBatch> rows{};
    for (int y = first_row; y < end_row; ++y) {
      const StateRow row{s.max_fm.ptr<float>(y), s.arg.ptr<float>(y), s.below.ptr<float>(y), s.above.ptr<float>(y),
                         s.s0.ptr<float>(y),     s.s1.ptr<float>(y),  s.s2.ptr<float>(y),    s.p0.ptr<float>(y),
                         s.p1.ptr<float>(y),     s.p2.ptr<float>(y),  s.low.ptr<float>(y)};
      for (std::size_t j = 0; j < n; ++j) rows[j] = maps[j]->fm.ptr<float>(y);
      fold_rows(row, rows.data(), s.last_fm.ptr<float>(y), steps.data(), static_cast<int>(n), fm_size_.width);
    }
  });
  for (std::size_t j = 0; j < n; ++j) {  // in plane order, as one plane at a time summed them
    const PlaneStep& step = steps[j];
    s.n += 1;
    s.q1 += step.c;
    s.q2 += static_cast<double>(step.c) * step.c;
  }
  s.last_plane = planes.back();
  if (maps.front()->frame.empty()) return;

  // All-in-focus: each cell's block from the frame of its sharpest plane, if that plane is in this batch (the
  // block of an earlier batch's plane is already there; a later plane that becomes the sharpest replaces it).
  if (s.aif.empty()) s.aif = cv::Mat::zeros(frame_size_, frame_type_);
  const int st = stride_;
  const std::size_t elem = maps.front()->frame.elemSize();
  const float first = static_cast<float>(planes.front());
  for (int cy = 0; cy < fm_size_.height; ++cy) {
    const float* arg = s.arg.ptr<float>(cy);
    const int y0 = cy * st;
    const int y1 = cy == fm_size_.height - 1 ? frame_size_.height : std::min(frame_size_.height, y0 + st);
    for (int cx = 0; cx < fm_size_.width; ++cx) {
      if (arg[cx] < first) continue;
      const auto j = static_cast<std::size_t>(
          std::lower_bound(planes.begin(), planes.end(), static_cast<int>(arg[cx])) - planes.begin());
      const cv::Mat& frame = maps[j]->frame;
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
// A map node made outside held_, so that it can be kept as a spare and inserted later without allocating.
std::map<int, HeisenbergAccumulator::HeldPlane>::node_type HeisenbergAccumulator::new_held_node(int plane) {
  std::map<int, HeldPlane> one;
  one.emplace(plane, HeldPlane{});
  return one.extract(one.begin());
}

std::map<int, HeisenbergAccumulator::HeldPlane>::node_type HeisenbergAccumulator::take_spare(int plane) {
  if (spare_.empty()) return new_held_node(plane);  // more held at once than ever before
  auto node = std::move(spare_.back());
  spare_.pop_back();
  node.key() = plane;
  return node;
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
  scratch.last_fm = state_.last_fm;  // read only
  scratch.aif = state_.aif.clone();
  scratch.last_plane = state_.last_plane;
  scratch.n = state_.n;
  scratch.q1 = state_.q1;
  scratch.q2 = state_.q2;
  std::vector<int> planes;
  std::vector<const HeldPlane*> maps;
  for (auto it = held_.begin(); it != held_.end(); ++it) {  // batch by batch, past the holes
    planes.push_back(it->first);
    maps.push_back(&it->second);
    const auto next = std::next(it);
    if (next == held_.end() || batch_of(next->first) != batch_of(it->first)) {
      fold(scratch, planes, maps, finish_threads());
      scratch.last_fm = it->second.fm;  // the next batch's previous plane (read only)
      planes.clear();
      maps.clear();
    }
  }
  return scratch;
}

int HeisenbergAccumulator::finish_threads() const { return std::clamp(std::min(threads_, cv::getNumThreads()), 1, 64); }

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
  // not refined anyway. The passes run as two tasks side by side; each stays whole-map, because cv::log's vector and
  // scalar paths may differ in the last bit and a cell must take the same path whatever the thread count.
  const int threads = finish_threads();
  cv::Mat& log_below = log_below_;
  cv::Mat& log_above = log_above_;
  const auto refinement_logs = [&] {
    if (!refine) return;
    cv::divide(s.below, s.max_fm, log_below);
    cv::divide(s.above, s.max_fm, log_above);
    cv::max(log_below, FLT_MIN, log_below);
    cv::max(log_above, FLT_MIN, log_above);
    cv::log(log_below, log_below);
    cv::log(log_above, log_above);
  };
  // ln(max / floor) for the confidence, in vectorised passes too (the floor kept above 0, the ratio below e^20,
  // which the confidence caps lower).
  const auto evidence_passes = [&] {
    moments_factor(s.max_fm, moments_factor_);
    cv::max(s.low, FLT_MIN, log_ratio_);
    cv::divide(s.max_fm, log_ratio_, log_ratio_);
    cv::min(log_ratio_, 4.8e8, log_ratio_);  // max = 0 gives ln 0: the confidence takes it as no evidence
    cv::log(log_ratio_, log_ratio_);
  };
  RowTeam::shared().run_both(threads, refinement_logs, evidence_passes);

  const double half_span = 0.5 * std::abs(peak_axis_.back() - peak_axis_.front());  // the moments' axis, centred
  out.metric = metric();
  out.depth.create(fm_size_, CV_32F);
  out.confidence.create(fm_size_, CV_32F);
  out.sigma2.create(fm_size_, CV_32F);
  out.peak_index.create(fm_size_, CV_32F);
  // Each cell on its own: the rows on `threads` threads give the same map bit for bit.
  std::atomic<std::size_t> known{0};
  RowTeam::shared().run(fm_size_.height, threads, [&](int first_row, int end_row) {
    std::size_t block_known = 0;
    for (int y = first_row; y < end_row; ++y) {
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
      const float* factor = moments_factor_.ptr<float>(y);
      const float* log_ratio = log_ratio_.ptr<float>(y);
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
        const PeakMoments peak_moments{p0[x] * factor[x], p1[x] * factor[x], p2[x] * factor[x]};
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
        // The peak's own evidence (the auto rule; the confidence) only where the threshold leaves a depth.
        const bool automatic = threshold.kind == DepthThreshold::Kind::automatic;
        const bool passes = automatic ? !std::isnan(d) : threshold.accepts(sigma2, d);
        const bool peak_ok = passes && DepthThreshold::accepts_peak(mx[x], low[x], peak_moments, half_span);
        const bool keep = automatic ? peak_ok : passes;
        depth[x] = keep ? static_cast<float>(d) : kNaN;
        conf[x] = keep ? static_cast<float>(cell_confidence(k, d, log_ratio[x], peak_moments, peak_ok)) : 0.0f;
        block_known += keep;
      }
    }
    known += block_known;
  });
  out.coverage = static_cast<double>(known.load()) / static_cast<double>(fm_size_.area());
}

// The calibrated confidence (confidence_calibration.hpp) of a kept cell: its peak d (metres or index) on the axis.
double HeisenbergAccumulator::cell_confidence(int k, double d, float log_peak_to_floor, const PeakMoments& m,
                                              bool auto_ok) const {
  const double position = metric() ? 1.0 / d : d;
  PeakEvidence e;
  e.log_peak_to_floor = log_peak_to_floor;
  e.spread_ratio = m.spread_ratio();
  e.cut_off = k == 1 || k == num_planes_ || peak_cut_off(position, m.mass, peak_axis_.front(), peak_axis_.back());
  e.auto_accepts = auto_ok;
  return heisenberg_confidence(e);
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
