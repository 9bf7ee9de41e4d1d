#include "solver/simulation_options.h"
#include "solver/parameter_error.h"

#include <cmath>
#include <sstream>
#include <string>

namespace demcal::solver {
namespace {

std::optional<ParameterError> positive(const char* name, double v) {
  if (std::isfinite(v) && v > 0) return std::nullopt;
  return ParameterError{{name}, std::string(name) + " = " + num(v) + ": must be positive"};
}

std::optional<ParameterError> non_negative(const char* name, double v) {
  if (std::isfinite(v) && v >= 0) return std::nullopt;
  return ParameterError{{name}, std::string(name) + " = " + num(v) + ": must be zero or positive"};
}

std::optional<ParameterError> unit_interval(const char* name, double v) {
  if (std::isfinite(v) && v >= 0 && v <= 1) return std::nullopt;
  return ParameterError{{name}, std::string(name) + " = " + num(v) + ": must lie in [0, 1]"};
}

}  // namespace

std::optional<ParameterError> validate(const SimulationOptions& o) {
  const std::optional<ParameterError> checks[] = {
      positive("density", o.material.density),
      non_negative("specific_heat", o.material.specific_heat),
      non_negative("conductivity", o.material.conductivity),
      positive("packing_fraction", o.packing_fraction),
      positive("conductivity_factor", o.conductivity_factor),
      positive("rod_modulus", o.rods.rod_modulus),
      positive("yield_strain", o.rods.yield_strain),
      non_negative("rod_damping", o.rods.rod_damping),
      non_negative("gap_tolerance", o.rods.gap_tolerance),
      positive("contact_modulus", o.contact.contact_modulus),
      non_negative("friction", o.contact.friction),
      non_negative("rolling_friction", o.contact.rolling_friction),
      non_negative("sphere_rolling_friction", o.contact.sphere_rolling_friction),
      unit_interval("taylor_quinney", o.heat.taylor_quinney),
      unit_interval("friction_heat_share", o.heat.friction_heat_share),
      positive("heat.time_step_safety", o.heat.time_step_safety),
      positive("initial_temperature", o.heat.initial_temperature),
      positive("neighbor_skin", o.neighbor_skin),
      non_negative("time_step", o.time_step),
      positive("time_step_safety", o.time_step_safety),
      positive("contact_reference_overlap", o.contact_reference_overlap),
      positive("divergence_tolerance", o.divergence_tolerance),
      non_negative("periodic_y", o.periodic_y),
  };
  for (const auto& c : checks) {
    if (c) return c;
  }
  if (!o.sphere_rotation) {
    if (o.rods.bond_model != BondModel::kRod) {
      return ParameterError{{"sphere_rotation", "bond_model"},
                            "sphere_rotation = none: bond_model must be rod (beam bonds bend and twist with the "
                            "spheres' spin)"};
    }
    if (o.contact.rolling_friction != 0 || o.contact.sphere_rolling_friction != 0) {
      return ParameterError{{"sphere_rotation", o.contact.rolling_friction != 0 ? "rolling_friction" : "sphere_rolling_friction"},
                            "sphere_rotation = none: rolling_friction = " + num(o.contact.rolling_friction) +
                                " and sphere_rolling_friction = " + num(o.contact.sphere_rolling_friction) +
                                " must be 0 (rolling resistance acts on a spin the spheres do not have)"};
    }
  }
  if (o.packing_fraction > 1) {
    return ParameterError{{"packing_fraction"}, "packing_fraction = " + num(o.packing_fraction) + ": must not exceed 1"};
  }
  if (!(o.rods.hardening_ratio >= 0 && o.rods.hardening_ratio < 1)) {
    return ParameterError{{"hardening_ratio"},
                          "hardening_ratio = " + num(o.rods.hardening_ratio) + ": must lie in [0, 1)"};
  }
  if (!(o.rods.max_strain > o.rods.yield_strain)) {
    return ParameterError{{"max_strain", "yield_strain"}, "max_strain = " + num(o.rods.max_strain) +
                                                              " must exceed yield_strain = " + num(o.rods.yield_strain)};
  }
  if (!(o.contact.poisson_ratio >= 0 && o.contact.poisson_ratio < 0.5)) {
    return ParameterError{{"poisson_ratio"},
                          "poisson_ratio = " + num(o.contact.poisson_ratio) + ": must lie in [0, 0.5)"};
  }
  if (!(o.contact.restitution > 0 && o.contact.restitution <= 1)) {
    return ParameterError{{"restitution"}, "restitution = " + num(o.contact.restitution) + ": must lie in (0, 1]"};
  }
  if (o.heat.max_interval < 1) {
    return ParameterError{{"heat.max_interval"}, "heat.max_interval = " + std::to_string(o.heat.max_interval) +
                                                     ": must be at least 1"};
  }
  if (o.threads < 1) {
    return ParameterError{{"threads"}, "threads = " + std::to_string(o.threads) + ": must be at least 1"};
  }
  if (o.balance_interval < 1) {
    return ParameterError{{"balance_interval"},
                          "balance_interval = " + std::to_string(o.balance_interval) + ": must be at least 1 step"};
  }
  if (o.time_step_safety >= 1) {
    return ParameterError{{"time_step_safety"},
                          "time_step_safety = " + num(o.time_step_safety) + ": must be below 1 (1 is the stability limit)"};
  }
  if (o.integrator == Integrator::kNewmark) {
    if (!(std::isfinite(o.newmark.step_factor) && o.newmark.step_factor > 0)) {
      return ParameterError{{"newmark.step_factor"}, "newmark.step_factor = " + num(o.newmark.step_factor) + ": must be positive"};
    }
    if (o.newmark.max_iterations < 1) {
      return ParameterError{{"newmark.max_iterations"}, "newmark.max_iterations = " +
                                                            std::to_string(o.newmark.max_iterations) + ": must be at least 1"};
    }
    if (!(std::isfinite(o.newmark.tolerance) && o.newmark.tolerance > 0 && o.newmark.tolerance < 1)) {
      return ParameterError{{"newmark.tolerance"}, "newmark.tolerance = " + num(o.newmark.tolerance) + ": must lie in (0, 1)"};
    }
    if (o.contact.bonded_pairs) {
      return ParameterError{{"integrator", "bonded_contact"},
                            "integrator = newmark: bonded_contact must be off (the implicit step assembles rods and "
                            "unbonded contacts only; use velocity Verlet)"};
    }
    if (o.rods.bond_model != BondModel::kRod) {
      return ParameterError{{"integrator", "bond_model"},
                            "integrator = newmark: bond_model must be rod (the implicit step assembles the rods' axial "
                            "forces only; use velocity Verlet for beam bonds)"};
    }
    if (o.contact.rolling_friction != 0) {
      return ParameterError{{"integrator", "rolling_friction"},
                            "integrator = newmark: rolling_friction = " + num(o.contact.rolling_friction) +
                                " must be 0 (the implicit step has no contact torques; use velocity Verlet)"};
    }
    if (o.contact.sphere_rolling_friction != 0) {
      return ParameterError{{"integrator", "sphere_rolling_friction"},
                            "integrator = newmark: sphere_rolling_friction = " + num(o.contact.sphere_rolling_friction) +
                                " must be 0 (the implicit step has no contact torques; use velocity Verlet)"};
    }
    if (o.contact.friction != 0) {
      return ParameterError{{"integrator", "friction"},
                            "integrator = newmark: friction = " + num(o.contact.friction) +
                                " must be 0 (the implicit step has no tangential springs; use velocity Verlet)"};
    }
  }
  return std::nullopt;
}

}  // namespace demcal::solver
