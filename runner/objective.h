#pragma once
// The calibration driver's seam: it asks an Objective for the value at a point of parameter
// space and never knows whether that ran simulations, took them from the cache, or (in tests)
// evaluated a formula.
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "studies/study.h"

namespace demcal::runner {

// What an evaluation is for (calibration_evaluations.role, db/schema.cc version 5): a step
// of a single-fidelity NLopt search, a noise replicate, or one of the multi-fidelity phases
// (runner/calibration_space_mapping.h): the coarse search on the cheap model, a run of the
// study's own (expensive) model, a parameter-extraction run on the cheap model.
enum class EvaluationRole { optimisation, noise, coarse, expensive, extraction };

inline std::string_view to_string(EvaluationRole role) {
  switch (role) {
    case EvaluationRole::noise: return "noise";
    case EvaluationRole::coarse: return "coarse";
    case EvaluationRole::expensive: return "expensive";
    case EvaluationRole::extraction: return "extraction";
    default: return "optimisation";
  }
}

inline std::string_view to_string(studies::Fidelity fidelity) {
  return fidelity == studies::Fidelity::cheap ? "cheap" : "expensive";
}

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
  // Which model runs it (the study's own unless a multi-fidelity calibration asks for the
  // cheap one) and what for; both are stored with the evaluation.
  studies::Fidelity fidelity = studies::Fidelity::expensive;
  EvaluationRole role = EvaluationRole::optimisation;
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
