#pragma once
// `tensile` (section 14.3.2.3): a prismatic specimen along z, its bottom end layers held, its
// top end layers pulled at `strain_rate` (prescribed-velocity clamps), until it breaks.
//
// Measured (engineering values):
//  - stress = mean of the two clamps' reaction forces over the load-bearing cross-section A.
//    For fcc, A = (rods crossing the specimen's mid plane) * a^2 / 8: a bulk lattice column of
//    a^2 / 2 carries four such rods, so this is the area that carries the load the way bulk
//    material does, (n_x + 1/4)(n_y + 1/4) a^2 for n_x x n_y cells; the hull of the sphere
//    centres would put the modulus up to 1/(4n) per side high, the mass-equivalent area as
//    much low, both from the half-empty surface layer, not from the lattice.
//  - gauge strain: the mean z of the particle layers nearest 1/4 and 3/4 of the length (an
//    extensometer away from the clamps, which prevent the lateral contraction);
//    grip strain: clamp displacement over the initial length.
//  - youngs_modulus: least squares of stress on gauge strain over gauge strains in
//    [0.2, 1.0] * yield_strain, where no rod of an affinely stretched specimen has yielded
//    yet (a rod's strain never exceeds the largest principal strain).
//  - yield_stress: where the curve crosses the 0.2% offset line E (eps - 0.002);
//    tensile_strength: the largest stress; elongation_at_break: grip strain when the stress
//    first falls below 10% of the tensile strength after its peak (the run stops there).
// The clamp speeds up linearly over the first `ramp` (ten longitudinal wave transits of the
// specimen) so that no shock front runs through it.
#include "solver/scenarios/scenario.h"

namespace demcal::solver {

class TensileScenario final : public DeclaredScenario {
 public:
  TensileScenario();
  [[nodiscard]] std::optional<ScenarioError> check(const ParameterSet& parameters) const override;
  ScenarioResult run(const ParameterSet& parameters, const RunContext& context) const override;
};

}  // namespace demcal::solver
