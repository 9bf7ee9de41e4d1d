#pragma once
// `cutting_elastic_tool` (section 14.3.2.7, Figs. 14.22-14.24): the cutting rig with the tool
// on a rotational spring-damper about a pivot at w_e, b_e, co-simulated with its own Newmark
// integrator (cutting_rig.h); results as for cutting plus tool_tip_drop and the depth of cut
// against tool travel.
#include "solver/scenarios/scenario.h"

namespace demcal::solver {

class CuttingElasticToolScenario final : public DeclaredScenario {
 public:
  CuttingElasticToolScenario();
  ScenarioResult run(const ParameterSet& parameters, const RunContext& context) const override;
};

}  // namespace demcal::solver
