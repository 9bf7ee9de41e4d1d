#pragma once
// The beam bond (bond_model = beam): the chapter's rod (eq. 3-5, solver/rod_pass.h) with the
// bending and twisting stiffness of a short solid bar of the rod's cross-section beside its
// axial force, so that a bond resists the relative rotation of its spheres. Not in the
// chapter; added because a network of central-force rods cannot separate a Charpy bar
// (docs/validation.md, charpy): the last row of spheres under the striker joins the two halves
// like a pin joint, which turns without stretching any rod, so the halves fold about it
// whatever max_strain is.
//
// What the axial part is: exactly the rod of eq. (3)-(5), computed by the rod pass as before
// (a straight bond pulled along its axis behaves as the rod and breaks at max_strain).
// What this adds: each bond i-j is an Euler-Bernoulli beam element between the two centres
// (rest length L0, radius r_b = (r_i + r_j) / 2, the rod's A = pi r_b^2 of eq. 4, I = pi r_b^4
// / 4, J = 2 I, E = E_rod, G = E / (2 (1 + nu)), nu = 0.3), co-rotational: each sphere
// carries an orientation (a unit quaternion, turned by its angular velocity), and each bond
// end a tangent e fixed in its sphere (at the start the bond axis n0, and -n0 at j). With the
// bond axis n, the ends' rotations relative to the chord are theta_i = n x e_i and
// theta_j = e_j x n, and the stored energy is the beam element's
//     U = 2 E I / L0 (|theta_i|^2 + theta_i . theta_j + |theta_j|^2) + 1/2 G J / L0 s^2,
// s = n . (t_i x t_j) the sine of the twist between two reference vectors t fixed in the
// spheres across the axis. The forces (across the axis: the beam's shear) and torques are the
// exact gradients of U, so the bond is conservative and Verlet keeps its energy as it keeps
// the rods' (a spring of state accumulated from velocities does not: docs/validation.md).
// Plasticity: an end whose moment g = dU/dtheta exceeds the section's limit moment
// M_y = sigma_y 4 r_b^3 / 3 (every fibre at the rod's yield stress: the plastic hinge) turns its
// tangent in the sphere, towards the chord, until |g| = M_y (perfectly plastic bending); the
// twist likewise at its limit torque T_y = tau_y 2 pi r_b^3 / 3, tau_y = sigma_y / sqrt(3).
// The plastic work is the limit load times the plastic turn (as along the path, like the
// rods' in rod_law.h), heated by Taylor-Quinney as the rods' is.
// A bond that breaks is booked at the half step: its energy less the work its loads would
// have done in the half kick they are left out of (Verlet's first-order error of removing a
// loaded spring at a step's end; docs/validation.md, charpy).
// Failure (eq. 5 at the bond's extreme fibre): with the total end rotations theta_i, theta_j
// measured from the original tangents (plastic turns included) and the element's end
// curvatures kappa = 2 |2 theta_end + theta_other| / L0, the fibre strain is
// eps_f = eps_axial + r_b max(kappa_i, kappa_j) and the twist's shear strain gamma =
// |s_total| r_b / L0; the bond breaks when eps_1 = eps_f / 2 + sqrt(eps_f^2 / 4 + gamma^2 / 4)
// reaches max_strain, and its spheres no longer overlap or feel the bonded Hertz law already
// (a broken pair is handed to the Hertz law of unbonded spheres; at an overlap, without bonded
// Hertz, that would create energy). For a bond pulled along its axis eps_1 = eps_axial: eq. (5)
// as written.
//
// The pass runs in three parts, each on every thread over its own rows, so that no two threads
// write the same word and one thread adds the same numbers in the same order as a serial
// pass over the bonds would (the same bits; beam_bonds.cc):
//  - turn_orientations, in the drift: every sphere's orientation turns by its half-step
//    angular velocity over the step (the rotational drift);
//  - compute, after every thread has drifted: the loads of the bonds of the thread's rows
//    into a per-bond buffer (force on the first end, the two ends' torques, the heat each end
//    gets), with the returns and breaks of those bonds. The loads of its quiet bonds (below
//    their yield loads, clear of max_strain) come four at a time from branch-free four-double
//    vectors, in the pass's AVX-512 and AVX2 clones: those never turned plastically without
//    reading their vectors (still n0, -n0, t0, t0), those turned before from their vectors and
//    the original ones turned with the spheres; any other bond goes through the full path
//    (returns, failure, loads), from the same templates;
//  - gather, after the lower threads have computed: each particle of the thread's rows adds the
//    loads of its incoming bonds (those whose second end it is, in bond order), then of its
//    own row's, exactly the order in which a serial pass over the bonds reaches it.
// The rod pass, the solver's hot AVX2 loop, stays as it is.
//
// Units: SI; strains [1], rotations [rad], forces [N], moments [N m], energies [J].
#include <cstddef>
#include <cstdint>
#include <iosfwd>
#include <vector>

#include "solver/particles.h"
#include "solver/periodic.h"
#include "solver/rod_law.h"
#include "solver/rod_pass.h"
#include "solver/rods.h"

