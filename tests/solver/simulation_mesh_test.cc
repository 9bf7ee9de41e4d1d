// A sphere bouncing on a rigid plane mesh, run through the Simulation's time loop: the Hertz
// wall impact (verification.md: R* = R, m* = m, E* = E / (1 - nu^2)) and the energy book
// with a moving body.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <iostream>
#include <numbers>

#include "solver/mesh.h"
#include "solver/rigid_body.h"
#include "solver/simulation.h"

namespace demcal::solver {
namespace {

constexpr double kR = 1e-3, kE = 210e9, kNu = 0.3, kRho = 7850;

// Steel spheres against a rigid body, without heat.
SimulationOptions steel_spheres(double restitution, double dt) {
  SimulationOptions o;
  o.material.density = kRho;
  o.packing_fraction = 1;
  o.contact.contact_modulus = kE;
  o.contact.poisson_ratio = kNu;
  o.contact.restitution = restitution;
  o.heat.enabled = false;
  o.time_step = dt;
  return o;
}

std::unique_ptr<Simulation> sphere_above_plane(double speed, double restitution, double dt,
                                               const std::function<void(SimulationOptions&)>& adjust = {},
                                               double tangential_speed = 0) {
  Particles p;
  p.add(0, 0, 1.01 * kR, kR, 1, 0, 0);
  p.vz[0] = -speed;
  p.vx[0] = tangential_speed;
  SimulationOptions o = steel_spheres(restitution, dt);
  if (adjust) adjust(o);
  auto created = Simulation::create(std::move(p), o);
  EXPECT_TRUE(created.ok()) << created.error().message();
  auto sim = created ? std::move(created).value() : nullptr;
  const auto added = sim->add_body(RigidBody::kinematic(make_rectangle(5 * kR, 5 * kR), Eigen::Vector3d::Zero(),
                                                        Eigen::Matrix3d::Identity(), KinematicMotion{}));
  EXPECT_TRUE(added.ok()) << added.error().message();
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

// Eq. (7) between two bonded spheres is the same whether or not a third sphere rubs on a
// plane elsewhere: the friction heat the mesh makes is its own, and the conduction rates of
// the last heat step are not booked a second time with it (they were, once per heat step,
// while the mesh pass moved every particle's heat_rate into the pending heat: an extra
// conduction step of dt, 1 / heat_interval more conduction).
TEST(SimulationMesh, FrictionOnAMeshElsewhereDoesNotChangeTheConductionBetweenTwoSpheres) {
  const auto pair_cooling = [](double friction) {
    Particles p;
    p.add(20 * kR, 0, 5 * kR, kR, 1, 0, 0);
    p.add(22 * kR, 0, 5 * kR, kR, 1, 0, 0);
    p.add(0, 0, 0.99 * kR, kR, 1, 0, 0);  // pressed into the plane
    SimulationOptions o;
    o.material.density = kRho;
    o.packing_fraction = 1;
    o.contact.contact_modulus = kE;
    o.contact.poisson_ratio = kNu;
    o.contact.friction = friction;
    o.heat.initial_temperature = 300;
    o.heat.max_interval = 10;
    o.time_step = 1e-8;  // the same steps whatever friction adds to the stability bound
    auto created = Simulation::create(std::move(p), o);
    EXPECT_TRUE(created.ok()) << created.error().message();
    auto sim = std::move(created).value();
    EXPECT_TRUE(sim->add_body(RigidBody::kinematic(make_rectangle(100 * kR, 100 * kR), Eigen::Vector3d::Zero(),
                                                   Eigen::Matrix3d::Identity(), KinematicMotion{}))
                    .ok());
    EXPECT_EQ(sim->heat_interval(), 10);
    sim->mutable_particles().temperature[0] = 400;
    sim->prescribe_velocity(ParticleGroup{2}, {1.0, 0, 0});  // sliding along the plane throughout
    sim->advance(2000);
    const EnergyBook book = sim->energy();
    return std::pair{400 - sim->particles().temperature[0], book.heat_generated};
  };
  const auto [still, no_heat] = pair_cooling(0.0);
  const auto [rubbed, friction_heat] = pair_cooling(0.5);
  ASSERT_GT(still, 0.0);
  EXPECT_EQ(no_heat, 0.0) << "without friction nothing in the run makes heat";
  EXPECT_GT(friction_heat, 0.0) << "the third sphere must make friction heat for the test to mean anything";
  EXPECT_NEAR(rubbed / still, 1.0, 1e-9) << "pair cooled by " << rubbed << " K with friction elsewhere, " << still
                                         << " K without";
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
  auto created = Simulation::create(std::move(p), o);
  ASSERT_TRUE(created.ok()) << created.error().message();
  auto sim = std::move(created).value();
  KinematicMotion up;
  up.velocity = Eigen::Vector3d(0, 0, 1.0);
  ASSERT_TRUE(sim->add_body(RigidBody::kinematic(make_rectangle(5 * kR, 5 * kR), Eigen::Vector3d::Zero(),
                                                 Eigen::Matrix3d::Identity(), up))
                  .ok());
  RunControl c;
  c.end_time = 4e-5;
  const RunReport r = sim->run(c);
  const double m = sim->particles().mass[0];
  EXPECT_NEAR(sim->particles().vz[0], 2.0, 0.02);
  EXPECT_NEAR(r.energy.external_work / (0.5 * m * 4.0), 1.0, 0.02);
  EXPECT_LT(std::abs(r.energy_balance_error), 1e-3) << r.summary();
}

// An elastic oblique impact on the plane, friction mu, normal speed v_n, tangential v_t, with
// v_t = 2 mu (1 + e) v_n. Rigid-body impact theory with Coulomb friction (e.g. Brach, or
// Walton's sliding criterion): a sphere that cannot spin slides for the whole contact when
// v_t > mu (1 + e) v_n and leaves with v_t - mu (1 + e) v_n; one that spins would stop
// sliding once its contact point's speed v_t - omega R reaches zero, which takes only
// 2/7 v_t of centre speed (I = 2/5 m R^2), so it leaves rolling at about 5/7 v_t.
struct ObliqueImpact {
  double tangential_speed_ratio;  // leaving v_t / arriving v_t
  double spin;                    // leaving omega_y [rad/s]
  double balance_error;
};

ObliqueImpact oblique_impact(bool rotation) {
  const double v_n = 1.0, mu = 0.5, v_t = 2 * mu * 2 * v_n;
  auto sim = sphere_above_plane(v_n, 1.0, 1e-9, [&](SimulationOptions& o) {
    o.contact.friction = mu;
    o.sphere_rotation = rotation;
  }, v_t);
  const Particles& q = sim->particles();
  while (q.z[0] >= kR) sim->step();
  while (q.z[0] < kR) sim->step();
  return {q.vx[0] / v_t, q.wy[0], sim->energy().balance_error()};
}

TEST(SimulationMesh, ASphereThatCannotSpinSlidesThroughAnObliqueImpactAndLosesMuTimesTheNormalImpulse) {
  const ObliqueImpact none = oblique_impact(false);
  std::cout << "[ figure ] leaving v_t / arriving v_t without rotation = " << none.tangential_speed_ratio
            << " (sliding throughout: 0.5)\n";
  EXPECT_NEAR(none.tangential_speed_ratio, 0.5, 0.01);
  EXPECT_EQ(none.spin, 0.0);
  EXPECT_LT(std::abs(none.balance_error), 1e-4) << "the slip's work is booked as friction";
}

TEST(SimulationMesh, AFreelySpinningSphereStopsSlidingInAnObliqueImpactAndKeepsMoreOfItsSpeed) {
  const ObliqueImpact free = oblique_impact(true);
  std::cout << "[ figure ] leaving v_t / arriving v_t with rotation = " << free.tangential_speed_ratio
            << " (rigid-body theory: 5/7 = 0.714; balance error " << free.balance_error << ")\n";
  // The friction spins the sphere up until its contact point sticks, well before the
  // non-spinning sphere's 0.5. The exit is not the rigid 5/7: the tangential spring's
  // compliance lets the stuck contact point spring back (Maw, Barber and Fawcett 1976), so
  // the sphere leaves over-spun and somewhat slower (measured 0.61).
  EXPECT_GT(free.tangential_speed_ratio, 0.55);
  EXPECT_LT(free.tangential_speed_ratio, 5.0 / 7.0 + 0.01);
  EXPECT_GT(free.spin, 0.0) << "the friction spun it up about +y (it moves along +x)";
  // Not asserted here: the book of this case closes to 5e-3 only. The stuck tangential spring
  // keeps its stretch while its Mindlin stiffness falls with the overlap, and that energy
  // leaves the book unbooked (docs/validation.md, known defects).
}

// Within one call of advance(), each thread keeps the particles it found near a body for the
// next steps, found in the body's reach grown by half a radius, and looks again once the
// particles may have moved that far (find_mesh_candidates). Three spheres falling fast onto a
// plane from heights inside and outside that margin: the one call must give the bits of a
// call per step, which looks every step. Fails if the lists outlive the particles' moves or
// leave out a sphere they should hold.
TEST(SimulationMesh, SpheresFallingIntoAPlanesReachMeetItInOneCallAsInACallPerStep) {
  const auto falling = [] {
    Particles p;
    const double heights[] = {1.05 * kR, 2.2 * kR, 4.0 * kR};
    for (int k = 0; k < 3; ++k) {
      p.add(-3 * kR + 3 * kR * k, 0, heights[k], kR, 1, 0, 0);
      p.vz[static_cast<std::size_t>(k)] = -50.0;  // 0.5 um a step: a margin lasts 1,000 steps
    }
    auto created = Simulation::create(std::move(p), steel_spheres(1.0, 1e-8));
    EXPECT_TRUE(created.ok()) << created.error().message();
    auto sim = created ? std::move(created).value() : nullptr;
    const auto added = sim->add_body(RigidBody::kinematic(make_rectangle(12 * kR, 4 * kR), Eigen::Vector3d::Zero(),
                                                          Eigen::Matrix3d::Identity(), KinematicMotion{}));
    EXPECT_TRUE(added.ok()) << added.error().message();
    return sim;
  };
  constexpr std::uint64_t kSteps = 7000;  // the highest sphere lands after about 6,000
  auto per_step = falling(), one_call = falling();
  ASSERT_NE(per_step, nullptr);
  ASSERT_NE(one_call, nullptr);
  for (std::uint64_t k = 0; k < kSteps; ++k) per_step->step();
  one_call->advance(kSteps);
  const Particles &p = per_step->particles(), &q = one_call->particles();
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_GT(p.vz[i], 0.99 * 50.0) << "sphere " << i << " bounced back up (restitution 1)";
    EXPECT_GT(p.z[i], kR) << "sphere " << i << " is above the plane";
  }
  EXPECT_EQ(q.z, p.z);
  EXPECT_EQ(q.vz, p.vz);
  EXPECT_EQ(q.vx, p.vx);
  EXPECT_EQ(one_call->bodies()[0].load_work(), per_step->bodies()[0].load_work());
}

}  // namespace
}  // namespace demcal::solver
