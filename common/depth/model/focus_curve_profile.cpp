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
  FocusCurveProfile::Minimum m;
  if (!(cgg > 1e-300) || !(cgy > 0)) return m;
  m.found = true;
  m.gain = cgy / cgg;
  m.offset = mean_y - m.gain * mean_g;
  m.ssr = std::max(0.0, cyy - cgy * cgy / cgg);
  m.schur_uu = m.gain * m.gain * std::max(0.0, cdd - cgd * cgd / cgg);  // Σ v² = Σ d² − (Σ c·d)²/Σ c²
  return m;
}

}  // namespace

FocusCurveProfile::Minimum FocusCurveProfile::minimise(const double* y, std::size_t peak_plane, int max_steps,
                                                      double* g, double* dg_du) const {
  double mean_y = 0;
  for (std::size_t k = 0; k < n_; ++k) mean_y += y[k];
  mean_y /= static_cast<double>(n_);
  double cyy = 0;
  for (std::size_t k = 0; k < n_; ++k) cyy += (y[k] - mean_y) * (y[k] - mean_y);

  // Searched nodes of the bracket [x_{k−1}, x_{k+1}] (either direction), every kSearchStride-th from its low end.
  const double x_a = plane_dpt_[peak_plane == 0 ? 0 : peak_plane - 1], x_b = plane_dpt_[std::min(peak_plane + 1, n_ - 1)];
  const std::size_t first = node_at_or_below(std::min(x_a, x_b));
  const std::size_t last = std::min(node_at_or_below(std::max(x_a, x_b)) + 1, node_u_.size() - 1);
  // SSR = Cyy − Cgy²/Cgg is smallest where the explained part Cgy²/Cgg is largest, among nodes with a = Cgy/Cgg > 0.
  double explained[3] = {-1, -1, -1};  // at best − 1, best, best + 1
  std::size_t best = last + 1;
  double best_explained = -1, prev_explained = -1;
  constexpr std::size_t kBlock = 8 * kSearchLanes;  // searched nodes whose Cgy are computed together
  double block_cgy[kBlock];
  for (std::size_t block = first; block <= last; block += kBlock * kSearchStride) {
    const std::size_t count = std::min(kBlock, (last - block) / kSearchStride + 1);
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
  if (best > last || !(cyy > 0) || !(best_explained > 1e-12 * cyy)) return {};  // flat: Cgy is rounding only
  double u = node_u_[best];
  // The vertex of the parabola through the explained part at the best node and its searched neighbours;
  // gaussian_vertex takes the values relative to the centre and needs them concave, which a maximum is.
  if (best > first && explained[0] > 0 && explained[2] > 0) {
    const auto v = gaussian_vertex(node_u_[best - kSearchStride], explained[0] - explained[1], node_u_[best],
                                   node_u_[best + kSearchStride], explained[2] - explained[1]);
    if (v) u = *v;
  }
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

void FocusCurveProfile::kernel(double u, double* g, double* dg_du) const {
  const std::size_t j = node_at_or_below(u);
  const double s = std::clamp((u - node_u_[j]) / h_, 0.0, 1.0);
  // Cubic Hermite basis on [node j, node j + 1] in s ∈ [0, 1], and its derivative (÷ h for d/du).
  const double h = h_, s2 = s * s, s3 = s2 * s;
  const double h00 = 2 * s3 - 3 * s2 + 1, h10 = s3 - 2 * s2 + s, h01 = -2 * s3 + 3 * s2, h11 = s3 - s2;
  const double d00 = (6 * s2 - 6 * s) / h, d10 = 3 * s2 - 4 * s + 1, d01 = (-6 * s2 + 6 * s) / h, d11 = 3 * s2 - 2 * s;
  const double* g0 = &g_[j * n_];
  const double* g1 = g0 + n_;
  const double* e0 = &dg_du_[j * n_];
  const double* e1 = e0 + n_;
  for (std::size_t k = 0; k < n_; ++k) {
    g[k] = h00 * g0[k] + h * (h10 * e0[k] + h11 * e1[k]) + h01 * g1[k];
    dg_du[k] = d00 * g0[k] + d10 * e0[k] + d11 * e1[k] + d01 * g1[k];
  }
}

}  // namespace focusdepth
