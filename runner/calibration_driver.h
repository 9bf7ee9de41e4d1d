#pragma once
// Drives NLopt over an Objective (issue 6). The optimizer works on scaled variables u in
// [0, 1]: x = min + u (max - min), or x = min (max / min)^u for "scale": "log", so that
// parameters of very different size (rod_modulus ~1e11, max_strain ~0.1) are alike to it.
//
// A failed evaluation gets the penalty max(1e6, 10 x the largest objective seen so far) — the
// same for the same history, so a replay from the cache follows the same path — and NLopt
// goes on. No exception crosses NLopt's C boundary except nlopt::forced_stop, which the
// objective's `stop` turns into.
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "runner/objective.h"
#include "studies/study.h"

namespace demcal::runner {

struct IterationReport {
  std::int64_t iteration = 0;
  int start = 0;                // which start of a multi-start calibration asked for it
  std::vector<double> x;        // declared units
  double objective = 0;         // as NLopt saw it (penalised when failed)
  bool failed = false;
  double best_objective = 0;
  std::vector<double> best_x;
  const EvaluationOutcome* outcome = nullptr;
  // Which model ran it and what for (a multi-fidelity calibration's phases; a single-fidelity
  // one has optimisation steps and noise replicates on the study's own model).
  studies::Fidelity fidelity = studies::Fidelity::expensive;
  EvaluationRole role = EvaluationRole::optimisation;
  // What `objective` is, where a progress line should not call it the objective or, for an
  // extraction, the misfit to the expensive run (nullptr: by the role).
  const char* objective_label = nullptr;
};

// One start of a multi-start calibration (calibrate.starts; a single-start calibration has one).
struct StartSummary {
  int start = 0;
  std::vector<double> initial_x;  // declared units: the declared start for start 0
  std::vector<double> best_x;     // declared units; the initial x when nothing succeeded
  std::optional<double> best_objective;
  std::int64_t evaluations = 0;
  std::string stop_reason;
  bool success = false;
};

struct CalibrationSummary {
  std::vector<double> best_x;  // declared units; the start when nothing succeeded
  std::optional<double> best_objective;
  std::int64_t evaluations = 0;
  std::int64_t simulations = 0;
  std::string stop_reason;     // NLopt's result name ("XTOL_REACHED", "MAXEVAL_REACHED", ...) or our reason
  bool success = false;        // NLopt returned a positive result code
  std::string error;           // a refused setting, when NLopt would not start
  std::vector<StartSummary> starts;  // in start order
  // calibrate.noise: the replicates that succeeded, the spread of each target over them (its
  // unit) and of the objective; 0 / empty / nullopt without it.
  int noise_replicates = 0;
  std::vector<double> target_noise;
  std::optional<double> objective_noise;
  // What the noise alone adds to the objective where the model meets the targets:
  // sum_t w_t target_noise_t^2 (the objective's spread when the objective gives no targets).
  // Every start stops once a step improves the objective by less (NLopt ftol_abs).
  double noise_floor = 0;
};

// The initial points of the starts in the scaled unit box: start 0 at the declared starts,
// start k >= 1 at row k of the scrambled Sobol' sequence seeded by calibrate.seed
// (studies/sweep_sobol.h). Deterministic for the same settings.
std::vector<std::vector<double>> start_points(const studies::Calibration& settings);

double to_scaled(const studies::FreeParameter& p, double x);
double from_scaled(const studies::FreeParameter& p, double u);

// Runs the optimization; `on_iteration` (may be empty) sees every evaluation in order.
//
// With calibrate.noise, the R replicates (calibration_noise.h) run first as one batch of start
// 0's evaluations (iterations 0 .. R-1, counted in its evaluations, not in NLopt's
// max_evaluations), and every start then stops once a step improves its objective by less
// than the noise floor they give (CalibrationSummary::noise_floor, NLopt ftol_abs), besides its
// other criteria.
//
// With calibrate.starts = K > 1, each start is its own NLopt optimizer (the declared local
// algorithm and stopping criteria, its own max_evaluations and penalty history) on its own
// thread, and the calling thread coordinates them in rounds: it waits until every live start
// has asked for its next x (or finished), evaluates those x's as one Objective::evaluate_batch
// in start order (iteration numbers assigned in that order), hands each outcome back, and
// repeats. The objective is only ever called from the calling thread, so the store and the
// executor stay single-threaded, and the iterates and iteration numbers are the same on every
// run. A stop from any outcome stops every start.
//
// `initial_step` (scaled variables, > 0) is a local optimizer's first step, default 0.2 (a
// fifth of the box); the space mapping's parameter extractions start next to their answer
// and pass a smaller one.
CalibrationSummary run_calibration(const studies::Calibration& settings, Objective& objective,
                                   const std::function<void(const IterationReport&)>& on_iteration,
                                   double initial_step = 0.2);

// A warning when the free parameters outnumber the independent targets (they cannot all be
// identified); empty when they do not.
std::string identifiability_warning(const studies::Calibration& settings);

}  // namespace demcal::runner
