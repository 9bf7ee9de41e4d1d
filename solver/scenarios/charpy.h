#pragma once
// `charpy` (section 14.3.2.3, Figs. 14.11-14.14): a notched bar on two anvils, struck opposite
// the notch by a striker of hammer_mass at hammer_velocity that has its own dynamics.
//
// Geometry (x along the bar, y across its width, z up; the notch faces down, -z):
//  - specimen: workpiece_length x workpiece_width x workpiece_height (ISO 148-1: 55 x 10 x 10
//    mm), packed from its lower corner; a lattice plane sits at x = 0 so the notch is centred
//    on one. The V-notch of notch_depth and included notch_angle removes the spheres whose
//    centres lie inside the V (its root radius of 0.25 mm is below any sphere size used here).
//  - anvils: two cylinders of radius 1 mm (ISO 148-1's support radius), axes along y at
//    x = +-span/2, just below the specimen; the striker: a cylinder of radius 2 mm (ISO's
//    striker edge) along y above x = 0. Until the solver can hold rigid triangle meshes in its
//    time loop, each fixture is a row of overlapping held spheres of the cylinder's radius
//    along its axis (spacing a quarter radius: the envelope deviates from the cylinder by
//    under 1% of its radius), touching the specimen by the same Hertz law the meshes use.
//  - the striker moves along -z only; its velocity is integrated by leapfrog from the
//    specimen's reaction, M dv/dt = F_z, and handed to its spheres as a prescribed velocity
//    for each step. The solver books the work of prescribed particles trapezoidally with that
//    same mid-step velocity, so the striker's loss of kinetic energy and the energy book's
//    external work agree to round-off (both are reported).
// Results: absorbed_energy = M (v0^2 - v^2) / 2 when the run stops; peak_force; broken_rods;
// fractured = 1 when the specimen has split into two pieces each holding at least 10% of its
// particles. The run stops once the specimen is fractured and the striker has felt no force
// for 50 microseconds (it is clear of both halves), or when the striker has travelled the
// specimen's height (an unbroken bar is then pushed between the anvils), or at end_time.
#include "solver/scenarios/scenario.h"

namespace demcal::solver {

class CharpyScenario final : public DeclaredScenario {
 public:
  CharpyScenario();
  ScenarioResult run(const ParameterSet& parameters, const RunContext& context) const override;
};

}  // namespace demcal::solver
