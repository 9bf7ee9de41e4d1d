#pragma once
// Where a run's energy is [J]: the stored terms at the current state and the accumulated
// dissipation and external work, so that the balance
//   E_kin + E_rot + E_rod + E_contact + W_plastic + W_viscous + W_friction + E_broken
//     = E_0 + W_external
// can be checked at any step (verification.md, Energy book). Heat is not a separate term of
// that balance: it is the share of W_plastic and W_friction that became temperature, checked
// by sum m c dT + heat_in_bodies = heat_generated (+ heat through held temperatures).
namespace demcal::solver {

struct EnergyBook {
  // stored now
  double kinetic = 0;          // sum 1/2 m v^2
  double rotational = 0;       // sum 1/2 I w^2
  double rod_elastic = 0;      // sum 1/2 E_rod (eps - eps_p)^2 A L0 over intact rods
  double contact_elastic = 0;  // Hertz normal 2/5 K delta^(5/2) + tangential 1/2 k_t s^2
  // accumulated since the start
  double plastic = 0;          // rods' plastic work, integral of sigma d eps_p A L0
  double viscous = 0;          // rods' dashpots and the Hertz normal damping
  double friction = 0;         // Coulomb slip work (particle pairs and meshes)
  double broken_rods = 0;      // elastic energy a rod held when eq. (5) removed it
  double external_work = 0;    // work of prescribed-velocity particles and rigid bodies on the particles
  double heat = 0;             // sum m c (T - T_0) over the particles
  double heat_generated = 0;   // taylor_quinney W_plastic + friction_heat_share W_friction
  double heat_through_held = 0;  // heat that particles with held temperature took in (a bath)
  double heat_in_bodies = 0;     // heat the bodies' thermal surfaces took in (surface_heat.h)
  double initial = 0;          // E_0: stored energy at the start

  [[nodiscard]] double stored() const { return kinetic + rotational + rod_elastic + contact_elastic; }
  [[nodiscard]] double dissipated() const { return plastic + viscous + friction + broken_rods; }
  // (stored + dissipated) - (E_0 + W_external)
  [[nodiscard]] double balance_residual() const { return stored() + dissipated() - (initial + external_work); }
  // The residual over the energy scale E_0 + |W_external| (or the sum of terms when that is 0).
  [[nodiscard]] double balance_error() const {
    double scale = (initial > 0 ? initial : -initial) + (external_work > 0 ? external_work : -external_work);
    if (scale <= 0) scale = stored() + dissipated();
    return scale > 0 ? balance_residual() / scale : 0.0;
  }
};

}  // namespace demcal::solver
