#include "calibration/focus_response.hpp"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <string>

#include "calibration/target_cells.hpp"
#include "config/config_error.hpp"
#include "depth/model/blur_profile.hpp"
#include "optics/two_lens_optics.hpp"

namespace focusdepth {
namespace {

constexpr std::size_t kMinNodes = 4;

struct Sample {
  std::size_t cell, sweep;
  double sigma_px, y;
};

std::vector<double> blur_nodes(double sigma_max, const FocusResponseOptions& o) {
  std::vector<double> nodes{0.0};
  while (nodes.back() < sigma_max)
    nodes.push_back(nodes.back() + std::max(o.node_step_px, o.node_growth * nodes.back()));
  return nodes;
}

// The piecewise-linear basis at σ: node i with weight 1 − t, node i + 1 with weight t (flat beyond the last).
struct Hat {
  std::size_t i;
  double t;
};
Hat hat(const std::vector<double>& nodes, double sigma) {
  if (sigma >= nodes.back()) return {nodes.size() - 2, 1.0};
  const std::size_t i =
      static_cast<std::size_t>(std::upper_bound(nodes.begin(), nodes.end(), sigma) - nodes.begin()) - 1;
  return {i, (sigma - nodes[i]) / (nodes[i + 1] - nodes[i])};
}
double at(const std::vector<double>& g, const Hat& h) { return (1.0 - h.t) * g[h.i] + h.t * g[h.i + 1]; }

// Weighted isotonic regression, non-increasing (pool adjacent violators).
void make_non_increasing(std::vector<double>& g, const std::vector<double>& weight) {
  struct Block {
    double value, weight;
    std::size_t count;
  };
  std::vector<Block> blocks;
  for (std::size_t i = 0; i < g.size(); ++i) {
    blocks.push_back({g[i], weight[i], 1});
    while (blocks.size() > 1 && blocks[blocks.size() - 2].value < blocks.back().value) {
      const Block b = blocks.back();
      blocks.pop_back();
      Block& a = blocks.back();
      a.value = (a.value * a.weight + b.value * b.weight) / (a.weight + b.weight);
      a.weight += b.weight;
      a.count += b.count;
    }
  }
  std::size_t i = 0;
  for (const Block& b : blocks)
    for (std::size_t k = 0; k < b.count; ++k) g[i++] = b.value;
}

struct ResponseFit {
  std::vector<double> g, stderr_g;
  double ssr = 0;
  std::size_t samples = 0;
};

// G for the samples whose sweep is not `left_out` (npos: all), as the header says.
ResponseFit fit_response(const std::vector<Sample>& all, std::size_t cells, const std::vector<double>& nodes,
                         std::size_t left_out, const FocusResponseOptions& o) {
  std::vector<Sample> samples;
  for (const Sample& s : all)
    if (s.sweep != left_out) samples.push_back(s);
  const std::size_t n = nodes.size();
  std::vector<Hat> hats;
  for (const Sample& s : samples) hats.push_back(hat(nodes, s.sigma_px));
  // Start: each cell's curve spans [0, 1] of the response.
  std::vector<double> a(cells, 0.0), b(cells, 0.0), lo(cells, 1e300), hi(cells, -1e300);
  for (const Sample& s : samples) {
    lo[s.cell] = std::min(lo[s.cell], s.y);
    hi[s.cell] = std::max(hi[s.cell], s.y);
  }
  for (std::size_t c = 0; c < cells; ++c) {
    a[c] = hi[c] > lo[c] ? hi[c] - lo[c] : 0.0;
    b[c] = hi[c] > lo[c] ? lo[c] : 0.0;
  }
  ResponseFit out;
  // Start: the pooled normalised curves against blur (the alternation's first G step would give the same).
  out.g.assign(n, 0.0);
  {
    std::vector<double> sum(n, 0.0), weight(n, 0.0);
    for (std::size_t k = 0; k < samples.size(); ++k) {
      const Sample& s = samples[k];
      if (!(a[s.cell] > 0)) continue;
      const double z = (s.y - b[s.cell]) / a[s.cell];
      sum[hats[k].i] += (1.0 - hats[k].t) * z;
      weight[hats[k].i] += 1.0 - hats[k].t;
      sum[hats[k].i + 1] += hats[k].t * z;
      weight[hats[k].i + 1] += hats[k].t;
    }
    for (std::size_t j = 0; j < n; ++j) out.g[j] = weight[j] > 0 ? sum[j] / weight[j] : (j > 0 ? out.g[j - 1] : 1.0);
    out.g[0] = out.g[1] = 1.0;
    out.g[n - 1] = 0.0;
  }
  // Gauss–Newton on (G, a_c, b_c) jointly, the cells' (a, b) eliminated by their 2×2 Schur complements: alternating
  // G and (a, b) converges very slowly here, because a cell's gain is tied to G only through the ratio of the few
  // blurs its sweep samples (the peak of a 2 px-spaced sweep is never sampled at σ = 0).
  // The gauge: G_0 = G_1 = 1 (flat at focus: g is even in σ, and the first 0.25 px change it by < 1 % for any
  // response here) and G_last = 0; free: G_2 .. G_{n−2}. σ = 0 itself is never sampled, so "1 in focus" has to be
  // an extrapolation, and the flat first interval is the one that does not overshoot.
  const auto pinned = [n](std::size_t j) { return j <= 1 || j + 1 == n; };
  const Eigen::Index free = static_cast<Eigen::Index>(n) - 3;
  const auto index = [](std::size_t j) { return static_cast<Eigen::Index>(j) - 2; };
  Eigen::MatrixXd reduced;
  for (int it = 0; it < o.iterations; ++it) {
    Eigen::MatrixXd u = Eigen::MatrixXd::Zero(free, free);
    Eigen::VectorXd eg = Eigen::VectorXd::Zero(free);
    std::vector<Eigen::MatrixXd> w(cells, Eigen::MatrixXd::Zero(free, 2));
    std::vector<Eigen::Matrix2d> v(cells, Eigen::Matrix2d::Zero());
    std::vector<Eigen::Vector2d> ec(cells, Eigen::Vector2d::Zero());
    for (std::size_t k = 0; k < samples.size(); ++k) {
      const Sample& s = samples[k];
      const Hat& h = hats[k];
      const double gk = at(out.g, h), r = a[s.cell] * gk + b[s.cell] - s.y;
      const Eigen::Vector2d jc(gk, 1.0);
      v[s.cell] += jc * jc.transpose();
      ec[s.cell] += jc * r;
      const std::size_t nodes_k[2] = {h.i, h.i + 1};
      const double phi[2] = {1.0 - h.t, h.t};
      for (int p = 0; p < 2; ++p) {
        if (pinned(nodes_k[p])) continue;
        const Eigen::Index jp = index(nodes_k[p]);
        const double jgp = a[s.cell] * phi[p];
        eg(jp) += jgp * r;
        w[s.cell].row(jp) += jgp * jc.transpose();
        for (int q = 0; q < 2; ++q) {
          if (!pinned(nodes_k[q])) u(jp, index(nodes_k[q])) += jgp * a[s.cell] * phi[q];
        }
      }
    }
    // The second-difference penalty λ·Σ (G_{j−1} − 2G_j + G_{j+1})² over all interior j, on the free nodes.
    const double lambda = o.smoothing * u.trace() / static_cast<double>(free);
    for (std::size_t j = 1; j + 1 < n; ++j) {
      const double d[3] = {1.0, -2.0, 1.0};
      double r = 0;
      for (int p = 0; p < 3; ++p) r += d[p] * out.g[j - 1 + static_cast<std::size_t>(p)];
      for (int p = 0; p < 3; ++p) {
        const std::size_t np = j - 1 + static_cast<std::size_t>(p);
        if (pinned(np)) continue;
        const Eigen::Index ip = index(np);
        eg(ip) += lambda * d[p] * r;
        for (int q = 0; q < 3; ++q) {
          const std::size_t nq = j - 1 + static_cast<std::size_t>(q);
          if (!pinned(nq)) u(ip, index(nq)) += lambda * d[p] * d[q];
        }
      }
    }
    reduced = u;
    Eigen::VectorXd rhs = -eg;
    std::vector<Eigen::Matrix2d> v_inv(cells);
    for (std::size_t c = 0; c < cells; ++c) {
      v[c].diagonal().array() += 1e-9;
      v_inv[c] = v[c].inverse();
      reduced -= w[c] * v_inv[c] * w[c].transpose();
      rhs += w[c] * v_inv[c] * ec[c];
    }
    reduced.diagonal().array() += 1e-9 * (1.0 + reduced.diagonal().maxCoeff());
    const Eigen::VectorXd dg = reduced.ldlt().solve(rhs);
    double step = 0;
    for (std::size_t j = 2; j + 1 < n; ++j) {
      out.g[j] += dg(index(j));
      step = std::max(step, std::abs(dg(index(j))));
    }
    for (std::size_t c = 0; c < cells; ++c) {
      const Eigen::Vector2d dp = -v_inv[c] * (ec[c] + w[c].transpose() * dg);
      a[c] += dp(0);
      b[c] += dp(1);
    }
    if (step < 1e-7) break;
  }
  // Monotone (blur never raises the response), in the gauge again, and (a, b) for that G.
  {
    std::vector<double> weight(n, 1e12);  // the gauge nodes stay
    for (std::size_t j = 2; j + 1 < n; ++j) weight[j] = std::max(reduced(index(j), index(j)), 1e-12);
    make_non_increasing(out.g, weight);
    const double top = out.g.front(), bottom = out.g.back(), span = top - bottom;
    for (double& g : out.g) g = span > 0 ? std::clamp((g - bottom) / span, 0.0, 1.0) : 0.0;
    out.g[0] = out.g[1] = 1.0;
    out.g[n - 1] = 0.0;
    std::vector<double> sgg(cells, 0), sg(cells, 0), sy(cells, 0), sgy(cells, 0), cnt(cells, 0);
    for (std::size_t k = 0; k < samples.size(); ++k) {
      const Sample& s = samples[k];
      const double g = at(out.g, hats[k]);
      sgg[s.cell] += g * g;
      sg[s.cell] += g;
      sy[s.cell] += s.y;
      sgy[s.cell] += g * s.y;
      cnt[s.cell] += 1;
    }
    for (std::size_t c = 0; c < cells; ++c) {
      const double det = cnt[c] * sgg[c] - sg[c] * sg[c];
      if (!(det > 1e-12)) continue;
      a[c] = (cnt[c] * sgy[c] - sg[c] * sy[c]) / det;
      b[c] = (sy[c] - a[c] * sg[c]) / cnt[c];
    }
  }
  out.samples = samples.size();
  for (std::size_t k = 0; k < samples.size(); ++k) {
    const Sample& s = samples[k];
    const double r = a[s.cell] * at(out.g, hats[k]) + b[s.cell] - s.y;
    out.ssr += r * r;
  }
  // The least-squares standard error of each free node: residual variance × the inverse reduced normal matrix's
  // diagonal (a and b free). The gauge nodes are exact by definition: their error is in the others relative to them.
  const double dof = static_cast<double>(samples.size()) - 2.0 * static_cast<double>(cells) - static_cast<double>(free);
  const double variance = dof > 0 ? out.ssr / dof : 0.0;
  out.stderr_g.assign(n, 0.0);
  const Eigen::MatrixXd inverse = reduced.ldlt().solve(Eigen::MatrixXd::Identity(free, free));
  for (std::size_t j = 2; j + 1 < n; ++j)
    out.stderr_g[j] = std::sqrt(std::max(0.0, variance * inverse(index(j), index(j))));
  return out;
}

}  // namespace

std::shared_ptr<const FocusResponseTable> FocusResponse::table() const {
  return std::make_shared<const FocusResponseTable>(sigma_px, response);
}

FocusResponse measure_focus_response(const std::vector<TargetSweep>& sweeps, const OpticsParams& optics,
                                     const FocusMeasureParams& focus, const FocusResponseOptions& options) {
  validate_target_sweeps(sweeps);
  const TwoLensOptics lens(optics);
  const BlurProfile blur = BlurProfile::from_optics(lens);
  const double beta = lens.beta_dpt();
  std::vector<Sample> samples;
  std::size_t cells = 0;
  double sigma_max = 0;
  for (std::size_t j = 0; j < sweeps.size(); ++j) {
    // Cells whose whole focus window is on the target: the response's window (32 px for levels 3–4) reaches
    // farther than the optics fit's (measured, optics B level 3: rms 0.089 with the optics fit's 2-cell margin).
    const int margin = std::max(2, (focus.window + 2 * focus.stride - 1) / (2 * focus.stride));
    for (const TargetCell& c : select_target_cells(sweeps[j], j, options.cells_per_sweep, margin)) {
      for (std::size_t k = 0; k < c.y.size(); ++k) {
        const double delta = (sweeps[j].lens_power_dpt[k] - beta) - 1.0 / sweeps[j].target_distance_m;
        const double sigma = std::sqrt(blur.squared_px(delta));
        sigma_max = std::max(sigma_max, sigma);
        samples.push_back({cells, j, sigma, c.y[k]});
      }
      ++cells;
    }
  }
  const std::vector<double> nodes = blur_nodes(sigma_max, options);
  if (nodes.size() < kMinNodes) {
    throw InputError("focus response: the target sweeps blur the targets by at most " + std::to_string(sigma_max) +
                     " px; the sweeps must pass well beyond focus");
  }
  const ResponseFit all = fit_response(samples, cells, nodes, static_cast<std::size_t>(-1), options);
  FocusResponse out;
  out.focus = focus;
  out.sigma_px = nodes;
  out.response = all.g;
  out.cells = cells;
  out.samples = all.samples;
  out.rms_residual = std::sqrt(all.ssr / static_cast<double>(all.samples));
  // Jackknife over the sweeps (with three or more: with two, one left out leaves a single distance).
  std::vector<double> jack(nodes.size(), 0.0);
  if (sweeps.size() >= 3) {
    std::vector<std::vector<double>> loo;
    for (std::size_t j = 0; j < sweeps.size(); ++j) loo.push_back(fit_response(samples, cells, nodes, j, options).g);
    const double m = static_cast<double>(sweeps.size());
    for (std::size_t i = 0; i < nodes.size(); ++i) {
      double mean = 0;
      for (const auto& g : loo) mean += g[i] / m;
      for (const auto& g : loo) jack[i] += (m - 1.0) / m * (g[i] - mean) * (g[i] - mean);
    }
  }
  for (std::size_t i = 0; i < nodes.size(); ++i)
    out.uncertainty.push_back(std::sqrt(jack[i] + all.stderr_g[i] * all.stderr_g[i]));
  return out;
}

}  // namespace focusdepth
