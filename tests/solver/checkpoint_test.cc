// Checkpoints: a run written to a file at some step and continued from it gives results
// bit-identical to the uninterrupted run.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <unistd.h>

#include "impact_fixture.h"
#include "solver/mesh.h"
#include "solver/packing_fcc.h"
#include "solver/rigid_body.h"
#include "solver/simulation.h"

namespace demcal::solver {
namespace {

using testing::impact_options;

std::unique_ptr<Simulation> impact_block() {
  auto sim = testing::impact_block(impact_options());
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
  auto resumption = Simulation::resume(path, impact_options());
  ASSERT_TRUE(resumption.ok()) << resumption.error().message();
  auto resumed = std::move(resumption).value();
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

// A block on a fixed plate, hit by a free striker (translating body with mass) while a
// spring-supported pivoting blade (co-simulated every 7 steps) scrapes its side: every kind
// of body, with contact history on all three at the moment of the checkpoint.
std::unique_ptr<Simulation> block_with_bodies() {
  const double r = 0.4e-3, a = fcc_lattice_constant(r);
  Particles p;
  add_fcc_block(p, {.radius = r, .size_x = 4 * a, .size_y = 3 * a, .size_z = 3 * a, .origin_z = 1.001 * r});
  auto created = Simulation::create(std::move(p), impact_options());
  EXPECT_TRUE(created.ok()) << created.error().message();
  auto sim = created ? std::move(created).value() : nullptr;
  const auto add = [&](RigidBody b) {
    const auto added = sim->add_body(std::move(b));
    EXPECT_TRUE(added.ok()) << added.error().message();
  };
  add(RigidBody::kinematic(make_rectangle(10 * a, 10 * a), Eigen::Vector3d::Zero(), Eigen::Matrix3d::Identity(), {}));
  auto striker = make_cylinder(2 * r, 3 * a, 16);
  EXPECT_TRUE(striker.ok());
  double z_top = 0;
  for (double z : sim->particles().z) z_top = std::max(z_top, z);
  // The striker's edge starts 0.1 r above the top spheres and comes down at 20 m/s.
  add(RigidBody::translating(std::move(striker).value(), Eigen::Vector3d(2 * a, 1.5 * a, z_top + 3.1 * r),
                             Eigen::Matrix3d::Identity(),
                             {.mass = 2e-3, .velocity = Eigen::Vector3d(0, 0, -20.0), .axis = Eigen::Vector3d::UnitZ()}));
  add(RigidBody::pivoting(make_box(Eigen::Vector3d(r, 3 * a, a)), Eigen::Vector3d(-1.9 * r, 1.5 * a, 2 * a), Eigen::Matrix3d::Identity(),
                          {.pivot = Eigen::Vector3d(-1.9 * r, 1.5 * a, 6 * a),
                           .axis = Eigen::Vector3d::UnitY(),
                           .stiffness = 50.0,
                           .damping = 1e-3,
                           .inertia = 1e-7,
                           .carrier_velocity = Eigen::Vector3d(2.0, 0, 0),
                           .coupling_steps = 7,
                           .substeps = 3}));
  return sim;
}

TEST(Checkpoint, RunWithRigidBodiesResumesBitIdentically) {
  auto whole = block_with_bodies();
  auto first = block_with_bodies();
  // 1203 steps: not a multiple of the blade's coupling interval, so the checkpoint falls
  // between two exchanges and the co-simulation's partial sums must travel with it.
  for (int s = 0; s < 1203; ++s) whole->step(), first->step();
  ASSERT_LT(first->bodies()[1].load_work(), 0) << "the striker must have hit the block (and been slowed) by the checkpoint";
  const std::string path = temp_path("demcal_checkpoint_bodies_");
  ASSERT_FALSE(first->save_checkpoint(path).has_value());
  first.reset();
  auto resumption = Simulation::resume(path, impact_options());
  ASSERT_TRUE(resumption.ok()) << resumption.error().message();
  auto resumed = std::move(resumption).value();
  std::filesystem::remove(path);
  ASSERT_EQ(resumed->bodies().size(), 3u);
  for (int s = 0; s < 1500; ++s) whole->step(), resumed->step();
  EXPECT_EQ(resumed->particles().x, whole->particles().x);
  EXPECT_EQ(resumed->particles().vz, whole->particles().vz);
  EXPECT_EQ(resumed->particles().wy, whole->particles().wy);
  for (std::size_t k = 0; k < 3; ++k) {
    const RigidBody &a = whole->bodies()[k], &b = resumed->bodies()[k];
    EXPECT_EQ(a.position(), b.position()) << "body " << k;
    EXPECT_EQ(a.rotation(), b.rotation()) << "body " << k;
    EXPECT_EQ(a.velocity(), b.velocity()) << "body " << k;
    EXPECT_EQ(a.load_work(), b.load_work()) << "body " << k;
    EXPECT_EQ(a.force, b.force) << "body " << k;
  }
  EXPECT_NE(whole->bodies()[2].angle(), 0.0) << "the blade must have turned";
  EXPECT_EQ(whole->bodies()[2].angle(), resumed->bodies()[2].angle());
  EXPECT_EQ(whole->bodies()[2].damping_work(), resumed->bodies()[2].damping_work());
  const EnergyBook a = whole->energy(), b = resumed->energy();
  EXPECT_EQ(a.external_work, b.external_work);
  EXPECT_EQ(a.friction, b.friction);
  EXPECT_EQ(a.contact_elastic, b.contact_elastic);
  EXPECT_EQ(a.balance_residual(), b.balance_residual());
}

TEST(Checkpoint, TruncatedCheckpointIsRefusedNotHalfRead) {
  auto sim = block_with_bodies();
  for (int s = 0; s < 50; ++s) sim->step();
  const std::string path = temp_path("demcal_checkpoint_truncated_");
  ASSERT_FALSE(sim->save_checkpoint(path).has_value());
  std::filesystem::resize_file(path, std::filesystem::file_size(path) - 40);
  const auto resumed = Simulation::resume(path, impact_options());
  ASSERT_FALSE(resumed.ok());
  EXPECT_EQ(resumed.error().path, path);
  EXPECT_EQ(resumed.error().message(), "checkpoint " + path + ": truncated or corrupt");
  std::filesystem::remove(path);
}

TEST(Checkpoint, AFileThatIsNotACheckpointIsRefusedByName) {
  const std::string path = temp_path("demcal_not_a_checkpoint_");
  std::ofstream(path) << "hello";
  const auto resumed = Simulation::resume(path, impact_options());
  ASSERT_FALSE(resumed.ok());
  EXPECT_EQ(resumed.error().message(), "checkpoint " + path + ": not a demcal checkpoint");
  std::filesystem::remove(path);
}

// Checkpoint I/O failures were once reported as a ParameterError named "checkpoint", as if a
// parameter had been refused: a CheckpointError names the file and what failed instead.
TEST(Checkpoint, AFileThatCannotBeWrittenIsACheckpointErrorNamingTheTemporary) {
  auto sim = block_with_bodies();
  const std::string path = temp_path("demcal_no_such_folder_") + "/checkpoint";
  const auto e = sim->save_checkpoint(path);
  ASSERT_TRUE(e.has_value());
  EXPECT_EQ(e->path, path + ".tmp");
  EXPECT_EQ(e->message(), "checkpoint " + path + ".tmp: cannot be opened for writing");
}

TEST(Checkpoint, OptionsCreateWouldRefuseDoNotFitAnyCheckpoint) {
  auto sim = block_with_bodies();
  const std::string path = temp_path("demcal_checkpoint_bad_options_");
  ASSERT_FALSE(sim->save_checkpoint(path).has_value());
  SimulationOptions refused = impact_options();
  refused.rods.max_strain = 0.5 * refused.rods.yield_strain;
  const auto resumed = Simulation::resume(path, refused);
  std::filesystem::remove(path);
  ASSERT_FALSE(resumed.ok());
  EXPECT_EQ(resumed.error().path, path);
  EXPECT_EQ(resumed.error().what.rfind("options refused: ", 0), 0u) << resumed.error().what;
}

}  // namespace
}  // namespace demcal::solver
