#pragma once
// The focus-curve fit for a known kernel width w, by variable projection (thesis §3.3.4 with the width shared by the
// map, FocusCurveFitOptions::shared_width): for a fixed inverse distance u the model a·g(x_k; u, w) + b is linear in
// the gain a and the offset b, so their least-squares values and the residual are closed form. With the centred
// kernel values c_k = g_k − ḡ,
//     Cgg = Σ c_k²,  Cgy = Σ c_k·y_k,  Cyy = Σ (y_k − ȳ)²:   a = Cgy / Cgg,  b = ȳ − a·ḡ,  SSR(u) = Cyy − Cgy²/Cgg,
// and the fit is a search over u alone.
//
// g(x_k; u, w) depends on the planes, w and u but not on the pixel, so for a grid of u it is tabulated once per map
// (c_k and 1/Cgg per node); a pixel then costs one n-term dot product per searched node and no kernel evaluation. The
// grid is uniform over the sweep's diopter range, nodes_per_width nodes per kernel width w/s (s: blur per diopter,
// BlurProfile; w/s is the defocus that blurs by w, the curve's half width), since that, not the plane gap, is the
// scale the curve varies on. The search visits every kSearchStride-th node. A pixel is searched over the
// bracket of its highest sample k, [x_{k−1}, x_{k+1}]: σ of eq. 3.25 grows with |Δ| on either side of focus, so a
// surface beyond x_{k+1} would have sampled higher at x_{k+1} than at x_k. Within the bracket the search is global
// (no start to choose, no second minimum on the other side of the sampled peak to miss); the best node is refined by
// the parabola through it and its two neighbours, then by Gauss–Newton steps on the projected problem (Golub–Pereyra):
// with r the residual at the projected optimum and v the part of ∂g/∂u orthogonal to span(g, 1),
//     Δu = Σ r_k·∂g_k/∂u / (a·Σ v_k²)        (r ⟂ span(g, 1), so Σ r_k v_k = Σ r_k ∂g_k/∂u),
// a step being kept only when it lowers the SSR. a·²Σ v_k² is also the Schur complement of (a, b) in JᵀJ, so
// var(u) = noise² / (a²·Σ v_k²) is the Gauss–Newton variance of u with a, b free (FocusCurveFit::stderr_dpt).
//
// Off the nodes, kernel() gives g and ∂g/∂u from the table too: the cubic Hermite interpolant of the tabulated g and
// ∂g/∂u on the node interval around u (error O(h⁴) in the node spacing h; tested against the model). So a pixel's
// fit evaluates no log or exp at all, which is what the per-pixel cost of the full path is mostly made of.
#include <array>
#include <cstddef>
#include <vector>

#include "depth/model/focus_curve_model.hpp"

namespace focusdepth {

class FocusCurveProfile {
 public:
  // The search's node spacing: a third of the kernel width at the default 12 nodes per width.
  static constexpr std::size_t kSearchStride = 4;
  // The grid is capped at this many nodes (a very narrow kernel over a long sweep gets a coarser table).
  static constexpr std::size_t kMaxNodes = 1 << 14;

  // plane_dpt: monotonic (either direction), at least 2 planes; width_px > 0; nodes_per_width >= kSearchStride.
  // Throws std::invalid_argument otherwise (FocusCurveFitter checks its options first).
  FocusCurveProfile(const FocusCurveModel& model, const std::vector<double>& plane_dpt, double width_px,
                    int nodes_per_width);

  struct Minimum {
    double inverse_distance_dpt = 0;  // u
    double gain = 0, offset = 0;      // a, b: the least-squares values at u
    double ssr = 0;                   // Σ r_k² at u
    double schur_uu = 0;              // a²·Σ v_k²: 1/[(JᵀJ)⁻¹]_uu in (u, a, b)
    int steps = 0;                    // Gauss–Newton steps taken
    bool found = false;               // false: no node of the bracket gives a > 0 (a dip or a flat curve)
  };
  // y: one value per plane (plane order); peak_plane: the index of its largest value; at most max_steps
  // Gauss–Newton steps. g, dg_du (n each, scratch): the kernel at the returned u on return.
  Minimum minimise(const double* y, std::size_t peak_plane, int max_steps, double* g, double* dg_du) const;

