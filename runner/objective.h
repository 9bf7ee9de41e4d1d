#pragma once
// The calibration driver's seam: it asks an Objective for the value at a point of parameter
// space and never knows whether that ran simulations, took them from the cache, or (in tests)
// evaluated a formula.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace demcal::runner {

struct EvaluationOutcome {
  // The weighted sum of squared residuals; nullopt when the evaluation failed (a diverged or
  // refused run): the driver then applies its penalty and goes on.
  std::optional<double> objective;
  std::vector<double> residuals;        // (simulated - measured) per target, in its unit
  std::vector<double> simulated;        // the simulated value per target (NaN if failed)
  std::vector<std::int64_t> point_ids;  // the points it ran or took from the cache
  std::int64_t simulations = 0;         // solver runs actually executed (not from the cache)
  std::string error;                    // why it failed, when it did
  bool stop = false;                    // the objective asks the driver to stop (Ctrl-C, store failure)
};

class Objective {
 public:
  virtual ~Objective() = default;
  // `x` holds the free parameters in their declared units, in the calibrate block's order;
  // `iteration` is the 0-based number of this call.
  virtual EvaluationOutcome evaluate(const std::vector<double>& x, std::int64_t iteration) = 0;
};

}  // namespace demcal::runner
