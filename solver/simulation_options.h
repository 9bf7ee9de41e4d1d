#pragma once
// Everything a run of the DEM solver is configured with, as plain structs whose fields
// document their default, and the one validator that refuses a bad value before the run
// (the loops never re-check). SI units throughout.
//
// Material conversion (what the user enters and what the particles get):
//  - material.density is the handbook density of the solid [kg/m^3]. The spheres fill only
//    `packing_fraction` of the specimen's volume (0.7405 for fcc), so each sphere gets the
//    density density / packing_fraction and the specimen weighs what the real part weighs.
//    packing_fraction = 1 gives the spheres the handbook density themselves (as LAMMPS's
//    deck of the bonded-block benchmark does).
//  - material.specific_heat [J/(kg K)] is used as is: with the corrected mass each particle's
//    heat capacity m_i c_i (eq. 6) sums to the specimen's.
//  - material.conductivity is the handbook bulk conductivity kappa [W/(m K)]. Eq. (7) uses a
//    per-contact lambda; an fcc lattice conducts kappa = 2.221 lambda in bulk
//    (verification.md), so lambda = conductivity / conductivity_factor.
//  - rods.rod_modulus is the chapter's micro-parameter E_rod, used as is: the fcc lattice's
//    Young's modulus along a cube axis is then 0.7405 E_rod (a calibration target, not an
//    input conversion).
#include <cstdint>
#include <optional>

#include "solver/packing_fcc.h"
#include "solver/parameter_error.h"