  // minimise() of two curves at once, each with the result minimise() gives it alone: the same arithmetic in the same
  // order, each curve on one of two SIMD lanes through the Gauss–Newton polish (most of a fit's cost; the search stays
  // per curve). y, g, dg_du as for minimise, per curve; scratch: room for 10·n doubles.
  std::array<Minimum, 2> minimise_pair(const std::array<const double*, 2>& y,
                                       const std::array<std::size_t, 2>& peak_plane, int max_steps,
                                       const std::array<double*, 2>& g, const std::array<double*, 2>& dg_du,
                                       double* scratch) const;

  // g(x_k; u, w) and ∂g/∂u for every plane k into g[0..n) and dg_du[0..n); u is clamped to the planes' range.
  void kernel(double u, double* g, double* dg_du) const;

  double width_px() const { return width_px_; }
  std::size_t num_nodes() const { return node_u_.size(); }

 private:
  std::size_t node_at_or_below(double u) const;
  // minimise()'s search: the best node of the bracket refined by its parabola's vertex; false when there is no bump.
  struct SearchStart {
    double u = 0, mean_y = 0, cyy = 0;
    bool found = false;
  };
  SearchStart search(const double* y, std::size_t peak_plane) const;
  // The same start, computed without a branch per node (minimise_pair's).
  SearchStart search_branchless(const double* y, std::size_t peak_plane) const;
  // The search's parts: the curve's mean and Cyy and the bracket's first and last node; the start at the best node
  // from the explained part there and at its searched neighbours (−1 where there is none).
  struct Bracket {
    double mean_y = 0, cyy = 0;
    std::size_t first = 0, last = 0;
  };
  Bracket bracket(const double* y, std::size_t peak_plane) const;
  SearchStart refine(const Bracket& b, std::size_t best, const double (&explained)[3]) const;
  // minimise()'s Gauss–Newton polish from the search's start.
  Minimum polish(const double* y, const SearchStart& start, int max_steps, double* g, double* dg_du) const;
  // The cubic Hermite interval of u (node at or below it) and its basis and derivative weights, as kernel() uses them.
  struct Hermite {
    std::size_t node;
    std::array<double, 4> h, d;  // h00, h10, h01, h11 and d00, d10, d01, d11 (the d·0 ones divided by the spacing)
  };
  Hermite hermite_at(double u) const;
  // minimise_pair()'s lanes: kernel() and the projection of both curves, interleaved (x[2k + lane]).
  void kernel_pair(const std::array<double, 2>& u, double* G, double* D) const;
  std::array<Minimum, 2> project_pair(const double* Y, const double* G, const double* D,
                                      const std::array<SearchStart, 2>& start) const;
  // Cgy = Σ_k c_k·y_k at the searched nodes first, first + kSearchStride, … (count of them) into cgy, which has room
  // for count rounded up to kSearchLanes.
  static constexpr std::size_t kSearchLanes = 8;
  static constexpr std::size_t kSearchBlock = 8 * kSearchLanes;  // searched nodes whose Cgy are computed together
  void search_cgy(const double* y, std::size_t first, std::size_t count, double* cgy) const;

  std::size_t n_;  // planes
  double width_px_;
  std::vector<double> plane_dpt_;
  double u0_, h_;                   // node j is at u0_ + j·h_
  std::vector<double> node_u_;      // grid node diopters
  std::vector<double> g_, dg_du_;   // node-major: g_k and ∂g_k/∂u at each node
  std::vector<double> centred_;     // node-major: c_k = g_k − ḡ for each node
  std::vector<double> mean_g_;      // ḡ per node
  std::vector<double> inv_cgg_;     // 1 / Cgg per node (0 where the kernel is flat over the planes)
  // centred_ again, split by node phase j mod kSearchStride and plane-major within a phase: the search's nodes of one
  // phase are adjacent for each plane, so the Cgy of several nodes accumulate side by side (SIMD, no dependency
  // chain through the n terms of one node) in the same order of k as a node's own sum, so with the same result.
  std::vector<double> search_;
  std::array<std::size_t, kSearchStride> phase_offset_{}, phase_nodes_{};
  // inv_cgg_ in the same phase order (phase p's nodes from phase_node_offset_[p]).
  std::vector<double> search_inv_cgg_;
  std::array<std::size_t, kSearchStride> phase_node_offset_{};
};

}  // namespace focusdepth
