#pragma once
// Shared by the solver tests that need a busy problem: an fcc block of 3 x 3 x 4 cells
// (r = 0.4 mm) struck from above by a one-cell cluster at 150 m/s, so that within a thousand
// steps rods yield and break, contacts slide with friction and the heat moves.
#include <gtest/gtest.h>

#include <memory>
#include <utility>

#include "solver/packing_fcc.h"
#include "solver/simulation.h"

namespace demcal::solver::testing {

// Damped rods that break early, rebounding contacts with friction.
inline SimulationOptions impact_options() {
  SimulationOptions o;
  o.rods.rod_damping = 0.05;
  o.rods.max_strain = 0.01;
  o.contact.friction = 0.3;
  o.contact.restitution = 0.7;
  return o;
}

// The block and the cluster, the cluster already moving; nothing held yet.
inline std::unique_ptr<Simulation> impact_block(const SimulationOptions& options) {
  const double r = 0.4e-3, a = fcc_lattice_constant(r);
  Particles p;
  add_fcc_block(p, {.radius = r, .size_x = 3 * a, .size_y = 3 * a, .size_z = 4 * a});
  const std::size_t target = p.size();
  add_fcc_block(p, {.radius = r, .size_x = a, .size_y = a, .size_z = a, .origin_x = a, .origin_y = a,
                    .origin_z = 4 * a + 2.2 * r});
  auto created = Simulation::create(std::move(p), options);
  EXPECT_TRUE(created.ok()) << created.error().message();
  auto sim = created ? std::move(created).value() : nullptr;
  if (sim == nullptr) return sim;
  ParticleGroup cluster;
  for (std::uint32_t i = static_cast<std::uint32_t>(target); i < sim->particles().size(); ++i) cluster.push_back(i);
  sim->set_velocity(cluster, {5.0, 0, -150.0});
  return sim;
}

}  // namespace demcal::solver::testing