namespace demcal::solver {

struct Material {
  double density = 2700.0;        // handbook density of the solid [kg/m^3] (aluminium)
  double specific_heat = 900.0;   // [J/(kg K)]
  double conductivity = 160.0;    // handbook bulk conductivity [W/(m K)]
};

// What joins two bonded spheres: the chapter's rod (axial force only, eq. 3-5), or the beam
// bond (solver/beam_bonds.h: the same rod plus shear, bending and twist, each elastic-plastic
// as eq. 3, broken by eq. 5 at the bond's extreme fibre).
enum class BondModel { kRod, kBeam };

struct RodParameters {            // eq. (3)-(5)
  double rod_modulus = 5.31e10;   // E_rod [Pa] (Table 14.3, regular specimen)
  double yield_strain = 0.00285;  // eps_0.2 [1]
  double hardening_ratio = 0.01;  // k / E_rod, slope of the hardening line [1], 0 <= . < 1
  double max_strain = 0.08;       // eq. (5): the rod breaks at this tensile strain [1]
  double rod_damping = 0.0;       // viscous term as a fraction of the critical damping
                                  // 2 sqrt(k m*) of the two-particle oscillator [1]
  double gap_tolerance = 1e-3;    // pairs closer than (1 + this) (r_i + r_j) get a rod [1]
  BondModel bond_model = BondModel::kRod;
};

struct ContactParameters {        // Hertz between non-bonded spheres
  double contact_modulus = 7e10;  // E of the spheres' material [Pa]
  double poisson_ratio = 0.3;     // [1], in [0, 0.5)
  double restitution = 1.0;       // normal coefficient of restitution, in (0, 1]
  double friction = 0.0;          // Coulomb coefficient [1], >= 0
  // Rolling resistance mu_r [1] >= 0 of the sphere-fixture contacts (mesh_contact.h): a torque
  // mu_r R F_n against a sphere's spin relative to the fixture. 0: the spin is free.
  double rolling_friction = 0.0;
  // Rolling resistance mu_r [1] >= 0 between touching (unbonded) spheres: a spring on the
  // pair's rolling displacement (stiffness the tangential k_t, torque arm R*) that slips at the
  // couple mu_r R* F_n (the spring-dashpot-slider model of Ai et al. 2011, without the
  // dashpot). A spring, not the fixtures' constant torque, because a sphere has up to twelve
  // such contacts, and twelve torques each sized to stop the spin alone would reverse it. The
  // chapter's rods carry no torque, so without it spheres whose rods have broken roll over
  // each other like ball bearings. 0: free.
  double sphere_rolling_friction = 0.0;
  // Hertz's normal force also between bonded spheres once they overlap (elastic, in parallel
  // with the rod). Off (the chapter's eq. 4: a bonded pair feels its rod only), a rod that has
  // yielded in compression lets its spheres interpenetrate at almost constant force, so the
  // rod lattice is crushable in volume, unlike a metal; on, the spheres resist as solids do.
  bool bonded_pairs = false;
};

struct HeatParameters {           // eq. (6)-(7)
  bool enabled = true;            // false: no conduction and no plastic heating
  double initial_temperature = 293.15;  // [K], given to every particle at set-up
  double taylor_quinney = 0.9;    // share beta of the rods' plastic work that heats [1]
  double friction_heat_share = 1.0;  // share of the contact friction work that heats [1]
  double time_step_safety = 0.5;  // conduction sub-step = this times its explicit limit
  int max_interval = 100;         // conduction runs at least every this many steps
};

// Time integration. Velocity Verlet (explicit, the default) is cheap per step but limited to
// the stable step 2 / omega_max of the stiffest rod and contact. Newmark's average
// acceleration rule (beta = 1/4, gamma = 1/2, the chapter's implicit scheme) is
// unconditionally stable for the linear problem and conserves its energy, at the price of a
// Newton iteration with a sparse factorisation (Eigen's SimplicialLDLT) per step; it pays off
// for slow, stiff, quasi-static loading (a tensile test at a low strain rate), where the
// response has no high frequencies worth resolving and the step can be 10 to 50 times
// Verlet's limit (bench/newmark_vs_verlet: 5x less CPU at 50x on an 800-sphere column, force
// within 0.5%), and not for impacts, cutting or wave problems. It treats rods (the whole eq. 3-5
// law) and frictionless Hertz contact implicitly, in one thread; friction and rigid bodies
// are refused with it, and conduction is sub-stepped to its own explicit limit.
enum class Integrator { kVelocityVerlet, kNewmark };

// How the threads' rows are dealt out (solver/row_balance.h). kWork: equal shares of the work
// model, so a run is bit-identical for a given thread count. kMeasured: every
// balance_interval steps the shares move towards equal busy times as each thread measured
// them (its CPU time less its waits' share), so that neither the work the model does not count nor a core
// the host slows holds the other threads back; results then vary from run to run at
// round-off, and a resumed run is not bit-identical to an uninterrupted one.
enum class RowBalance { kWork, kMeasured };

struct NewmarkParameters {
  // time_step = 0 chooses step_factor times the explicit stable limit [1], > 0.
  double step_factor = 10.0;
  int max_iterations = 25;    // Newton iterations per step before the run stops as diverged
  // Converged when the largest position correction is below this times the smallest
  // radius, or the largest residual force below this times the largest force [1].
  double tolerance = 1e-10;
};

struct SimulationOptions {
  Material material;
  double packing_fraction = kFccPackingFraction;        // see the conversion note above
  double conductivity_factor = kFccConductivityFactor;  // kappa_bulk / lambda
  RodParameters rods;
  ContactParameters contact;
  HeatParameters heat;
  // Verlet skin of the neighbour list, as a fraction of the largest radius [1].
  double neighbor_skin = 0.25;
  // Time step [s]: 0 chooses it as time_step_safety times the stable limit (stiffest rods
  // per particle, omega_max^2 = 2 max eig(sum_j k_ij n n^T) / m_i, exact for fcc and a chain,
  // plus the Hertz stiffness of 12 contacts at contact_reference_overlap). A value set by
  // hand must stay below that limit with Verlet; Newmark takes any positive step.
  double time_step = 0.0;
  double time_step_safety = 0.2;
  double contact_reference_overlap = 0.02;  // overlap, as a fraction of the smallest radius,
                                            // at which the Hertz stiffness enters the limit
  // false: a heat-only run (no forces, no motion), time step from conduction alone.
  bool mechanics = true;
  // true: each sphere's spin follows Euler's equation (the chapter's eq. 2) under the contacts'
  // friction torques. false: translational dynamics only (eq. 1 alone, which the chapter
  // states as the base case, eq. 2 being for when "rotational dynamics also has to be
  // considered"): the spheres keep zero spin, a contact's friction acts on the centres and
  // its slip is the centres' relative tangential motion. The chapter's rods carry no torque,
  // so with free spin a sphere that a tool's friction drags rolls instead of sliding
  // (docs/validation.md, cutting). Refused with beam bonds and rolling resistance, which act
  // on the spin.
  bool sphere_rotation = true;
  Integrator integrator = Integrator::kVelocityVerlet;
  NewmarkParameters newmark;
  int threads = 1;  // OpenMP threads of the force loops (results depend on it only at round-off)
  RowBalance row_balance = RowBalance::kWork;
  // Steps between two deals of the measured balance: each costs two barriers and a pass over
  // the rows' rods, and a window this long (about 30 ms on the paper cutting slice) times
  // the threads well above the clock's resolution and the host's short stalls.
  int balance_interval = 500;
  // The rods' forces go through a small ring per thread (solver/rod_pass.h, RodForceView)
  // once one slot per rod would take at least this many bytes, about where that buffer leaves
  // the L3 (measured: faster from 10^5 particles, slower below; docs/scaling.md). The same
  // bits either way: 0 always takes the ring, SIZE_MAX never (the tests compare the two).
  std::size_t rod_ring_min_bytes = std::size_t{16} << 20;
  // Divergence: the run stops when |energy balance error| exceeds this share of the energy
  // scale (E_0 + |W_external|), or on a non-finite value, checked every check_interval steps.
  double divergence_tolerance = 0.5;
  // Periodic boundary along y (periodic.h): period [m] (0: none) and the period's lower edge.
  double periodic_y = 0.0;
  double periodic_y_origin = 0.0;
};

// The one validator: the first broken rule, naming the parameter(s), or nullopt.
// Particle radii are checked by the Simulation (they live in Particles).
[[nodiscard]] std::optional<ParameterError> validate(const SimulationOptions& options);

}  // namespace demcal::solver
