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
// Order independence, exactly (bit for bit). Floating-point sums depend on the order of their terms, so maps are
// folded in plane order: every map is copied when it arrives and held until its batch (kFoldBatch consecutive planes,
// 1–8, 9–16, …, fixed by the plane numbers) is complete and every earlier batch is folded. A batch is folded row by
// row with each group of cells' state in registers for all its planes, so the state is loaded and stored once per
// batch, not per plane (bench_depth: this and the division-free peak moments took accumulate from ~1.8× back to ~1.2×
// the cost before the auto rule). In-order arrival holds at most kFoldBatch − 1 maps (the last add() of a sweep folds
// the rest); a few workers' jitter holds a few more; reverse order, or a plane lost early, holds the rest of the sweep.
// finish() on a sweep with holes folds the held maps past each hole, in plane order and in the same batches, into a
// copy of the state, and the result depends only on the set of maps received, never on their order.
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
// Confidence: the estimated probability that the depth is within 5 % of the truth (confidence_calibration.hpp,
// docs/confidence.md), from the cell's peak-to-floor ratio, the compactness of its peak and whether the peak is cut
// off by the sweep's end (then 0), the same for every threshold. It is 0 wherever depth is unknown.
//
// A cell whose curve is all zero (no texture at all) has no peak: its depth, σ² and peak index are NaN whatever the
// threshold. Otherwise depth is NaN exactly where the threshold rejects the cell.
//
// One thread at a time, const calls included (finish() keeps scratch buffers). Reuse one accumulator across sweeps
// of the same geometry with reset(): its buffers stay allocated.
#include <algorithm>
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

  // Threads the latency-bound work runs on, the caller's included: finish(), and the fold of the batch that
  // completes the sweep (the last add()). At most OpenCV's thread count (cv::getNumThreads, so a caller that runs many
  // sweeps in parallel with cv::setNumThreads(1) gets one), as the model fit's. Each cell is computed alone, so the
  // results do not depend on it (tested). 2: both cores of the target; 1: all on the caller.
  void set_threads(int threads) { threads_ = std::max(1, threads); }
  int threads() const { return threads_; }

  // Forget every plane (sizes and distances stay), ready for the next sweep. Buffers are kept for reuse.
  void reset();

  cv::Size fm_size() const { return fm_size_; }
  int num_planes() const { return num_planes_; }
  bool metric() const { return !distance_m_.empty(); }
  // The largest focus value add() takes: its square, summed with weights (i − centre)² over N planes, must stay
  // finite in float (6.5e15 for 200 planes; any real measure is far below; a larger one is a malformed map).
  float max_focus_value() const { return max_focus_value_; }
  // Planes folded together (see the order note above).
  static constexpr std::size_t kFoldBatch = 8;
  // Maps held back until their batch is complete and every earlier batch folded (memory use: each is one fm map,
  // plus its frame).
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
    cv::Mat p0, p1, p2;  // CV_32F, PeakMoments relative to 2^e, e max_fm's exponent (peak_moments.hpp; finish()
                         // rescales them to max_fm)
    cv::Mat low;         // CV_32F, running minimum: the curve's floor (FLT_MAX before any plane)
    cv::Mat aif;      // full-resolution all-in-focus, empty without frames
    cv::Mat last_fm;  // the last folded map (its plane is last_plane): the buffer of its held copy
    int last_plane = 0;
    double n = 0, q1 = 0, q2 = 0;  // count, Σ c, Σ c² over folded planes
  };

  void validate(int plane, const cv::Mat& fm, const cv::Mat& frame) const;
  std::map<int, HeldPlane>::node_type take_spare(int plane);
  static std::map<int, HeldPlane>::node_type new_held_node(int plane);
  void init_state(State& s) const;
  void fold(State& s, const std::vector<int>& planes, const std::vector<const HeldPlane*>& maps, int threads) const;
  int finish_threads() const;
  void fold_ready();
  // The state with every held map folded in (a copy only when maps are held).
  const State& folded_view(State& scratch) const;
  void set_peak_axis();
  double cell_confidence(int k, double d, float log_peak_to_floor, const PeakMoments& m, bool auto_ok) const;

  cv::Size fm_size_;
  int num_planes_;
  std::vector<double> distance_m_;
  std::vector<double> diopters_;  // 1 / distance, the abscissa of refinement
  double centre_;                 // (N + 1) / 2
  std::vector<double> peak_axis_;  // the axis of PeakMoments: diopters, or plane index without distances
  double axis_mid_ = 0;            // its middle; abscissa_ = peak_axis_ − axis_mid_
  std::vector<double> abscissa_, weight_;
  float max_focus_value_;
  int threads_ = 2;

  State state_;
  int next_plane_ = 1;  // lowest plane not folded yet
  std::map<int, HeldPlane> held_;
  // Nodes of held maps already folded, with their buffers, reused (kept across reset()): after the first sweep a
  // plane allocates nothing (tests/unit/hot_paths).
  std::vector<std::map<int, HeldPlane>::node_type> spare_;
  std::vector<int> batch_planes_;  // fold_ready()'s batch, capacity kFoldBatch
  std::vector<const HeldPlane*> batch_maps_;
  // finish() scratch, kept so that repeated finishes allocate nothing.
  mutable cv::Mat log_below_, log_above_, moments_factor_, log_ratio_;
  std::vector<bool> received_;
  int received_count_ = 0;
  // All-in-focus geometry, fixed by the first frame.
  bool frames_given_ = false;
  cv::Size frame_size_;
  int frame_type_ = -1;
  int stride_ = 0;
};

}  // namespace focusdepth
