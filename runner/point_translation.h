#pragma once
// Where a point's values change hands between the libraries, and nowhere else: the study's
// parameter values and the solver's (studies/ and solver/ do not see each other), the stored
// form of a resolved point (canonical JSON and the cache key), and what a run returns as the
// store's rows (scalars, provenance, series). The runner's other files call these and do not
// build one library's values from another's themselves.
#include <string>
#include <variant>
#include <vector>

#include "db/rows.h"
#include "db/series_file.h"
#include "solver/scenarios/scenario.h"
#include "solver/scenarios/scenario_registry.h"
#include "studies/param_value.h"
#include "studies/point.h"

namespace demcal::runner {

// ---- parameters ----

solver::ParameterSet to_solver_parameters(const studies::ParamMap& parameters);
studies::ParamMap to_study_parameters(const solver::ParameterSet& parameters);

// Parameters as stored in a point row (canonical JSON object) back to a ParameterSet; false
// and *error on text that is not an object of numbers and strings.
bool parse_parameters_json(const std::string& text, solver::ParameterSet* out, std::string* error);

// An expanded study point's parameters resolved by its scenario: defaults < the point's
// preset < its own values, or the scenario's refusal of one of them.
solver::Result<solver::ParameterSet, solver::ScenarioError> resolve_point(const solver::Scenario& scenario,
                                                                          const studies::Point& point);

// ---- the stored form of a point ----

// The version string the result cache keys on: the scenario's own version and the solver's,
// so a change of either misses the cache instead of serving stale numbers.
std::string cache_version(const solver::ScenarioEntry& entry);

// A resolved point as a points row holds it: every parameter as canonical JSON, and the hash
// of its canonical config (scenario, parameters, cache_version) that the result cache keys on.
struct StoredParameters {
  std::string parameters_json;
  std::string config_hash;
};
StoredParameters stored_parameters(const solver::ScenarioEntry& entry, const std::string& scenario,
                                   const solver::ParameterSet& resolved);

// ---- what a run returns, as the store's rows ----

std::vector<db::ResultValue> to_db_results(const std::vector<solver::ScalarResult>& scalars);

// `settings_json` is the point's stored parameters; `wall_time_s` and `host` are the runner's
// measure and the worker's host, used where the scenario's provenance has none.
db::Provenance to_db_provenance(const solver::ScenarioProvenance& provenance, const std::string& settings_json,
                                double wall_time_s, const std::string& host);

std::vector<db::Series> to_db_series(const std::vector<solver::SeriesResult>& series);

}  // namespace demcal::runner
