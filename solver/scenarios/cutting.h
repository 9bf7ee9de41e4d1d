#pragma once
// `cutting` (sections 14.3.2.5-14.3.2.6, Figs. 14.15-14.21): orthogonal cutting of a workpiece by a
// rigid tool moving at cutting_speed at depth_of_cut (the rig and every measured quantity:
// cutting_rig.h).
#include "solver/scenarios/scenario.h"

namespace demcal::solver {

class CuttingScenario final : public DeclaredScenario {
 public:
  CuttingScenario();
  [[nodiscard]] std::optional<ScenarioError> check(const ParameterSet& parameters) const override;
  ScenarioResult run(const ParameterSet& parameters, const RunContext& context) const override;
};

}  // namespace demcal::solver
