#include "depth/model/focus_curve_profile.hpp"

#include <algorithm>
#include <cstring>
#include <stdexcept>

#include "depth/gaussian_peak.hpp"

namespace focusdepth {

FocusCurveProfile::FocusCurveProfile(const FocusCurveModel& model, const std::vector<double>& plane_dpt,
                                     double width_px, int nodes_per_width)
    : n_(plane_dpt.size()), width_px_(width_px), plane_dpt_(plane_dpt) {
  if (n_ < 2 || nodes_per_width < static_cast<int>(kSearchStride) || !(width_px > 0)) {
    throw std::invalid_argument("FocusCurveProfile: needs 2 planes, a positive width and enough nodes per width");
  }
  const auto [lo, hi] = std::minmax_element(plane_dpt.begin(), plane_dpt.end());
  const double range = *hi - *lo;
  const double kernel_width_dpt = width_px / model.blur().scale_px_per_dpt;
  const std::size_t intervals = std::clamp<std::size_t>(
      static_cast<std::size_t>(std::ceil(range / kernel_width_dpt * nodes_per_width)), kSearchStride, kMaxNodes - 1);
  u0_ = *lo;
  h_ = range / static_cast<double>(intervals);
  for (std::size_t j = 0; j <= intervals; ++j) node_u_.push_back(u0_ + h_ * static_cast<double>(j));
  node_u_.back() = *hi;
  centred_.resize(node_u_.size() * n_);
  g_.resize(node_u_.size() * n_);
  dg_du_.resize(node_u_.size() * n_);
  mean_g_.resize(node_u_.size());
  inv_cgg_.resize(node_u_.size());
  for (std::size_t j = 0; j < node_u_.size(); ++j) {
    double* c = &centred_[j * n_];
    double mean = 0;
    for (std::size_t k = 0; k < n_; ++k) {
      const auto v = model.kernel(plane_dpt[k], node_u_[j], width_px);
      g_[j * n_ + k] = v.g;
      dg_du_[j * n_ + k] = v.dg_du;
      mean += (c[k] = v.g);
    }
    mean /= static_cast<double>(n_);
    double cgg = 0;
    for (std::size_t k = 0; k < n_; ++k) {
      c[k] -= mean;
      cgg += c[k] * c[k];
    }
    mean_g_[j] = mean;
    inv_cgg_[j] = cgg > 1e-300 ? 1.0 / cgg : 0.0;
  }
  search_.assign(centred_.size() + kSearchLanes, 0.0);  // padded for search_cgy's last block
  std::size_t offset = 0;
  for (std::size_t p = 0; p < kSearchStride; ++p) {
    const std::size_t nodes = p < node_u_.size() ? (node_u_.size() - 1 - p) / kSearchStride + 1 : 0;
    phase_offset_[p] = offset;
    phase_nodes_[p] = nodes;
    for (std::size_t i = 0; i < nodes; ++i)
      for (std::size_t k = 0; k < n_; ++k) search_[offset + k * nodes + i] = centred_[(p + i * kSearchStride) * n_ + k];
    offset += nodes * n_;
    phase_node_offset_[p] = search_inv_cgg_.size();
    for (std::size_t i = 0; i < nodes; ++i) search_inv_cgg_.push_back(inv_cgg_[p + i * kSearchStride]);
  }
}

namespace {

// Two doubles side by side (GCC/Clang vector extension: SSE2 on the baseline x86-64, NEON on arm64). Lane-wise
// multiply then add, as the scalar code, so the sums are the same.
using Pair = double __attribute__((vector_size(16)));
Pair load_pair(const double* p) {
  Pair v;
  std::memcpy(&v, p, sizeof v);
  return v;
}
Pair broadcast(double v) { return Pair{v, v}; }
Pair lanes(double a, double b) { return Pair{a, b}; }
void store_pair(double* p, Pair v) { std::memcpy(p, &v, sizeof v); }

}  // namespace

void FocusCurveProfile::search_cgy(const double* y, std::size_t first, std::size_t count, double* cgy) const {
  const std::size_t p = first % kSearchStride, nodes = phase_nodes_[p];
  const double* block = &search_[phase_offset_[p] + first / kSearchStride];
  // kSearchLanes nodes at a time, their sums held in registers over the n planes; the lanes past count read into
  // the next row or the padding and are not used.
  static_assert(kSearchLanes == 8);
  for (std::size_t i = 0; i < count; i += kSearchLanes, block += kSearchLanes, cgy += kSearchLanes) {
    Pair a0{}, a1{}, a2{}, a3{};
    const double* c = block;
    for (std::size_t k = 0; k < n_; ++k, c += nodes) {
      const Pair yk{y[k], y[k]};
      a0 += load_pair(c) * yk;
      a1 += load_pair(c + 2) * yk;
      a2 += load_pair(c + 4) * yk;
      a3 += load_pair(c + 6) * yk;
    }
    std::memcpy(cgy, &a0, sizeof a0);
    std::memcpy(cgy + 2, &a1, sizeof a1);
    std::memcpy(cgy + 4, &a2, sizeof a2);
    std::memcpy(cgy + 6, &a3, sizeof a3);
  }
}

std::size_t FocusCurveProfile::node_at_or_below(double u) const {
  const double t = (u - u0_) / h_;
  if (!(t > 0)) return 0;
  return std::min(static_cast<std::size_t>(t), node_u_.size() - 2);
}

namespace {

// The tail of the projection: a, b, SSR and a²Σv² from ḡ and the centred sums.
FocusCurveProfile::Minimum project_sums(double mean_g, double cgg, double cgy, double cgd, double cdd, double mean_y,
                                        double cyy) {
  FocusCurveProfile::Minimum m;
  if (!(cgg > 1e-300) || !(cgy > 0)) return m;
  m.found = true;
  m.gain = cgy / cgg;
  m.offset = mean_y - m.gain * mean_g;
  m.ssr = std::max(0.0, cyy - cgy * cgy / cgg);
  m.schur_uu = m.gain * m.gain * std::max(0.0, cdd - cgd * cgd / cgg);  // Σ v² = Σ d² − (Σ c·d)²/Σ c²
  return m;
}

// a, b, SSR and a²Σv² of the curve y at the kernel values g, dg_du (n each); mean_y, cyy as for the grid.
FocusCurveProfile::Minimum project(const double* y, const double* g, const double* dg_du, std::size_t n,
                                   double mean_y, double cyy) {
  double mean_g = 0, mean_d = 0;
  for (std::size_t k = 0; k < n; ++k) {
    mean_g += g[k];
    mean_d += dg_du[k];
  }
  mean_g /= static_cast<double>(n);
  mean_d /= static_cast<double>(n);
  double cgg = 0, cgy = 0, cgd = 0, cdd = 0;
  for (std::size_t k = 0; k < n; ++k) {
    const double c = g[k] - mean_g, d = dg_du[k] - mean_d;
    cgg += c * c;
    cgy += c * y[k];
    cgd += c * d;
    cdd += d * d;
  }
  return project_sums(mean_g, cgg, cgy, cgd, cdd, mean_y, cyy);
}

}  // namespace

FocusCurveProfile::Bracket FocusCurveProfile::bracket(const double* y, std::size_t peak_plane) const {
  Bracket b;
  for (std::size_t k = 0; k < n_; ++k) b.mean_y += y[k];
  b.mean_y /= static_cast<double>(n_);
  for (std::size_t k = 0; k < n_; ++k) b.cyy += (y[k] - b.mean_y) * (y[k] - b.mean_y);
  // Searched nodes of the bracket [x_{k−1}, x_{k+1}] (either direction), every kSearchStride-th from its low end.
  const double x_a = plane_dpt_[peak_plane == 0 ? 0 : peak_plane - 1], x_b = plane_dpt_[std::min(peak_plane + 1, n_ - 1)];
  b.first = node_at_or_below(std::min(x_a, x_b));
  b.last = std::min(node_at_or_below(std::max(x_a, x_b)) + 1, node_u_.size() - 1);
  return b;
}

FocusCurveProfile::SearchStart FocusCurveProfile::refine(const Bracket& b, std::size_t best,
                                                         const double (&explained)[3]) const {
  const double best_explained = explained[1];
  if (best > b.last || !(b.cyy > 0) || !(best_explained > 1e-12 * b.cyy)) return {};  // flat: Cgy is rounding only
  SearchStart start{node_u_[best], b.mean_y, b.cyy, true};
  // The vertex of the parabola through the explained part at the best node and its searched neighbours;
  // gaussian_vertex takes the values relative to the centre and needs them concave, which a maximum is.
  if (best > b.first && explained[0] > 0 && explained[2] > 0) {
    const auto v = gaussian_vertex(node_u_[best - kSearchStride], explained[0] - explained[1], node_u_[best],
                                   node_u_[best + kSearchStride], explained[2] - explained[1]);
    if (v) start.u = *v;
  }
  return start;
}

FocusCurveProfile::SearchStart FocusCurveProfile::search(const double* y, std::size_t peak_plane) const {
  const Bracket b = bracket(y, peak_plane);
  const std::size_t first = b.first, last = b.last;
  // SSR = Cyy − Cgy²/Cgg is smallest where the explained part Cgy²/Cgg is largest, among nodes with a = Cgy/Cgg > 0.
  double explained[3] = {-1, -1, -1};  // at best − 1, best, best + 1
  std::size_t best = last + 1;
  double best_explained = -1, prev_explained = -1;
  double block_cgy[kSearchBlock];
  for (std::size_t block = first; block <= last; block += kSearchBlock * kSearchStride) {
    const std::size_t count = std::min(kSearchBlock, (last - block) / kSearchStride + 1);
    search_cgy(y, block, count, block_cgy);
    for (std::size_t i = 0; i < count; ++i) {
      const std::size_t j = block + i * kSearchStride;
      const double cgy = block_cgy[i];
      const double e = cgy > 0 ? cgy * cgy * inv_cgg_[j] : -1.0;
      if (e > best_explained) {
        best = j;
        best_explained = e;
        explained[0] = prev_explained;
        explained[1] = e;
        explained[2] = -1;
      } else if (j == best + kSearchStride) {
        explained[2] = e;
      }
      prev_explained = e;
    }
  }
  return refine(b, best, explained);
}

// search() without its branches: the explained part of a block's nodes in one pass, their first maximum by selects,
// the two neighbours of the best node recomputed (the same sum over k as search_cgy's, so the same values).
FocusCurveProfile::SearchStart FocusCurveProfile::search_branchless(const double* y, std::size_t peak_plane) const {
  const Bracket b = bracket(y, peak_plane);
  const std::size_t first = b.first, last = b.last;
  // kChains running maxima over the nodes i ≡ c (mod kChains), so that no select waits for the one before; the first
  // of equal maxima wins in each, and across them (the smallest node index), as in search().
  constexpr std::size_t kChains = 4;
  std::array<std::size_t, kChains> chain_best;
  chain_best.fill(last + 1);
  std::array<double, kChains> chain_explained{-1, -1, -1, -1};
  double block_cgy[kSearchBlock], block_explained[kSearchBlock + kChains];
  for (std::size_t block = first; block <= last; block += kSearchBlock * kSearchStride) {
    const std::size_t count = std::min(kSearchBlock, (last - block) / kSearchStride + 1);
    search_cgy(y, block, count, block_cgy);
    const std::size_t p = block % kSearchStride;
    const double* inv_cgg = &search_inv_cgg_[phase_node_offset_[p] + block / kSearchStride];
    // Two nodes at a time, by a select (a branch on the sign of Cgy mispredicts); the lanes past count are never
    // better.
    const Pair none = broadcast(-1.0);
    for (std::size_t i = 0; i < count; i += 2) {
      const Pair cgy = i + 1 < count ? load_pair(block_cgy + i) : Pair{block_cgy[i], 0.0};
      const Pair inv = i + 1 < count ? load_pair(inv_cgg + i) : Pair{inv_cgg[i], 0.0};
      store_pair(block_explained + i, cgy > 0 ? cgy * cgy * inv : none);
    }
    for (std::size_t i = count; i < count + kChains; ++i) block_explained[i] = -1.0;
    for (std::size_t i = 0; i < count; i += kChains) {
      for (std::size_t c = 0; c < kChains; ++c) {
        const double e = block_explained[i + c];
        const bool better = e > chain_explained[c];
        chain_explained[c] = better ? e : chain_explained[c];
        chain_best[c] = better ? block + (i + c) * kSearchStride : chain_best[c];
      }
    }
  }
  std::size_t best = chain_best[0];
  double best_explained = chain_explained[0];
  for (std::size_t c = 1; c < kChains; ++c) {
    if (chain_explained[c] > best_explained || (chain_explained[c] == best_explained && chain_best[c] < best)) {
      best = chain_best[c];
      best_explained = chain_explained[c];
    }
  }
  const auto explained_at = [&](std::size_t j) {
    const double* c = &centred_[j * n_];
    double cgy = 0;
    for (std::size_t k = 0; k < n_; ++k) cgy += c[k] * y[k];
    return cgy > 0 ? cgy * cgy * inv_cgg_[j] : -1.0;
  };
  const double explained[3] = {
      best <= last && best > first ? explained_at(best - kSearchStride) : -1.0, best_explained,
      best <= last && best + kSearchStride <= last ? explained_at(best + kSearchStride) : -1.0};
  return refine(b, best, explained);
}

FocusCurveProfile::Minimum FocusCurveProfile::minimise(const double* y, std::size_t peak_plane, int max_steps,
                                                       double* g, double* dg_du) const {
  const SearchStart start = search(y, peak_plane);
  return start.found ? polish(y, start, max_steps, g, dg_du) : Minimum{};
}

FocusCurveProfile::Minimum FocusCurveProfile::polish(const double* y, const SearchStart& start, int max_steps,
                                                     double* g, double* dg_du) const {
  const double mean_y = start.mean_y, cyy = start.cyy;
  double u = start.u;
  kernel(u, g, dg_du);
  Minimum m = project(y, g, dg_du, n_, mean_y, cyy);
  m.inverse_distance_dpt = u;
  const double u_min = std::min(node_u_.front(), node_u_.back()), u_max = std::max(node_u_.front(), node_u_.back());
  for (int step = 0; m.found && step < max_steps && m.schur_uu > 0; ++step) {
    double rd = 0;
    for (std::size_t k = 0; k < n_; ++k) rd += (y[k] - m.gain * g[k] - m.offset) * dg_du[k];
    const double next_u = std::clamp(u + m.gain * rd / m.schur_uu, u_min, u_max);  // Δu = Σ r g' / (a Σ v²)
    if (std::abs(next_u - u) < 1e-9) break;
    kernel(next_u, g, dg_du);
    Minimum next = project(y, g, dg_du, n_, mean_y, cyy);
    if (!next.found || next.ssr >= m.ssr) {
      kernel(u, g, dg_du);  // keep the better point and its kernel values
      break;
    }
    next.inverse_distance_dpt = u = next_u;
    next.steps = m.steps + 1;
    m = next;
  }
  return m;
}

FocusCurveProfile::Hermite FocusCurveProfile::hermite_at(double u) const {
  const std::size_t j = node_at_or_below(u);
  const double s = std::clamp((u - node_u_[j]) / h_, 0.0, 1.0);
  // Cubic Hermite basis on [node j, node j + 1] in s ∈ [0, 1], and its derivative (÷ h for d/du).
  const double h = h_, s2 = s * s, s3 = s2 * s;
  return {j,
          {2 * s3 - 3 * s2 + 1, s3 - 2 * s2 + s, -2 * s3 + 3 * s2, s3 - s2},
          {(6 * s2 - 6 * s) / h, 3 * s2 - 4 * s + 1, (-6 * s2 + 6 * s) / h, 3 * s2 - 2 * s}};
}

void FocusCurveProfile::kernel(double u, double* g, double* dg_du) const {
  const Hermite c = hermite_at(u);
  const double h = h_, h00 = c.h[0], h10 = c.h[1], h01 = c.h[2], h11 = c.h[3];
  const double d00 = c.d[0], d10 = c.d[1], d01 = c.d[2], d11 = c.d[3];
  const double* g0 = &g_[c.node * n_];
  const double* g1 = g0 + n_;
  const double* e0 = &dg_du_[c.node * n_];
  const double* e1 = e0 + n_;
  for (std::size_t k = 0; k < n_; ++k) {
    g[k] = h00 * g0[k] + h * (h10 * e0[k] + h11 * e1[k]) + h01 * g1[k];
    dg_du[k] = d00 * g0[k] + d10 * e0[k] + d11 * e1[k] + d01 * g1[k];
  }
}

// kernel() at u[0] and u[1], interleaved: G[2k + l] is g_k of lane l (and D likewise ∂g_k/∂u).
void FocusCurveProfile::kernel_pair(const std::array<double, 2>& u, double* G, double* D) const {
  const Hermite c0 = hermite_at(u[0]), c1 = hermite_at(u[1]);
  const Pair h = broadcast(h_);
  const Pair h00 = lanes(c0.h[0], c1.h[0]), h10 = lanes(c0.h[1], c1.h[1]), h01 = lanes(c0.h[2], c1.h[2]),
             h11 = lanes(c0.h[3], c1.h[3]);
  const Pair d00 = lanes(c0.d[0], c1.d[0]), d10 = lanes(c0.d[1], c1.d[1]), d01 = lanes(c0.d[2], c1.d[2]),
             d11 = lanes(c0.d[3], c1.d[3]);
  const double *a0 = &g_[c0.node * n_], *b0 = &g_[c1.node * n_];
  const double *a1 = &dg_du_[c0.node * n_], *b1 = &dg_du_[c1.node * n_];
  for (std::size_t k = 0; k < n_; ++k) {
    const Pair g0 = lanes(a0[k], b0[k]), g1 = lanes(a0[k + n_], b0[k + n_]);
    const Pair e0 = lanes(a1[k], b1[k]), e1 = lanes(a1[k + n_], b1[k + n_]);
    store_pair(G + 2 * k, h00 * g0 + h * (h10 * e0 + h11 * e1) + h01 * g1);
    store_pair(D + 2 * k, d00 * g0 + d10 * e0 + d11 * e1 + d01 * g1);
  }
}

// project() on two lanes: the same sums, in the same order, lane-wise.
std::array<FocusCurveProfile::Minimum, 2> FocusCurveProfile::project_pair(const double* Y, const double* G,
                                                                          const double* D,
                                                                          const std::array<SearchStart, 2>& s) const {
  Pair mean_g{}, mean_d{};
  for (std::size_t k = 0; k < n_; ++k) {
    mean_g += load_pair(G + 2 * k);
    mean_d += load_pair(D + 2 * k);
  }
  mean_g /= broadcast(static_cast<double>(n_));
  mean_d /= broadcast(static_cast<double>(n_));
  Pair cgg{}, cgy{}, cgd{}, cdd{};
  for (std::size_t k = 0; k < n_; ++k) {
    const Pair c = load_pair(G + 2 * k) - mean_g, d = load_pair(D + 2 * k) - mean_d;
    cgg += c * c;
    cgy += c * load_pair(Y + 2 * k);
    cgd += c * d;
    cdd += d * d;
  }
  return {project_sums(mean_g[0], cgg[0], cgy[0], cgd[0], cdd[0], s[0].mean_y, s[0].cyy),
          project_sums(mean_g[1], cgg[1], cgy[1], cgd[1], cdd[1], s[1].mean_y, s[1].cyy)};
}

std::array<FocusCurveProfile::Minimum, 2> FocusCurveProfile::minimise_pair(
    const std::array<const double*, 2>& y, const std::array<std::size_t, 2>& peak_plane, int max_steps,
    const std::array<double*, 2>& g, const std::array<double*, 2>& dg_du, double* scratch) const {
  const std::array<SearchStart, 2> start{search_branchless(y[0], peak_plane[0]),
                                         search_branchless(y[1], peak_plane[1])};
  if (!start[0].found || !start[1].found) {  // rare (a dip or a flat curve): the other curve alone
    std::array<Minimum, 2> m;
    for (std::size_t l = 0; l < 2; ++l)
      if (start[l].found) m[l] = polish(y[l], start[l], max_steps, g[l], dg_du[l]);
    return m;
  }
  const std::size_t n = n_;
  double *Y = scratch, *G = Y + 2 * n, *D = G + 2 * n, *next_G = D + 2 * n, *next_D = next_G + 2 * n;
  for (std::size_t k = 0; k < n; ++k) store_pair(Y + 2 * k, lanes(y[0][k], y[1][k]));
  std::array<double, 2> u{start[0].u, start[1].u};
  kernel_pair(u, G, D);
  std::array<Minimum, 2> m = project_pair(Y, G, D, start);
  m[0].inverse_distance_dpt = u[0];
  m[1].inverse_distance_dpt = u[1];
  const double u_min = std::min(node_u_.front(), node_u_.back()), u_max = std::max(node_u_.front(), node_u_.back());
  // polish()'s loop in lock step: a lane that stops keeps its point, the other goes on.
  std::array<bool, 2> active{true, true};
  for (int step = 0;; ++step) {
    for (std::size_t l = 0; l < 2; ++l) active[l] = active[l] && m[l].found && step < max_steps && m[l].schur_uu > 0;
    if (!active[0] && !active[1]) break;
    const Pair a = lanes(m[0].gain, m[1].gain), b = lanes(m[0].offset, m[1].offset);
    Pair rd{};
    for (std::size_t k = 0; k < n; ++k)
      rd += (load_pair(Y + 2 * k) - a * load_pair(G + 2 * k) - b) * load_pair(D + 2 * k);
    std::array<double, 2> next_u = u;
    for (std::size_t l = 0; l < 2; ++l) {
      if (!active[l]) continue;
      next_u[l] = std::clamp(u[l] + m[l].gain * rd[l] / m[l].schur_uu, u_min, u_max);
      if (std::abs(next_u[l] - u[l]) < 1e-9) {
        active[l] = false;
        next_u[l] = u[l];
      }
    }
    if (!active[0] && !active[1]) break;
    kernel_pair(next_u, next_G, next_D);
    std::array<Minimum, 2> next = project_pair(Y, next_G, next_D, start);
    for (std::size_t l = 0; l < 2; ++l) {
      if (!active[l]) continue;
      if (!next[l].found || next[l].ssr >= m[l].ssr) {
        active[l] = false;  // G, D still hold the kernel at u[l]
        continue;
      }
      for (std::size_t k = 0; k < n; ++k) {
        G[2 * k + l] = next_G[2 * k + l];
        D[2 * k + l] = next_D[2 * k + l];
      }
      next[l].inverse_distance_dpt = u[l] = next_u[l];
      next[l].steps = m[l].steps + 1;
      m[l] = next[l];
    }
  }
  for (std::size_t l = 0; l < 2; ++l) {
    for (std::size_t k = 0; k < n; ++k) {
      g[l][k] = G[2 * k + l];
      dg_du[l][k] = D[2 * k + l];
    }
  }
  return m;
}

}  // namespace focusdepth
