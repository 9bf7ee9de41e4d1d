// Checkpoints: a run written to a file at some step and continued from it gives results
// bit-identical to the uninterrupted run.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <unistd.h>

#include "solver/packing_fcc.h"
#include "solver/simulation.h"

namespace demcal::solver {
namespace {

SimulationOptions impact_options() {
  SimulationOptions o;
  o.rods.rod_damping = 0.05;
  o.rods.max_strain = 0.01;
  o.contact.friction = 0.3;
  o.contact.restitution = 0.7;
  return o;
}

std::unique_ptr<Simulation> impact_block() {
  const double r = 0.4e-3, a = fcc_lattice_constant(r);
  Particles p;
  add_fcc_block(p, {.radius = r, .size_x = 3 * a, .size_y = 3 * a, .size_z = 4 * a});
  const std::size_t target = p.size();
  add_fcc_block(p, {.radius = r, .size_x = a, .size_y = a, .size_z = a, .origin_x = a, .origin_y = a,
                    .origin_z = 4 * a + 2.2 * r});
  ParameterError error;
  auto sim = Simulation::create(std::move(p), impact_options(), &error);
  EXPECT_NE(sim, nullptr) << error.message();
  ParticleGroup cluster;
  for (std::uint32_t i = static_cast<std::uint32_t>(target); i < sim->particles().size(); ++i) cluster.push_back(i);
  sim->set_velocity(cluster, {5.0, 0, -150.0});
  sim->prescribe_velocity(sim->select([](double, double, double z) { return z < 1e-4; }), {0.1, 0, 0});
  return sim;
}

std::string temp_path(const char* name) {
  return (std::filesystem::temp_directory_path() / (std::string(name) + std::to_string(::getpid()))).string();
}

TEST(Checkpoint, ResumedRunIsBitIdenticalToTheUninterruptedOne) {
  auto whole = impact_block();
  auto first = impact_block();
  for (int s = 0; s < 1500; ++s) whole->step(), first->step();
  const std::string path = temp_path("demcal_checkpoint_");
  ASSERT_FALSE(first->save_checkpoint(path).has_value());
  first.reset();
  ParameterError error;
  auto resumed = Simulation::resume(path, impact_options(), &error);
  ASSERT_NE(resumed, nullptr) << error.message();
  std::filesystem::remove(path);
  for (int s = 0; s < 1500; ++s) whole->step(), resumed->step();
  EXPECT_GT(whole->broken_rods(), 0u);
  EXPECT_EQ(resumed->steps(), whole->steps());
  EXPECT_EQ(resumed->time(), whole->time());
  EXPECT_EQ(resumed->particles().x, whole->particles().x);
  EXPECT_EQ(resumed->particles().vy, whole->particles().vy);
  EXPECT_EQ(resumed->particles().wz, whole->particles().wz);
  EXPECT_EQ(resumed->particles().temperature, whole->particles().temperature);
  EXPECT_EQ(resumed->rods().plastic_strain, whole->rods().plastic_strain);
  EXPECT_EQ(resumed->neighbors().sx, whole->neighbors().sx);
  const EnergyBook a = whole->energy(), b = resumed->energy();
  EXPECT_EQ(a.external_work, b.external_work);
  EXPECT_EQ(a.plastic, b.plastic);
  EXPECT_EQ(a.balance_residual(), b.balance_residual());
}

TEST(Checkpoint, AFileThatIsNotACheckpointIsRefusedByName) {
  const std::string path = temp_path("demcal_not_a_checkpoint_");
  std::ofstream(path) << "hello";
  ParameterError error;
  EXPECT_EQ(Simulation::resume(path, impact_options(), &error), nullptr);
  EXPECT_EQ(error.message(), "checkpoint: checkpoint " + path + ": not a demcal checkpoint");
  std::filesystem::remove(path);
}

}  // namespace
}  // namespace demcal::solver
