// A sphere bouncing on a rigid plane mesh, run through the Simulation's time loop: the Hertz
// wall impact (verification.md: R* = R, m* = m, E* = E / (1 - nu^2)) and the energy book
// with a moving body.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "solver/mesh.h"
#include "solver/rigid_body.h"
#include "solver/simulation.h"

namespace demcal::solver {
namespace {

constexpr double kR = 1e-3, kE = 210e9, kNu = 0.3, kRho = 7850;

std::unique_ptr<Simulation> sphere_above_plane(double speed, double restitution, double dt) {
  Particles p;
  p.add(0, 0, 1.01 * kR, kR, 1, 0, 0);
  p.vz[0] = -speed;
  SimulationOptions o;
  o.material.density = kRho;
  o.packing_fraction = 1;
  o.contact.contact_modulus = kE;
  o.contact.poisson_ratio = kNu;
  o.contact.restitution = restitution;
  o.heat.enabled = false;
  o.time_step = dt;
  ParameterError error;
  auto sim = Simulation::create(std::move(p), o, &error);
  EXPECT_NE(sim, nullptr) << error.message();
  const auto e = sim->add_body(RigidBody::kinematic(make_rectangle(5 * kR, 5 * kR), Eigen::Vector3d::Zero(),
                                                    Eigen::Matrix3d::Identity(), KinematicMotion{}));
  EXPECT_FALSE(e.has_value()) << e->message();
  return sim;
}

TEST(SimulationMesh, SphereOnRigidPlaneHasHertzWallContactTime) {
  const double v = 1.0, dt = 1e-9;
  auto sim = sphere_above_plane(v, 1.0, dt);
  const Particles& q = sim->particles();
  while (q.z[0] >= kR) sim->step();
  const double start = sim->time();
  while (q.z[0] < kR) sim->step();
  const double contact_time = sim->time() - start;
  const double m = kRho * 4.0 / 3.0 * std::numbers::pi * kR * kR * kR;
  const double e_star = kE / (1 - kNu * kNu);
  const double expected = 2.8683 * std::pow(m * m / (kR * e_star * e_star * v), 0.2);
  EXPECT_NEAR(contact_time / expected, 1.0, 0.01) << contact_time;
  EXPECT_NEAR(q.vz[0] / v, 1.0, 0.01);
  EXPECT_LT(std::abs(sim->energy().balance_error()), 1e-4);
}

TEST(SimulationMesh, DampedBounceOnPlaneHasConfiguredRestitution) {
  auto sim = sphere_above_plane(0.5, 0.6, 1e-9);
  const Particles& q = sim->particles();
  while (q.z[0] >= kR) sim->step();
  while (q.z[0] < kR) sim->step();
  EXPECT_NEAR(q.vz[0] / 0.5 / 0.6, 1.0, 0.02);
  const EnergyBook e = sim->energy();
  EXPECT_GT(e.viscous, 0);
  EXPECT_LT(std::abs(e.balance_error()), 1e-3);
}

TEST(SimulationMesh, MovingPlaneDoesWorkOnTheSphere) {
  // A plane moving up at 1 m/s meets a sphere at rest: elastic, the sphere leaves at 2 m/s
  // (body infinitely heavy) and the book shows the body's work 1/2 m (2 v)^2.
  Particles p;
  p.add(0, 0, 1.01 * kR, kR, 1, 0, 0);
  SimulationOptions o;
  o.material.density = kRho;
  o.packing_fraction = 1;
  o.contact.contact_modulus = kE;
  o.heat.enabled = false;
  o.time_step = 1e-9;
  ParameterError error;
  auto sim = Simulation::create(std::move(p), o, &error);
  ASSERT_NE(sim, nullptr);
  KinematicMotion up;
  up.velocity = Eigen::Vector3d(0, 0, 1.0);
  ASSERT_FALSE(sim->add_body(RigidBody::kinematic(make_rectangle(5 * kR, 5 * kR), Eigen::Vector3d::Zero(),
                                                  Eigen::Matrix3d::Identity(), up)));
  RunControl c;
  c.end_time = 4e-5;
  const RunReport r = sim->run(c);
  const double m = sim->particles().mass[0];
  EXPECT_NEAR(sim->particles().vz[0], 2.0, 0.02);
  EXPECT_NEAR(r.energy.external_work / (0.5 * m * 4.0), 1.0, 0.02);
  EXPECT_LT(std::abs(r.energy_balance_error), 1e-3) << r.summary();
}

}  // namespace
}  // namespace demcal::solver
