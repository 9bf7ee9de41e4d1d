#pragma once
// The visco-elastic-plastic rod of the chapter's 'granular solid' (section 14.3.2.2), as a
// stateless kernel: the plastic strain is the rod's state, passed in and returned.
//
// Eq. (3): below yield the rod is linear elastic, sigma = E_rod * eps; past the yield strain
// eps_y (eps_0.2 in the chapter) it hardens linearly with slope k = hardening_ratio * E_rod,
// sigma = E_rod eps_y + k (eps - eps_y). On load reversal the elastic line is shifted (the
// chapter's sigma_0, eps_0): that is 1D linear kinematic hardening with the plastic strain
// eps_p as state, sigma = E (eps - eps_p), back stress alpha = H eps_p with the plastic
// modulus H = E k / (E - k), and the yield condition |sigma - alpha| <= sigma_y. Monotonic
// loading then follows eq. (3) exactly, unloading follows the shifted line of slope E, and
// reverse loading yields at alpha - sigma_y (the Bauschinger effect of Fig. 14.9/14.10), in
// tension and compression alike.
// Eq. (5): the rod breaks for good when its (tensile) strain reaches max_strain.
//
// Units: strain [1], stress [Pa], plastic work density [J/m^3] (times A L0 gives joules).
#include <cmath>

namespace demcal::solver {

// Derived once at set-up (SimulationOptions' validator guarantees 0 <= hardening_ratio < 1,
// yield_strain > 0, max_strain > yield_strain), never re-checked inside the loop.
struct RodLawCoefficients {
  double modulus = 0;          // E_rod [Pa]
  double yield_stress = 0;     // sigma_y = E_rod * yield_strain [Pa]
  double plastic_modulus = 0;  // H = E k / (E - k) [Pa], k = hardening_ratio * E_rod
  double max_strain = 0;       // eq. (5) [1]

  static RodLawCoefficients from(double rod_modulus, double yield_strain, double hardening_ratio,
                                 double max_strain) {
    const double k = hardening_ratio * rod_modulus;
    return {rod_modulus, rod_modulus * yield_strain, rod_modulus * k / (rod_modulus - k), max_strain};
  }
};

struct RodStressUpdate {
  double stress;          // sigma after the step [Pa]
  double plastic_strain;  // eps_p after the step [1]
  double plastic_work;    // integral of sigma d eps_p over the step [J/m^3]
};

// Return mapping for a strain increment that is monotonic within the step (true for an
// explicit step). The plastic work is exact for that path: along the hardening line sigma is
// linear in eps_p, so the integral is the mean of the start and end stress times d eps_p.
inline RodStressUpdate rod_stress(const RodLawCoefficients& c, double strain, double plastic_strain) {
  const double back = c.plastic_modulus * plastic_strain;
  const double trial = c.modulus * (strain - plastic_strain);
  const double excess = std::abs(trial - back) - c.yield_stress;
  if (excess <= 0.0) return {trial, plastic_strain, 0.0};
  const double sign = trial > back ? 1.0 : -1.0;
  const double d_plastic = sign * excess / (c.modulus + c.plastic_modulus);
  const double new_plastic = plastic_strain + d_plastic;
  const double new_back = c.plastic_modulus * new_plastic;
  const double work = (0.5 * (back + new_back) + sign * c.yield_stress) * d_plastic;
  return {c.modulus * (strain - new_plastic), new_plastic, work};
}

// Elastic energy density stored in the rod, 1/2 E (eps - eps_p)^2 [J/m^3].
inline double rod_elastic_energy_density(const RodLawCoefficients& c, double strain, double plastic_strain) {
  const double e = strain - plastic_strain;
  return 0.5 * c.modulus * e * e;
}

// Work per volume that a rod takes from rest to the tensile strain eps along eq. (3):
// 1/2 E eps^2 below yield, then sigma_y (eps - eps_y) + 1/2 k (eps - eps_y)^2 more on the
// hardening line (k = hardening_ratio E) [J/m^3].
inline double rupture_work_density(double modulus, double yield_strain, double hardening_ratio, double eps) {
  if (eps <= yield_strain) return 0.5 * modulus * eps * eps;
  const double u = eps - yield_strain;
  return modulus * yield_strain * (0.5 * yield_strain + u) + 0.5 * hardening_ratio * modulus * u * u;
}

// Crack-band scaling of eq. (5) (Bazant and Oh, 1983): a lattice of spheres of radius r has
// ~1/r^2 rods across a unit area of a crack, each taking A L0 w(eps_max) ~ r^3 w to rupture,
// so its fracture energy per area goes as r w(eps_max) and a fixed max_strain makes coarse
// specimens tougher (docs/validation.md, charpy). This returns the rupture strain at radius r
// that keeps r w(eps) = r_ref w(eps_ref): the fracture energy of max_strain = eps_ref at the
// reference radius r_ref. Exact inverse of rupture_work_density; eps_ref itself at r = r_ref.
inline double scaled_rupture_strain(double modulus, double yield_strain, double hardening_ratio, double eps_ref,
                                    double r_ref, double r) {
  if (r == r_ref) return eps_ref;  // exactly, so a run at the reference radius is the unscaled run
  const double w = rupture_work_density(modulus, yield_strain, hardening_ratio, eps_ref) * (r_ref / r);
  const double w_yield = 0.5 * modulus * yield_strain * yield_strain;
  if (w <= w_yield) return std::sqrt(2.0 * w / modulus);
  // 1/2 k u^2 + sigma_y u - (w - w_yield) = 0 for u = eps - eps_y >= 0, in the form without
  // cancellation (and exact for k = 0).
  const double sigma_y = modulus * yield_strain, k = hardening_ratio * modulus, c = w - w_yield;
  return yield_strain + 2.0 * c / (sigma_y + std::sqrt(sigma_y * sigma_y + 2.0 * k * c));
}

// Eq. (5), tension only: a rod squeezed together is taken over by the Hertz contact of its
// spheres once broken, so breaking it in compression would change nothing physical.
inline bool rod_breaks(const RodLawCoefficients& c, double strain) { return strain >= c.max_strain; }

}  // namespace demcal::solver
