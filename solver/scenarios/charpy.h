#pragma once
// `charpy` (section 14.3.2.3, Figs. 14.11-14.14): a notched bar on two anvils, struck opposite
// the notch by a striker of hammer_mass at hammer_velocity that has its own dynamics.
//
// Geometry (x along the bar, y across its width, z up; the notch faces down, -z):
//  - specimen: workpiece_length x workpiece_width x workpiece_height (ISO 148-1: 55 x 10 x 10
//    mm), packed from its lower corner; a lattice plane sits at x = 0 so the notch is centred
//    on one. The V-notch of notch_depth and included notch_angle removes the spheres whose
//    centres lie inside the V (its root radius of 0.25 mm is below any sphere size used here).
//  - anvils: two kinematic rigid cylinders (triangle meshes, 32 facets) of radius 1 mm (ISO
//    148-1's support radius), axes along y at x = +-span/2, just below the specimen, at rest.
//  - striker: a rigid triangle mesh of ISO 148-1's striker edge (2 mm radius, 30 degrees
//    included angle), a RigidBody::translating of hammer_mass moving along z only, starting at
//    hammer_velocity just above the specimen opposite the notch. Its own leapfrog integrator
//    moves it under the specimen's contact force (rigid_body.h); the solver books the bodies'
//    work as external work, so the striker's loss of kinetic energy and the energy book agree
//    to round-off (both are reported).
// Results: absorbed_energy = M (v0^2 - v^2) / 2 when the run stops; peak_force; broken_rods;
// fractured = 1 when the specimen has split into two pieces each holding at least 10% of its
// particles. The run stops once the specimen is fractured and the striker has felt no force
// for 50 microseconds (it is clear of both halves: absorbed_energy is then the pendulum's
// loss), or when the striker has travelled the specimen's height plus half the span (an
// unbroken bar is by then folded and pushed between the anvils), or at end_time.
#include "solver/scenarios/scenario.h"

namespace demcal::solver {

class CharpyScenario final : public DeclaredScenario {
 public:
  CharpyScenario();
  [[nodiscard]] std::optional<ScenarioError> check(const ParameterSet& parameters) const override;
  ScenarioResult run(const ParameterSet& parameters, const RunContext& context) const override;
};

}  // namespace demcal::solver
