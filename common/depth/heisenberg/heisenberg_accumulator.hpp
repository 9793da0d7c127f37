#pragma once
// Depth from focus by argmax + Heisenberg uncertainty (thesis §3.2.1), accumulated one focus-measure map at a time so
// that the depth map is ready moments after the last frame of a sweep arrives.
//
// Per cell the accumulator keeps the running maximum and its plane k, the focus values at k−1 and k+1 (for the
// sub-frame refinement) and the sums S0 = Σ FM², S1 = Σ i·FM², S2 = Σ i²·FM² over the planes i received. σ² of eq. 3.13
// is then closed form for any peak i0:
//     Σ (i−i0)² FM² = S2 − 2 i0 S1 + i0² S0,     Σ (i−i0)² = Q2 − 2 i0 Q1 + n i0²   (Q1 = Σ i, Q2 = Σ i², n planes)
// and is reported NORMALISED, multiplied by n, so that a flat curve gives 1 whatever the number of planes (a delta
// gives 0). With a partial sweep every sum, n included, runs over the planes received.
//
// The sums are kept in float about the sweep's centre (c = i − (N+1)/2, which shrinks the terms that cancel in
// S2 − 2 i0 S1 + i0² S0) and combined in double: against a double-precision batch computation σ² is off by a few
// 1e-6 absolute (3.3e-6 worst measured over 200 planes), far below any useful threshold.
//
// Order independence, exactly (bit for bit). Floating-point sums depend on the order of their terms, so keeping a
// map only until its two index neighbours have arrived (enough for max, argmax and FM(k±1)) would still make σ²
// depend on arrival order in its last bits. Instead maps are folded in plane order: a map that arrives before its
// predecessors is copied and held until they have come. In-order arrival holds nothing beyond the previous map
// (whose values are FM(k−1) when plane k becomes the argmax; FM(k+1) is read when plane k+1 is folded); a few
// workers' jitter holds a few maps; reverse order, or a plane lost early, holds the rest of the sweep.
// finish() on a sweep with holes folds the held maps past each hole, in plane order, into a copy of the state (so
// it costs one fold per held map), and the result depends only on the set of maps received, never on their order.
//
// Depth: the argmax plane (ties go to the lowest index). With refinement: when the peak spans at least
// kCentroidPlanes planes (PeakMoments::planes_wide), the spacing-weighted centroid of the peak (peak_moments.hpp),
// which is unbiased for a flat-topped curve (a pillbox PSF) and on non-uniform diopter spacing, where the argmax is
// anywhere on the top; otherwise (a peak one or two planes wide, which a centroid would pull onto the sampled plane)
// a Gaussian through the peak and its two neighbours (gaussian_peak.hpp). Blur is symmetric in diopters, not metres,
// so with focus distances the abscissae are 1/distance and the result is converted back to metres; in index units
// they are plane indices. No refinement at the sweep's ends (the end-peak rule needs to see them), nor the Gaussian
// when a neighbour is missing or not positive. A peak cut off by the sweep's end pulls the centroid inward.
// The peak moments use each plane's spacing in the full sweep, also when planes are missing.
//
// Threshold auto (DepthThreshold): decided here per cell from its maximum, its minimum and its peak moments.
//
// Confidence: 1 − sqrt(σ²), clamped to [0,1] — sqrt(σ²) is the width of the focus peak relative to the width of a flat
// curve, so a sharp peak is near 1 and a flat or noise curve near 0. It is 0 wherever depth is unknown.
//
// A cell whose curve is all zero (no texture at all) has no peak: its depth, σ² and peak index are NaN whatever the
// threshold. Otherwise depth is NaN exactly where the threshold rejects the cell.
//
// One thread at a time, const calls included (finish() keeps scratch buffers). Reuse one accumulator across sweeps
// of the same geometry with reset(): its buffers stay allocated.
#include <map>
#include <vector>

#include <opencv2/core.hpp>

#include "depth/depth_map.hpp"
#include "depth/depth_threshold.hpp"
#include "depth/peak_moments.hpp"

namespace focusdepth {

class HeisenbergAccumulator {
 public:
  // fm_size: the focus-measure grid; num_planes: N (planes are 1..N, at most 65535); focus_distance_m: one positive,
  // finite distance per plane in plane order, strictly monotonic (either direction), or empty (index units).
  // Throws InputError on any other input.
  HeisenbergAccumulator(cv::Size fm_size, int num_planes, std::vector<double> focus_distance_m = {});

