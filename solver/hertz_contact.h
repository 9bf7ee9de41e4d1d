#pragma once
// Hertz contact between two non-bonded spheres (or a sphere and a rigid wall), as stateless
// kernels: the tangential spring's displacement is the contact's state, passed in and out.
//
// Normal: F_n = K delta^(3/2) + D delta^(1/4) d(delta)/dt, K = (4/3) E* sqrt(R*),
//   1/E* = (1 - nu1^2)/E1 + (1 - nu2^2)/E2, 1/R* = 1/R1 + 1/R2 (wall: R* = R).
//   The dashpot D = alpha sqrt(m* K) scales like the Hertz stiffness sqrt(delta), so the
//   restitution coefficient does not depend on the impact speed; alpha(e) is found once at
//   set-up from the dimensionless collision u'' = -u^(3/2) - alpha u^(1/4) u' (see
//   hertz_damping_for_restitution). F_n is clamped at zero: contacts never pull.
// Tangential (Mindlin, no slip-dependent stiffness): spring k_t = 8 G* sqrt(R* delta), i.e.
//   k_t = tangential_ratio * 2 E* sqrt(R* delta) with tangential_ratio = 2 (1 - nu) / (2 - nu)
//   for equal materials, capped by Coulomb |F_t| <= mu F_n; the slip dissipates mu F_n |slip|.
//
// Units: SI. delta = r_i + r_j - |x_j - x_i| > 0 is the overlap [m].
#include <cmath>

namespace demcal::solver {

struct HertzPair {
  double stiffness;  // K = (4/3) E* sqrt(R*) [N/m^(3/2)]
  double damping;    // D = alpha sqrt(m* K) [N s / m^(5/4)]
};

// F_n(delta, d delta/dt) >= 0 [N].
inline double hertz_normal_force(const HertzPair& c, double overlap, double overlap_rate) {
  const double root = std::sqrt(overlap);
  const double f = c.stiffness * overlap * root + c.damping * std::sqrt(root) * overlap_rate;
  return f > 0.0 ? f : 0.0;
}

// Elastic energy of the normal spring, (2/5) K delta^(5/2) [J].
inline double hertz_normal_energy(const HertzPair& c, double overlap) {
  return 0.4 * c.stiffness * overlap * overlap * std::sqrt(overlap);
}

// Normal stiffness dF/d delta = (3/2) K sqrt(delta) = 2 E* sqrt(R* delta) [N/m].
inline double hertz_normal_stiffness(const HertzPair& c, double overlap) {
  return 1.5 * c.stiffness * std::sqrt(overlap);
}

// The elastic Hertz force K delta^(3/2) and its energy (2/5) K delta^(5/2) between two bonded
// spheres (ContactParameters::bonded_pairs), K = four_thirds_modulus sqrt(R*); no dashpot and
// no tangential spring: the rod carries the pair's damping and shear.
inline double bonded_hertz_force(double four_thirds_modulus, double r1, double r2, double overlap) {
  return four_thirds_modulus * std::sqrt(r1 * r2 / (r1 + r2) * overlap) * overlap;
}
inline double bonded_hertz_energy(double four_thirds_modulus, double r1, double r2, double overlap) {
  return 0.4 * bonded_hertz_force(four_thirds_modulus, r1, r2, overlap) * overlap;
}

struct TangentialUpdate {
  double fx, fy, fz;  // force on the first body from the tangential spring [N]
  double slip_work;   // energy dissipated by Coulomb slip in this step [J]
};

// Turns a contact spring's stretch (sx, sy, sz) into the tangent plane of the unit normal n,
// keeping its length, so that the history follows the pair as it rotates. The tangential and
// the rolling spring of a pair both do this each step.
inline void keep_in_tangent_plane(double& sx, double& sy, double& sz, double nx, double ny, double nz) {
  const double old = std::sqrt(sx * sx + sy * sy + sz * sz);
  const double sn = sx * nx + sy * ny + sz * nz;
  sx -= sn * nx, sy -= sn * ny, sz -= sn * nz;
  const double now = std::sqrt(sx * sx + sy * sy + sz * sz);
  if (now > 0) {
    const double keep = old / now;
    sx *= keep, sy *= keep, sz *= keep;
  }
}

// Tangential spring with Coulomb cap. (sx, sy, sz) is the spring's stretch [m], already
// rotated into the current tangent plane and advanced by the tangential relative
// displacement of the second body with respect to the first; it is shortened in place to
// the Coulomb limit when the contact slips.
inline TangentialUpdate coulomb_tangential(double k_t, double friction, double normal_force, double& sx,
                                           double& sy, double& sz) {
  double fx = k_t * sx, fy = k_t * sy, fz = k_t * sz;
  const double f2 = fx * fx + fy * fy + fz * fz;
  const double limit = friction * normal_force;
  double work = 0.0;
  if (f2 > limit * limit) {
    const double f = std::sqrt(f2);
    const double scale = limit / f;
    work = limit * (f - limit) / k_t;  // mu F_n times the slip (|s_trial| - |s_new|)
    sx *= scale, sy *= scale, sz *= scale;
    fx *= scale, fy *= scale, fz *= scale;
  }
  return {fx, fy, fz, work};
}

// Contact law of a run, derived once at set-up from the user's parameters.
struct HertzLaw {
  double effective_modulus;  // E* of two spheres of the same material [Pa]
  double wall_modulus;       // E* of a sphere on a rigid wall, E / (1 - nu^2) [Pa]
  double tangential_ratio;   // k_t / k_n = 2 (1 - nu) / (2 - nu)
  double damping_alpha;      // alpha of the dashpot for the wanted restitution
  double friction;           // Coulomb mu [1]
  double rolling_friction = 0.0;  // mu_r [1] of the rolling torque mu_r R* F_n (simulation_options.h)

  // Coefficients of one sphere pair of radii r1, r2 [m] and masses m1, m2 [kg] (a zero
  // inverse mass stands for an immovable particle).
  [[nodiscard]] HertzPair pair(double r1, double r2, double inv_m1, double inv_m2) const {
    const double r_eff = r1 * r2 / (r1 + r2);
    const double k = 4.0 / 3.0 * effective_modulus * std::sqrt(r_eff);
    const double inv_m = inv_m1 + inv_m2;
    const double m_eff = inv_m > 0 ? 1.0 / inv_m : 0.0;
    return {k, damping_alpha * std::sqrt(m_eff * k)};
  }
};

// alpha for which the dimensionless Hertz collision with the dashpot above rebounds with
// restitution e (0 < e <= 1; e = 1 gives 0). Solved by bisection on a fine RK4 integration;
// the relation is universal (it depends on nothing but e), so this runs once per set-up.
double hertz_damping_for_restitution(double restitution);

// Restitution of the dimensionless collision for a given alpha (the inverse of the above).
double hertz_restitution_for_damping(double alpha);

HertzLaw make_hertz_law(double contact_modulus, double poisson_ratio, double restitution, double friction);

}  // namespace demcal::solver
