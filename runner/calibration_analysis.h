#pragma once
// What a calibration's stored history says about its best point, with no new simulation: the
// simulated targets there, the noise replicates' spread, the local sensitivities and the
// parameters' uncertainty. `demcal calibrate`, `demcal calibration ID` and `demcal report`
// all read it from here, so that the three say the same.
#include <string>
#include <vector>

#include "db/rows.h"
#include "runner/calibration_noise.h"
#include "runner/calibration_sensitivity.h"
#include "runner/calibration_uncertainty.h"
#include "studies/study.h"

namespace demcal::runner {

// What the stored history says about the best point: the simulated targets there, the
// local sensitivities and the parameters' uncertainty (no new simulation).
struct StoredAnalysis {
  std::vector<double> best_simulated;
  NoiseSummary noise;  // calibrate.noise's replicates: the history's first evaluations
  double noise_floor = 0;
  Sensitivity sensitivity;
  ParameterUncertainty uncertainty;
  std::string sensitivity_source;  // multi-fidelity: where the slopes come from, as a sentence
  // The same, as a kind: a plane through the stored evaluations (one fidelity), the cheap
  // model's slopes mapped through B, or the direct phase's Jacobian of the expensive runs.
  enum class SlopeSource { stored_plane, cheap_through_mapping, expensive_secants };
  SlopeSource slope_source = SlopeSource::stored_plane;
};

// A stored calibration's best parameters (calibrations.best_parameters) in the order of
// `c.free`; NaN for a parameter it does not hold (no best point yet).
std::vector<double> stored_best_x(const studies::Calibration& c, const std::string& best_parameters_json);

// A multi-fidelity calibration has a handful of expensive runs, which cluster as the mapping
// converges: too few and too close for a plane. Where its direct phase ran, the slopes are its
// Broyden Jacobian of the expensive residuals; otherwise the cheap model's, from the cheap runs
// around the parameters that reproduce the best expensive run (the extraction's answer p),
// mapped through the space mapping's Jacobian: e(x) ~ c(p(x)) and dp/dx ~ B, so
// de/dx ~ (dc/dp) B (docs/calibration.md, "Multi-fidelity").
// `mapping_text`: calibrations.space_mapping ("" for one fidelity).
StoredAnalysis analyse_history(const studies::Calibration& c, const std::vector<db::EvaluationRow>& history,
                               const std::vector<double>& best_x, const std::string& mapping_text = "");

}  // namespace demcal::runner