namespace demcal::solver {

inline constexpr double kBeamPoissonRatio = 0.3;

struct BeamPassSums {
  double plastic = 0;  // plastic work of the step's bending and twist returns [J]
  double broken = 0;   // elastic energy (axial and beam parts) of the bonds this pass broke [J]
  double heat = 0;     // plastic heat booked [J]
  std::size_t broken_count = 0;  // bonds this pass broke (those the rod pass broke are counted there)
};

class BeamBonds {
 public:
  // Sets up the bonds of the run's rods at the present positions (unloaded: every tangent on
  // its bond axis) and every sphere's orientation to the identity.
  void set_up(const Particles& p, const Rods& rods, const RodLawCoefficients& law, const PeriodicY& periodic);
  [[nodiscard]] bool enabled() const noexcept { return on_; }

  // Per-particle stiffness bounds for the stable time step: adds each element's transverse
  // stiffness to the translational Gershgorin rows (3 per particle, beside the rods' axial
  // ones; the caller doubles them for the neighbour's block), and returns in rotational[i]
  // the bound of the rotational row (own and neighbour blocks) and in coupling[i] the
  // translation-rotation terms of particle i.
  void add_stiffness_bounds(const Particles& p, const Rods& rods, const PeriodicY& periodic, std::vector<double>& row,
                            std::vector<double>& rotational, std::vector<double>& coupling) const;

  // The rotational drift of particles [a, b): each orientation turns by the present
  // (half-step) angular velocity over dt.
  void turn_orientations(const Particles& p, double dt, std::uint32_t a, std::uint32_t b);

  // The bonds of rows [a, b) (the bonds whose first end is in them) at the particles' present
  // positions and orientations: plastic returns, then breaks by the fibre criterion (taking
  // back the axial force the rod pass applied this step from the per-rod buffer g, as the rod
  // pass itself applies none to a rod it breaks), then the loads of the intact bonds, all into
  // the per-bond load buffer that gather() reads. Writes no particle. dt: the step, for the
  // booking of a break at the half step (0 at a run's first evaluation).
  // bonded_hertz_modulus: 4/3 E* of the bonded Hertz term (ContactParameters::bonded_pairs),
  // 0 when it is off.
  // positions: the rod pass's mirror of p's x, y, z (RodPass::pos), as fresh as p.
  BeamPassSums compute(const Particles& p, const Quad* positions, Rods& rods, const Quad* g, const RodLawCoefficients& law,
                       const PeriodicY& periodic, double dt, double taylor_quinney_half, double bonded_hertz_modulus,
                       std::uint32_t a, std::uint32_t b);
  // Particles [a, b) add the loads compute() left for their bonds into p.f and p.t, and the
  // bonds' plastic heat into pending_heat: first the incoming bonds' (incoming_rod
  // [incoming_start[i], incoming_start[i + 1]), in bond order), then their own row's.
  void gather(Particles& p, const Rods& rods, const std::uint32_t* incoming_start, const std::uint32_t* incoming_rod,
              double* pending_heat, std::uint32_t a, std::uint32_t b) const;

  // Elastic energy of the bending and twist of the intact bonds at the present state [J].
  [[nodiscard]] double elastic_energy(const Particles& p, const Rods& rods, const PeriodicY& periodic) const;

  void save(std::ostream& out) const;
  // Reads what save wrote; false on a mismatch (another bond_model, other sizes, truncation).
  [[nodiscard]] bool load(std::istream& in, std::size_t particles, std::size_t rods);
  [[nodiscard]] double bytes_per_rod() const noexcept {
    return on_ ? 23.0 * sizeof(double) + sizeof(BondLoad) + 3.0 : 0.0;
  }
  [[nodiscard]] double bytes_per_particle() const noexcept { return on_ ? 4.0 * sizeof(double) : 0.0; }

 private:
  struct Ends;  // one bond's geometry at the present state (beam_bonds.cc)
  [[nodiscard]] Ends ends(const Particles& p, const PeriodicY& periodic, std::uint32_t i,
                          std::uint32_t j, std::size_t r) const;

  // What compute() left for one bond: the force on its first end (minus it on the second),
  // the torques on the second end and on the first, and the plastic heat each end gets [N,
  // N m, J]; which of them apply is in load_kind_ (kLoad* bits), so that a bond that gives
  // nothing adds nothing. One record per bond, in the order gather() reads them: a
  // particle's incoming bonds are scattered, and each gives it the record's first six.
  struct BondLoad {
    double f[3], torque_j[3], torque_i[3], heat;
  };
  static constexpr std::uint8_t kLoadForce = 1, kLoadTorques = 2, kLoadHeat = 4;
  bool on_ = false;
  // Per particle: orientation quaternion (w, x, y, z), body to world, one Quad each (the
  // batch loop reads four bonds' ends with one load each).
  std::vector<Quad> orientation_;
  // Per bond, constant: 2 E I / L0 [N m], G J / L0 [N m], M_y, T_y [N m], r_b [m], and the
  // original axis n0 and twist reference t0 (body frames = world frame at the start).
  std::vector<double> bend_, twist_, moment_yield_, twist_yield_, radius_;
  std::vector<double> n0_[3], t0_[3];
  // Per bond, state: the ends' tangents and twist references in their spheres' frames.
  std::vector<double> ei_[3], ej_[3], ti_[3], tj_[3];
  std::vector<std::uint8_t> alive_;  // 0 once broken and its energy booked
  // 1 while the bond has never turned plastically: its vectors in the spheres are still n0,
  // -n0, t0, t0 (the batch loop's quiet test, without reading them).
  std::vector<std::uint8_t> pristine_;
  std::vector<BondLoad> loads_;
  std::vector<std::uint8_t> load_kind_;
};

}  // namespace demcal::solver
