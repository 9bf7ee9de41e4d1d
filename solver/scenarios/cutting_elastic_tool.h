#pragma once
// `cutting_elastic_tool` (section 14.3.2.7, Figs. 14.22-14.24): the cutting rig with the tool
// on a rotational spring-damper about a pivot at w_e, b_e, co-simulated with its own Newmark
// integrator (cutting_rig.h); results as for cutting plus tool_tip_drop and the depth of cut
// against tool travel.
//
// Why the depth of cut grows with feed (Fig. 14.23), and why it once did not: the tip falls by
// w_e theta with theta = (b_e F_c - w_e F_p) / k_theta at quasi-static equilibrium, so with
// F_c rising with depth, the depth h = h0 + w_e b_e F_c(h) / k_theta has the gain
// g = w_e b_e (dF_c/dh) / k_theta. The chapter gives no k_theta. A stiff support (the former
// 500 Hz default: k_theta = 9870 N m/rad, g = 0.04) settles at h0 / (1 - g) within a quarter
// period, i.e. grows by 4 % and stops. The default here is the test bed's softest stiffness
// element (section 14.2.1: 1000 N/mm) at the lever w_e, k_theta = 395 N m/rad: g = 0.9 with the
// measured dF_c/dh = 4.4e5 N/m per mm of width, and a natural period (10 ms) longer than the
// 4 mm cut (2.4 ms at 100 m/min), so the tip keeps sinking over the whole cut. The second cause
// was the quick workpiece: 1.5 mm long, its uncut layer ahead of the tool sheared off along the
// cutting plane once shorter than about 1.2 mm, so the forces collapsed after 0.58 mm of
// travel; quick now cuts the chapter's 4 mm (the same collapse remains over the last ~1.2 mm).
#include "solver/scenarios/scenario.h"

namespace demcal::solver {

class CuttingElasticToolScenario final : public DeclaredScenario {
 public:
  CuttingElasticToolScenario();
  [[nodiscard]] std::optional<ScenarioError> check(const ParameterSet& parameters) const override;
  ScenarioResult run(const ParameterSet& parameters, const RunContext& context) const override;
};

}  // namespace demcal::solver
