#pragma once
// The focus response g(σ) of a focus measure, measured from target sweeps at known distances with calibrated
// optics: for every target cell and frame, the blur σ the optics give (eq. 3.25 via BlurProfile, Δ = (P − β) − 1/o)
// and the cell's focus value. The model fit's lognormal kernel is a shape chosen on the Gaussian PSF; a lens's
// defocus (a softened disk) gives another shape (flat near focus, a steeper fall), which is what this measures.
//
// Model: y_ck = a_c·G(σ_ck) + b_c per cell c (gain and offset are the texture's), G piecewise linear on blur nodes
// (0.25 px apart near focus, then 15 % apart), G = 1 on the first interval (flat at focus: G is even in σ) and
// G(σ_last) = 0 (the gauge a and b leave free). Solved by Gauss–Newton on G and all (a_c, b_c) jointly, with a small
// second-difference penalty on G (it bridges blur values no sample fell near); then made monotone by weighted
// isotonic regression (pool-adjacent-violators: blur never raises the response) and (a_c, b_c) refitted.
// Uncertainty per node: the jackknife over the sweeps (leave one target distance out, refit) in quadrature with the
// least-squares standard error from the residuals — the cells of one sweep share their blur values and their
// texture, so the spread across distances is the honest part.
#include <memory>
#include <vector>

#include "calibration/target_sweep.hpp"
#include "depth/model/focus_response_table.hpp"
#include "focus/focus_measure.hpp"
#include "optics/optics_params.hpp"

namespace focusdepth {

struct FocusResponseOptions {
  int cells_per_sweep = 48;
  double node_step_px = 0.25;  // node spacing near focus
  double node_growth = 0.15;   // beyond node_step_px / node_growth, each gap is this share of the node's blur
  int iterations = 20;         // Gauss–Newton steps at most
  double smoothing = 1e-5;     // second-difference penalty, relative to the mean data weight per node
};

struct FocusResponse {
  FocusMeasureParams focus;  // the measure it is the response of (its stride does not matter)
  std::vector<double> sigma_px, response, uncertainty;
  std::size_t cells = 0, samples = 0;
  double rms_residual = 0;  // of a·G + b against the normalised curves
  // The response as a table (throws InputError as FocusResponseTable on a malformed response).
  std::shared_ptr<const FocusResponseTable> table() const;
};

// `optics`: the calibrated optics (their β and blur). Throws InputError naming the sweep as the optics
// calibration does (too few sweeps or frames, mismatched maps, no textured cell), or when no sample has a blur
// beyond a few nodes.
FocusResponse measure_focus_response(const std::vector<TargetSweep>& sweeps, const OpticsParams& optics,
                                     const FocusMeasureParams& focus, const FocusResponseOptions& options = {});

}  // namespace focusdepth
