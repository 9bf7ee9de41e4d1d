#pragma once
// Multi-fidelity calibration by aggressive space mapping (Bandler et al., IEEE Trans. MTT 43
// (1995) 2874; issue 20, docs/calibration.md "Multi-fidelity"): the cheap model c (the
// calibration's experiments with calibrate.cheap_fidelity laid over them) is searched freely,
// and a handful of runs of the expensive model e (the study's own configuration) correct the
// parameter shift between the two. All vectors below live in the driver's scaled variables
// u in [0, 1] (calibration_driver.h) unless they say otherwise.
//
// 1. The coarse optimum z* = argmin of the calibration's objective on c: run_calibration
//    itself (algorithm, max_evaluations, tolerances and noise replicates as declared).
// 2. x_0 = z*. For k = 0, 1, ...: run e at x_k. Stop when every target is within 1 sigma
//    there, or when what the mapping can still gain, e's objective at x_k less c's at z*
//    (where e(x) goes as p(x) goes to z*), is below the noise floor (calibrate.noise; the
//    replicates ran on c).
// 3. Parameter extraction: p_k = argmin_p sum_t ((c_t(p) - e_t(x_k)) / sigma_t)^2, by the same
//    NLopt driver on cheap runs, from p_{k-1} (z* for k = 0), in the box.
// 4. f_k = p_k - z*; stop when |f_k| < x_tolerance (default 1e-3). Broyden's update
//    B_k = B_{k-1} + (f_k - f_{k-1} - B_{k-1} h) h^T / (h^T h), h = x_k - x_{k-1}, B_0 = I;
//    x_{k+1} = clamp(x_k - B_k^-1 f_k) to the box. At most max_expensive_evaluations runs of e.
// 4b. When the extraction no longer resolves the step (|p_k - p_{k-1}| < x_tolerance / 10
//    for a different x: a cheap model whose noise is larger than the shift between two
//    expensive runs), the mapping has told all it can, but the expensive runs still resolve
//    the step. The direct phase (Bakr et al., "A hybrid aggressive space-mapping algorithm
//    for EM optimization", IEEE Trans. MTT 47 (1999)) works on the expensive residuals
//    r_t = (e_t - value_t) / sigma_t themselves: a Jacobian J = J_c(p_k) B, with J_c the
//    cheap model's slopes by central differences over 10 % of the box around p_k (2 n cheap
//    runs), updated by Broyden with the secant of the last two expensive runs and then with
//    every step's (in one parameter: the secant method), and Gauss-Newton steps from the best
//    expensive run, the least-squares step of least length, inside a trust radius (a fifth of
//    the box; doubled up to that after a step that lowered the objective, half the step after
//    one that did not). It stops when every target is within 1 sigma, when the step is below
//    x_tolerance, or when the step moves the residuals, by J, less than the replicates' scatter
//    of the targets (in sigmas, over all targets: the next run could not tell the step from
//    its own noise).
//    With cheap_fidelity.correction = "direct" the direct phase starts at the first expensive
//    run, x_0 = p = z*, B = I: no extraction at all. For n parameters an extraction is an
//    n-dimensional search of its own (hundreds of cheap runs for four), and a cheap model
//    whose response differs in shape, not only by a shift, gives extractions that mislead.
// 5. The best expensive evaluation is the result.
//
// Iterations are numbered in the order the runs are asked for (coarse search, then each
// expensive run followed by its extraction), each request carrying its fidelity and role, so
// a replay from the cache (a rerun, a resume) follows the same path and stores the same rows.
#include <functional>
#include <string>
#include <vector>

#include "runner/calibration_driver.h"
#include "runner/objective.h"
#include "studies/study.h"

