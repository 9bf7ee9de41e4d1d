#pragma once
// The real objective of a calibration: each evaluation runs the experiments its targets need
// (one point per distinct scenario/preset/parameters), as stored points of the calibration's
// study, in parallel on the executor; a configuration already done anywhere in the database
// comes from the cache, so a rerun or a resume replays at no cost. Every evaluation is stored
// (parameters, objective, residuals, the points it used).
#include <cstdint>
#include <iosfwd>
#include <map>
#include <set>

#include "db/store.h"
#include "runner/executor.h"
#include "runner/job_runner.h"
#include "runner/objective.h"
#include "solver/scenarios/scenario_registry.h"
#include "studies/study.h"

namespace demcal::runner {

class StoreObjective final : public Objective {
 public:
  StoreObjective(db::Store& store, Executor& executor, const solver::ScenarioRegistry& registry,
                 const studies::Study& study, std::int64_t study_id, std::int64_t calibration_id,
                 RunOptions run_options, std::ostream& progress);

  EvaluationOutcome evaluate(const std::vector<double>& x, std::int64_t iteration) override;
  // Every experiment of every request becomes a point first, then one run_queue runs them
  // all at once (on the pool's workers or the MPI ranks), then each request's evaluation row
  // is stored, with its start.
  std::vector<EvaluationOutcome> evaluate_batch(const std::vector<EvaluationRequest>& batch) override;

 private:
  // The point for one experiment: a done point of the same configuration (cache), a point of
  // this study still queued (a resumed calibration), or a new one. Returns its id, and whether
  // it still has to run.
  std::optional<std::int64_t> point_for(const std::string& scenario, const std::string& parameters_json,
                                        const std::string& config_hash, bool* must_run, std::string* error);

  db::Store& store_;
  Executor& executor_;
  const solver::ScenarioRegistry& registry_;
  const studies::Study& study_;
  std::int64_t study_id_;
  std::int64_t calibration_id_;
  RunOptions run_options_;
  std::ostream& progress_;
  std::set<std::int64_t> stored_iterations_;
  std::int64_t next_idx_ = 0;
};

}  // namespace demcal::runner