  // fm: CV_32F, single channel, fm_size, every value finite, >= 0 and <= max_focus_value().
  // frame (optional, for all_in_focus): the plane's single-channel CV_8U, CV_16U or CV_32F image at full resolution,
  // fm_size × stride give or take stride−1 pixels in each direction, the same size and type for every plane; give it
  // for every plane or for none.
  // Throws InputError naming the plane on a plane outside 1..N, a plane added twice or a malformed map or frame;
  // the accumulator is then unchanged.
  void add(int plane, const cv::Mat& fm, const cv::Mat& frame = cv::Mat());

  int planes_received() const { return received_count_; }
  bool complete() const { return received_count_ == num_planes_; }
  std::vector<int> missing_planes() const;  // ascending

  // The depth map of the planes received so far (at least one). refine: sub-frame Gaussian interpolation.
  DepthMap finish(const DepthThreshold& threshold, bool refine = true) const;
  // The same into `out`, reusing its buffers when they have the right size and type (a service that keeps one
  // DepthMap saves four fresh allocations, whose page faults cost more than the arithmetic). Nothing else may hold a
  // reference to those buffers.
  void finish(const DepthThreshold& threshold, bool refine, DepthMap& out) const;

  // Each full-resolution pixel from the plane that is sharpest in its focus-measure cell; the type of the frames
  // given; empty if none were given.
  cv::Mat all_in_focus() const;

  // Forget every plane (sizes and distances stay), ready for the next sweep. Buffers are kept for reuse.
  void reset();

  cv::Size fm_size() const { return fm_size_; }
  int num_planes() const { return num_planes_; }
  bool metric() const { return !distance_m_.empty(); }
  // The largest focus value add() takes: its square, summed with weights (i − centre)² over N planes, must stay
  // finite in float (6.5e15 for 200 planes; any real measure is far below; a larger one is a malformed map).
  float max_focus_value() const { return max_focus_value_; }
  // Maps held back because an earlier plane has not arrived yet (memory use: each is one fm map, plus its frame).
  std::size_t held_planes() const { return held_.size(); }

 private:
  struct HeldPlane {
    cv::Mat fm, frame;
  };
  // Everything folded so far, in plane order 1..next−1 (skipping holes only inside finish()).
  struct State {
    cv::Mat max_fm;   // CV_32F, running maximum; −1 before any plane
    cv::Mat arg;      // CV_32F, plane of the maximum (0 before any plane); float keeps the fold loop one lane width
    cv::Mat below;    // CV_32F, FM(arg−1), −1 when that plane was not received
    cv::Mat above;    // CV_32F, FM(arg+1), −1 until that plane is folded
    cv::Mat s0, s1, s2;  // CV_32F, Σ FM², Σ c·FM², Σ c²·FM² with c = i − centre (smaller terms, less cancellation)
    cv::Mat p0, p1, p2;  // CV_32F, PeakMoments relative to max_fm (peak_moments.hpp)
    cv::Mat low;         // CV_32F, running minimum: the curve's floor (FLT_MAX before any plane)
    cv::Mat aif;      // full-resolution all-in-focus, empty without frames
    cv::Mat last_fm;  // the last folded map (its plane is last_plane)
    int last_plane = 0;
    double n = 0, q1 = 0, q2 = 0;  // count, Σ c, Σ c² over folded planes
  };

  void validate(int plane, const cv::Mat& fm, const cv::Mat& frame) const;
  HeldPlane take_spare();
  void init_state(State& s) const;
  void fold(State& s, int plane, const cv::Mat& fm, const cv::Mat& frame) const;
  // The state with every held map folded in (a copy only when maps are held).
  const State& folded_view(State& scratch) const;
  void set_peak_axis();

  cv::Size fm_size_;
  int num_planes_;
  std::vector<double> distance_m_;
  std::vector<double> diopters_;  // 1 / distance, the abscissa of refinement
  double centre_;                 // (N + 1) / 2
  std::vector<double> peak_axis_;  // the axis of PeakMoments: diopters, or plane index without distances
  double axis_mid_ = 0;            // its middle; abscissa_ = peak_axis_ − axis_mid_
  std::vector<double> abscissa_, weight_;
  float max_focus_value_;

  State state_;
  int next_plane_ = 1;  // lowest plane not folded yet
  std::map<int, HeldPlane> held_;
  std::vector<HeldPlane> spare_;  // buffers of held maps already folded, reused (kept across reset())
  mutable cv::Mat log_below_, log_above_;  // finish() scratch, kept so that repeated finishes allocate nothing
  std::vector<bool> received_;
  int received_count_ = 0;
  // All-in-focus geometry, fixed by the first frame.
  bool frames_given_ = false;
  cv::Size frame_size_;
  int frame_type_ = -1;
  int stride_ = 0;
};

}  // namespace focusdepth