namespace demcal::runner {

// One expensive run of the mapping and what it said.
struct SpaceMappingStep {
  std::int64_t iteration = 0;   // of the expensive run
  std::vector<double> x;        // declared units
  std::optional<double> objective;  // the calibration's objective there; nullopt: failed
  std::vector<double> extracted;    // p_k, declared units; empty where no extraction ran
  double mismatch = 0;              // |f_k| = |p_k - z*| (scaled); NaN where no extraction ran
  bool direct = false;              // asked for by the direct phase (4b), not by the mapping
};

struct SpaceMappingReport {
  std::vector<double> coarse_optimum;        // z*, declared units
  std::vector<std::vector<double>> broyden;  // the last B (n x n, scaled variables)
  // The parameters of the cheap model that reproduce the best expensive run (p at its x),
  // declared units; empty when its extraction did not run (the loop stopped there first).
  std::vector<double> extracted_at_best;
  std::vector<SpaceMappingStep> steps;       // one per expensive run, in order
  // The direct phase (4b): the evaluation (0-based) whose stalled extraction started it (-1:
  // it did not run), the expensive runs it asked for, and its last Jacobian of the expensive residuals
  // in sigmas over the scaled variables (targets x parameters; empty where it did not run).
  std::int64_t direct_from_iteration = -1;
  std::int64_t direct_steps = 0;
  std::vector<std::vector<double>> expensive_jacobian;
  std::int64_t cheap_evaluations = 0, expensive_evaluations = 0;
  std::int64_t cheap_simulations = 0, expensive_simulations = 0;
  std::int64_t coarse_evaluations = 0, extraction_evaluations = 0, noise_evaluations = 0;
};

struct MultiFidelitySummary {
  // best_x / best_objective: the best expensive evaluation; evaluations / simulations: both
  // fidelities; noise_*: the replicates' (on the cheap model).
  CalibrationSummary summary;
  SpaceMappingReport mapping;
};

// x_next = clamp(x - B^-1 f) to [0, 1]^n (scaled variables). A B that Gaussian elimination
// with partial pivoting finds singular (a pivot below 1e-6: B's entries are of order 1 for
// two models of the same physics) steps by -f instead, the step of B = I.
std::vector<double> space_mapping_step(const std::vector<double>& x, const std::vector<std::vector<double>>& b,
                                       const std::vector<double>& f);

// Broyden's rank-one update: B + (df - B h) h^T / (h^T h), with df = f_new - f_old and
// h = x_new - x_old. Returns false and leaves B unchanged when h is 0 or when the update
// would make B singular (as above): on a noisy model two extractions can return the same p
// for different x, and the secant then says the map does not move, which is the noise's
// doing, not the models'.
bool broyden_update(std::vector<std::vector<double>>& b, const std::vector<double>& h, const std::vector<double>& df);

// Broyden's rank-one update of a rectangular Jacobian (targets x parameters):
// J + (dr - J h) h^T / (h^T h), so that J h = dr afterwards; nothing when h is 0.
void broyden_update_jacobian(std::vector<std::vector<double>>& j, const std::vector<double>& h,
                             const std::vector<double>& dr);

// The direct phase's step from x (scaled) with residuals r and Jacobian j: the least-squares
// Gauss-Newton step of least length, shortened to `radius`, clamped to the box; with its
// length as taken and the objective |r + J d|^2 that J predicts there.
struct DirectStep {
  std::vector<double> x;
  double length = 0;
  double predicted_objective = 0;
  double predicted_shift = 0;  // |J d|: how far the step moves the residuals, in sigmas
};
DirectStep direct_step(const std::vector<double>& x, const std::vector<double>& r,
                       const std::vector<std::vector<double>>& j, double radius);

// Runs the whole multi-fidelity calibration. Precondition: settings.cheap_fidelity is set
// (parse_study guarantees starts == 1 then). `on_iteration` (may be empty) sees every
// evaluation of both fidelities in order, with its fidelity and role.
MultiFidelitySummary run_space_mapping(const studies::Calibration& settings, Objective& objective,
                                       const std::function<void(const IterationReport&)>& on_iteration);

}  // namespace demcal::runner
