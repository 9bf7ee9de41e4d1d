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

// One evaluation of a batch: the x of one start of a multi-start calibration.
struct EvaluationRequest {
  std::vector<double> x;       // declared units
  std::int64_t iteration = 0;  // 0-based, unique in the calibration
  int start = 0;               // which start asked for it (0 for a single-start calibration)
};

class Objective {
 public:
  virtual ~Objective() = default;
  // `x` holds the free parameters in their declared units, in the calibrate block's order;
  // `iteration` is the 0-based number of this call.
  virtual EvaluationOutcome evaluate(const std::vector<double>& x, std::int64_t iteration) = 0;
  // One round of a multi-start calibration: the next x of every live start, in start order.
  // Returns one outcome per request, in the same order. An objective that can run the
  // requests together (StoreObjective: every experiment of every request in one run_queue)
  // overrides this; the default evaluates them one after another.
  virtual std::vector<EvaluationOutcome> evaluate_batch(const std::vector<EvaluationRequest>& batch) {
    std::vector<EvaluationOutcome> out;
    out.reserve(batch.size());
    for (const auto& r : batch) out.push_back(evaluate(r.x, r.iteration));
    return out;
  }
};

}  // namespace demcal::runner
