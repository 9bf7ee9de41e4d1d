#pragma once
// How sensitive each target is to each free parameter near the optimum, from the evaluations
// already stored (no new simulation): a least-squares plane through the simulated value of
// each target over the evaluations nearest the best one (no two closer than 1% of the scaled
// range, so the optimizer's final cluster does not turn noise into slopes), in the
// optimizer's scaled variables.
// A slope is the change of the target over the parameter's whole range; divided by the
// target's sigma it says how many measurement uncertainties that is, i.e. how firmly the data
// pin the parameter down (near zero: the target says nothing about it).
#include <string>
#include <vector>

#include "studies/study.h"

namespace demcal::runner {

struct SampledEvaluation {
  std::vector<double> x;          // declared units
  std::vector<double> simulated;  // per target; NaN where it failed
};

struct Sensitivity {
  bool available = false;
  std::string reason;      // why not, when not available
  int samples = 0;         // evaluations used
  // slope[t][i]: change of target t across the full range of parameter i (target's unit).
  std::vector<std::vector<double>> slope;
  // slope / sigma (or slope * sqrt(weight)) : in units of the target's uncertainty.
  std::vector<std::vector<double>> in_sigmas;
};

Sensitivity estimate_sensitivity(const studies::Calibration& calibration, const std::vector<SampledEvaluation>& samples,
                                 const std::vector<double>& best_x);

// A table for the terminal: one row per target, one column per parameter.
std::string format_sensitivity(const studies::Calibration& calibration, const Sensitivity& s);

}  // namespace demcal::runner
