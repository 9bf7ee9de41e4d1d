#pragma once
// Where the solver's scenario declarations meet the study format: studies/ may not link the
// solver, so the runner copies every registered scenario's ParamSpecs, presets and result
// quantities into a studies::Catalog. (A point's values between the two: point_translation.h.)
#include "solver/scenarios/scenario_registry.h"
#include "studies/catalog.h"

namespace demcal::runner {

studies::Catalog catalog_from_registry(const solver::ScenarioRegistry& registry);

}  // namespace demcal::runner
