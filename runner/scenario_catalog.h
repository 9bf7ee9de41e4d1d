#pragma once
// Where the solver's scenario declarations meet the study format: studies/ may not link the
// solver, so the runner copies every registered scenario's ParamSpecs, presets and result
// quantities into a studies::Catalog, and converts parameter values between the two.
#include <string>

#include "solver/scenarios/scenario_registry.h"
#include "studies/catalog.h"
#include "studies/param_value.h"

namespace demcal::runner {

studies::Catalog catalog_from_registry(const solver::ScenarioRegistry& registry);

solver::ParameterSet to_solver_parameters(const studies::ParamMap& parameters);
studies::ParamMap to_study_parameters(const solver::ParameterSet& parameters);

// Parameters as stored in a point row (canonical JSON object) back to a ParameterSet; false
// and *error on text that is not an object of numbers and strings.
bool parse_parameters_json(const std::string& text, solver::ParameterSet* out, std::string* error);

// The version string the result cache keys on: the scenario's own version and the solver's,
// so a change of either misses the cache instead of serving stale numbers.
std::string cache_version(const solver::ScenarioEntry& entry);

}  // namespace demcal::runner
