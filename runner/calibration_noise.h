#pragma once
// The simulation noise of a calibration (calibrate.noise, studies/study.h): the replicates'
// points, and their spread as the noise of each target and of the objective.
#include <optional>
#include <vector>

#include "studies/study.h"

namespace demcal::runner {

// Replicate k's point in declared units: the first start's point moved by k * perturbation in
// every scaled variable (backwards where that would leave the box). Replicate 0 is the point.
std::vector<double> noise_replicate_point(const studies::Calibration& settings, const std::vector<double>& u0, int k);

struct NoiseSummary {
  int replicates = 0;                  // that succeeded
  std::vector<double> target_noise;    // per target: sample standard deviation, the target's unit
  std::optional<double> objective_noise;  // sample standard deviation of the objective
};

// From the replicates' simulated targets and objectives (failed ones: NaN, left out).
// Needs two successful replicates; fewer give replicates < 2 and no numbers.
NoiseSummary summarize_noise(const std::vector<std::vector<double>>& simulated, const std::vector<double>& objectives);

// What the noise alone adds to the objective where the model meets the targets,
// sum_t w_t target_noise_t^2: an improvement below it cannot be told from the noise. The
// objective's own spread at the start is no measure of that (it grows with the residuals
// there); it stands in only when the noise has no value for every target (an objective that
// reports none). 0 without replicates.
double noise_floor(const studies::Calibration& settings, const NoiseSummary& noise);

}  // namespace demcal::runner
