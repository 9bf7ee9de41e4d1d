#pragma once
// How well the targets pin the free parameters down at the best point: the Gauss-Newton
// (Laplace) approximation of the parameters' covariance, C = (G^T G)^-1, with G the whitened
// Jacobian of the residuals, G[t][i] = d((sim_t - value_t) / sigma_t) / du_i in the
// optimizer's scaled variables u (calibration_sensitivity.h's in_sigmas: its least-squares
// plane through the stored evaluations nearest the best one, so no new simulation). It holds
// when the residuals are Gaussian with the targets' sigmas and the model is close to linear
// over the parameters' uncertainty; a target given a weight instead of a sigma counts as if
// its sigma were 1/sqrt(weight).
//
// Reported in the declared units: sigma_i = sqrt(C_ii) dx_i/du_i (linear: (max - min); log:
// x ln(max / min)), and the correlation C_ij / sqrt(C_ii C_jj). Where G^T G is singular (fewer
// independent targets than parameters, or a target that says nothing about a parameter), the
// combination the targets leave free is named instead.
#include <string>
#include <vector>

#include "runner/calibration_sensitivity.h"
#include "studies/study.h"

namespace demcal::runner {

struct ParameterUncertainty {
  bool available = false;
  std::string reason;                            // why not, when not available
  std::vector<double> sigma;                     // per free parameter, declared unit
  std::vector<std::vector<double>> correlation;  // n x n, 1 on the diagonal
};

// `target_noise` (calibrate.noise's per-target spread, the targets' units; empty: none) widens
// each target's sigma to sqrt(sigma^2 + noise^2): the simulation's scatter is part of what
// the data cannot resolve.
ParameterUncertainty estimate_uncertainty(const studies::Calibration& calibration, const Sensitivity& sensitivity,
                                          const std::vector<double>& best_x,
                                          const std::vector<double>& target_noise = {});

// "name = x +- sigma unit" per parameter and the correlation matrix, for the terminal.
std::string format_uncertainty(const studies::Calibration& calibration, const ParameterUncertainty& u,
                               const std::vector<double>& best_x);

}  // namespace demcal::runner
