// Creating a run: validation, the material's masses, the rods, the stable time step, and the
// set-up helpers that hold, move or heat groups of particles. The rest of the class is split
// by concern: the Verlet time loop (simulation_verlet.cc), its force and heat passes
// (simulation_passes.cc), the threads' rows, halos and sums (simulation_threads.cc),
// checkpoints (simulation_checkpoint.cc), the probes (simulation_probes.cc) and the implicit
// step (simulation_newmark.cc).
#include "solver/simulation.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <string>

namespace demcal::solver {

Result<std::unique_ptr<Simulation>, ParameterError> Simulation::create(Particles particles,
                                                                       const SimulationOptions& options) {
  std::unique_ptr<Simulation> sim(new Simulation());
  sim->p_ = std::move(particles);
  sim->options_ = options;
  if (auto e = sim->set_up()) return std::move(*e);
  return sim;
}

std::optional<ParameterError> Simulation::set_up() {
  if (auto e = validate(options_)) return e;
  const SimulationOptions& o = options_;
  Particles& p = p_;
  const std::size_t n = p.size();
  if (n == 0) return ParameterError{{"particles"}, "particles: the run has none"};
  if (n >= std::numeric_limits<std::uint32_t>::max()) return ParameterError{{"particles"}, "particles: too many"};
  for (std::size_t i = 0; i < n; ++i) {
    if (!(p.radius[i] > 0) || !std::isfinite(p.radius[i])) {
      return ParameterError{{"radius"}, "radius = " + num(p.radius[i]) + " of particle " + std::to_string(i) +
                                            ": must be positive"};
    }
    if (!std::isfinite(p.x[i]) || !std::isfinite(p.y[i]) || !std::isfinite(p.z[i])) {
      return ParameterError{{"position"}, "position of particle " + std::to_string(i) + ": must be finite"};
    }
  }
  // Material conversion (simulation_options.h).
  const double particle_density = o.material.density / o.packing_fraction;
  inv_inertia_.assign(n, 0.0);
  for (std::size_t i = 0; i < n; ++i) {
    const double r = p.radius[i];
    const double m = particle_density * 4.0 / 3.0 * std::numbers::pi * r * r * r;
    p.mass[i] = m;
    p.inertia[i] = 0.4 * m * r * r;
    p.heat_capacity[i] = m * o.material.specific_heat;
    p.temperature[i] = o.heat.initial_temperature;
    const bool held = (p.flags[i] & (kParticleFixed | kParticlePrescribed)) != 0;
    if (p.flags[i] & kParticleFixed) p.vx[i] = p.vy[i] = p.vz[i] = p.wx[i] = p.wy[i] = p.wz[i] = 0;
    p.inv_mass[i] = held ? 0.0 : 1.0 / m;
    inv_inertia_[i] = held || !o.sphere_rotation ? 0.0 : 1.0 / p.inertia[i];
    if (!o.sphere_rotation) p.wx[i] = p.wy[i] = p.wz[i] = 0;
    if (p.flags[i] & kParticlePrescribed) prescribed_.push_back(static_cast<std::uint32_t>(i));
  }
  derive_laws();
  const PeriodicY periodic = periodic_y();
  rods_ = connect_touching_particles(p, o.rods.gap_tolerance, periodic);

  // Rod dashpots and the stable time step. Per particle, omega^2 <= 2 lambda_max(B_i) / m_i
  // with B_i = sum_j k_ij n n^T bounded by its largest absolute row sum (Gershgorin):
  // B = 4k I for an fcc particle gives omega_max^2 = 8 k/m, the lattice's exact value
  // (verification.md), and a chain's 4 k/m likewise.
  std::vector<double> row(3 * n, 0.0);  // |B| rows, 3 per particle (set-up only)
  std::vector<double> conductance(n, 0.0);
  for (std::uint32_t i = 0; i < n; ++i) {
    for (std::uint32_t r = rods_.row_start[i]; r < rods_.row_start[i + 1]; ++r) {
      const std::uint32_t j = rods_.second[r];
      const double k = o.rods.rod_modulus * rods_.area[r] * rods_.inv_rest_length[r];
      const double inv_m = p.inv_mass[i] + p.inv_mass[j];
      const double m_eff = inv_m > 0 ? 1.0 / inv_m : 0.0;
      rods_.damping[r] = o.rods.rod_damping * 2.0 * std::sqrt(k * m_eff);
      const double d[3] = {p.x[j] - p.x[i], periodic.image(p.y[j] - p.y[i]), p.z[j] - p.z[i]};
      const double inv_l2 = rods_.inv_rest_length[r] * rods_.inv_rest_length[r];
      for (int a = 0; a < 3; ++a) {
        double s = 0;
        for (int b = 0; b < 3; ++b) s += std::abs(d[a] * d[b]) * inv_l2;
        row[3 * i + a] += k * s, row[3 * j + a] += k * s;
      }
      const double g = conductivity_micro_ * rods_.area[r] * rods_.inv_rest_length[r];
      conductance[i] += g, conductance[j] += g;
    }
  }
  // Beam bonds: their transverse stiffness joins the rods' translational rows; their
  // rotational rows and translation-rotation terms bound the spheres' spin (beam_bonds.h).
  std::vector<double> rotational, coupling;
  if (o.rods.bond_model == BondModel::kBeam) {
    beams_.set_up(p, rods_, rod_law_, periodic);
    rotational.assign(n, 0.0), coupling.assign(n, 0.0);
    beams_.add_stiffness_bounds(p, rods_, periodic, row, rotational, coupling);
  }
  double r_min = p.radius[0], r_max = p.radius[0];
  for (double r : p.radius) r_min = std::min(r_min, r), r_max = std::max(r_max, r);
  double omega2 = 0, heat_rate = 0;
  for (std::size_t i = 0; i < n; ++i) {
    if (p.inv_mass[i] == 0) continue;
    const double b = std::max({row[3 * i], row[3 * i + 1], row[3 * i + 2]});
    // Hertz at the reference overlap, 12 neighbours: B = 4 k_n I as for the rods; with
    // friction the tangential springs also turn the spheres, 60 k_t / m for 12 contacts.
    const double overlap = o.contact_reference_overlap * r_min;
    const HertzPair c = hertz_.pair(p.radius[i], p.radius[i], p.inv_mass[i], p.inv_mass[i]);
    const double kn = hertz_normal_stiffness(c, overlap);
    double contact = 8.0 * kn;
    if (o.contact.friction > 0) contact += 60.0 * hertz_.tangential_ratio * kn;
    omega2 = std::max(omega2, (2.0 * b + contact) * p.inv_mass[i]);
    if (beams_.enabled()) {
      // Gershgorin on the mass-normalised stiffness: the translation-rotation terms enter
      // both rows divided by sqrt(m I).
      const double cross = coupling[i] * std::sqrt(p.inv_mass[i] * inv_inertia_[i]);
      omega2 = std::max({omega2, (2.0 * b + contact) * p.inv_mass[i] + cross, rotational[i] * inv_inertia_[i] + cross});
    }
  }
  for (std::size_t i = 0; i < n; ++i) {
    // Touching contacts conduct through their contact disc pi R* delta; 12 at the reference
    // overlap are added to the rods' conductance.
    const double r_eff = 0.5 * p.radius[i];
    const double g_contact = 12.0 * conductivity_micro_ * std::numbers::pi * r_eff * o.contact_reference_overlap *
                             r_min / (2.0 * p.radius[i]);
    if (p.heat_capacity[i] > 0) heat_rate = std::max(heat_rate, (conductance[i] + g_contact) / p.heat_capacity[i]);
  }
  // Forward-Euler conduction is stable for dt < 2 / lambda_max, lambda_max <= 2 max sum G / C.
  const double dt_heat = (o.heat.enabled && heat_rate > 0) ? 1.0 / heat_rate : std::numeric_limits<double>::infinity();
  if (o.mechanics) {
    dt_stable_ = omega2 > 0 ? 2.0 / std::sqrt(omega2) : std::numeric_limits<double>::infinity();
    if (!std::isfinite(dt_stable_)) {
      // Nothing is free to move (or no stiffness): the step only needs to resolve heat.
      dt_stable_ = std::isfinite(dt_heat) ? dt_heat : 1e-6;
    }
  } else {
    if (!std::isfinite(dt_heat)) return ParameterError{{"mechanics", "heat.enabled"}, "mechanics = false needs heat.enabled and a conductivity above zero"};
    dt_stable_ = dt_heat;
  }
  const bool implicit = o.mechanics && o.integrator == Integrator::kNewmark;
  if (o.time_step > 0) {
    if (!implicit && o.time_step > dt_stable_) {
      return ParameterError{{"time_step"}, "time_step = " + num(o.time_step) + ": above the stable limit " + num(dt_stable_)};
    }
    dt_ = o.time_step;
  } else if (implicit) {
    dt_ = o.newmark.step_factor * dt_stable_;
  } else {
    dt_ = (o.mechanics ? o.time_step_safety : o.heat.time_step_safety) * dt_stable_;
  }
  if (implicit) {
    // The step is above conduction's explicit limit as often as not: sub-step it.
    heat_interval_ = 1;
    heat_substeps_ = std::isfinite(dt_heat) ? static_cast<int>(std::ceil(dt_ / (o.heat.time_step_safety * dt_heat))) : 1;
    heat_substeps_ = std::max(heat_substeps_, 1);
  } else if (o.mechanics) {
    const double steps = std::floor(o.heat.time_step_safety * dt_heat / dt_);
    heat_interval_ = static_cast<int>(std::clamp(steps, 1.0, static_cast<double>(o.heat.max_interval)));
  } else {
    heat_interval_ = 1;
  }

  temperature0_.assign(p.temperature.begin(), p.temperature.end());
  heat_pending_.assign(n, 0.0);
  held_temperature_.assign(n, 0);
  if (periodic.on() && !(periodic.length > 2 * (2 * r_max + o.neighbor_skin * r_max))) {
    return ParameterError{{"periodic_y"}, "periodic_y = " + std::to_string(periodic.length) +
                                              " m must exceed twice the neighbour cut-off 2 (2 r_max + skin) = " +
                                              std::to_string(2 * (2 * r_max + o.neighbor_skin * r_max)) + " m"};
  }
  nl_.build(p, rods_, o.neighbor_skin * r_max, periodic);
  allocate_scratch();
  return std::nullopt;
}

void Simulation::derive_laws() {
  const SimulationOptions& o = options_;
  conductivity_micro_ = o.material.conductivity / o.conductivity_factor;
  rod_law_ = RodLawCoefficients::from(o.rods.rod_modulus, o.rods.yield_strain, o.rods.hardening_ratio, o.rods.max_strain);
  hertz_ = make_hertz_law(o.contact.contact_modulus, o.contact.poisson_ratio, o.contact.restitution, o.contact.friction);
  hertz_.rolling_friction = o.contact.sphere_rolling_friction;
  // The same law between a sphere and a rigid triangle; the mesh code puts the heated share
  // of the slip into heat_rate, which mesh_pass() moves into the pending heat.
  mesh_law_ = {o.contact.contact_modulus, o.contact.poisson_ratio, o.contact.restitution, o.contact.friction,
               o.heat.enabled ? o.heat.friction_heat_share : 0.0, o.contact.rolling_friction};
}

void Simulation::allocate_scratch() {
  threads_ = options_.threads;
#ifndef DEMCAL_HAVE_OPENMP
  threads_ = 1;
#endif
  size_thread_scratch();
  index_rods();
  partition_rows();
}

void Simulation::index_rods() {
  const std::size_t n = p_.size(), m = rods_.size();
  rod_first_.resize(m);
  incoming_start_.assign(n + 1, 0);
  for (std::uint32_t i = 0; i < n; ++i) {
    for (std::uint32_t r = rods_.row_start[i]; r < rods_.row_start[i + 1]; ++r) {
      rod_first_[r] = i;
      ++incoming_start_[rods_.second[r] + 1];
    }
  }
  for (std::size_t i = 0; i < n; ++i) incoming_start_[i + 1] += incoming_start_[i];
  incoming_rod_.resize(m);
  std::vector<std::uint32_t> next(incoming_start_.begin(), incoming_start_.end() - 1);
  for (std::uint32_t r = 0; r < m; ++r) incoming_rod_[next[rods_.second[r]]++] = r;
  rod_force_.assign(m, Quad{});
  // The ring must hold, from the earliest rod a chunk's gather reads (its first particle's own
  // row, or an incoming rod of any of its particles) to the chunk's last rod: for any chunk
  // of kRodChunkRows rows starting anywhere, at most the bound below. The boundary rows'
  // gather, last, reads back from the middle's end, which is within it too.
  rod_ring_slots_ = 0;
  if (m * sizeof(Quad) >= options_.rod_ring_min_bytes && n > 0) {
    std::uint32_t reach = 4;
    for (std::uint32_t i = 0; i < n; ++i) {
      std::uint32_t earliest = rods_.row_start[i];
      for (std::uint32_t k = incoming_start_[i]; k < incoming_start_[i + 1]; ++k) {
        earliest = std::min(earliest, incoming_rod_[k]);
      }
      const std::uint32_t end = rods_.row_start[std::min<std::size_t>(n, std::size_t{i} + kRodChunkRows)];
      reach = std::max(reach, end - earliest);
    }
    std::uint32_t slots = 4;
    while (slots < reach) slots *= 2;
    if (slots < m / 2) rod_ring_slots_ = slots;
  }
  position_mirror_.assign(n, Quad{});
  velocity_mirror_.assign(n, Quad{});
}

// ---- helpers ------------------------------------------------------------------------------

void Simulation::fix(std::span<const std::uint32_t> group) {
  for (std::uint32_t i : group) {
    const double ke = 0.5 * p_.mass[i] * (p_.vx[i] * p_.vx[i] + p_.vy[i] * p_.vy[i] + p_.vz[i] * p_.vz[i]);
    if (started_) external_ -= ke;  // the clamp takes the particle's kinetic energy out
    p_.flags[i] = static_cast<std::uint8_t>((p_.flags[i] & ~kParticlePrescribed) | kParticleFixed);
    p_.vx[i] = p_.vy[i] = p_.vz[i] = p_.wx[i] = p_.wy[i] = p_.wz[i] = 0;
    p_.inv_mass[i] = 0, inv_inertia_[i] = 0;
  }
  std::erase_if(prescribed_, [&](std::uint32_t i) { return (p_.flags[i] & kParticlePrescribed) == 0; });
  update_external_power();
}

void Simulation::prescribe_velocity(std::span<const std::uint32_t> group, const Vec3& v) {
  for (std::uint32_t i : group) {
    const double before = p_.vx[i] * p_.vx[i] + p_.vy[i] * p_.vy[i] + p_.vz[i] * p_.vz[i];
    const double after = v[0] * v[0] + v[1] * v[1] + v[2] * v[2];
    if (started_) external_ += 0.5 * p_.mass[i] * (after - before);
    if ((p_.flags[i] & kParticlePrescribed) == 0) prescribed_.push_back(i);
    p_.flags[i] = static_cast<std::uint8_t>((p_.flags[i] & ~kParticleFixed) | kParticlePrescribed);
    p_.vx[i] = v[0], p_.vy[i] = v[1], p_.vz[i] = v[2];
    p_.inv_mass[i] = 0, inv_inertia_[i] = 0;
  }
  std::sort(prescribed_.begin(), prescribed_.end());
  update_external_power();
}

void Simulation::set_velocity(std::span<const std::uint32_t> group, const Vec3& v) {
  for (std::uint32_t i : group) {
    if (p_.flags[i] & (kParticleFixed | kParticlePrescribed)) continue;
    if (started_) {
      const double before = p_.vx[i] * p_.vx[i] + p_.vy[i] * p_.vy[i] + p_.vz[i] * p_.vz[i];
      external_ += 0.5 * p_.mass[i] * (v[0] * v[0] + v[1] * v[1] + v[2] * v[2] - before);
    }
    p_.vx[i] = v[0], p_.vy[i] = v[1], p_.vz[i] = v[2];
  }
}

Result<std::size_t, ParameterError> Simulation::add_body(RigidBody body) {
  if (auto e = body.validate()) return std::move(*e);
  if (options_.integrator == Integrator::kNewmark) {
    return ParameterError{{"integrator"}, "integrator = newmark: rigid bodies are not supported by the implicit step; use velocity Verlet"};
  }
  const std::size_t index = bodies_.size();
  body_load_work_ += body.load_work();
  bodies_.push_back(std::move(body));
  return index;
}

std::optional<ParameterError> Simulation::set_surface_heat(std::size_t body, SurfaceHeat heat) {
  if (body >= bodies_.size()) {
    return ParameterError{{"surface_heat"}, "body " + std::to_string(body) + " does not exist (" +
                                                std::to_string(bodies_.size()) + " bodies)"};
  }
  if (!options_.heat.enabled) return ParameterError{{"heat"}, "a body's thermal surface needs heat enabled"};
  if (surface_heat_.size() < bodies_.size()) surface_heat_.resize(bodies_.size());
  surface_heat_[body] = std::move(heat);
  mesh_contacts_.record_spots(true);
  return std::nullopt;
}

void Simulation::hold_temperature(std::span<const std::uint32_t> group, double t) {
  for (std::uint32_t i : group) {
    if (started_) heat_through_held_ += p_.heat_capacity[i] * (t - p_.temperature[i]);
    held_temperature_[i] = 1;
    p_.temperature[i] = t;
  }
}

void Simulation::start_book() {
  // The first step fixes E_0: initial conditions set until now belong to it.
  started_ = true;
  temperature0_.assign(p_.temperature.begin(), p_.temperature.end());
  if (options_.mechanics) evaluate_forces();
  plastic_ = viscous_ = friction_ = broken_energy_ = external_ = heat_generated_ = heat_through_held_ = 0;
  for (double& q : heat_pending_) q = 0;
  for (double& w : rods_.plastic_work) w = 0;
  initial_energy_ = 0;
  initial_energy_ = energy().stored();
  update_external_power();
}

}  // namespace demcal::solver
