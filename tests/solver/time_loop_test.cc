// The time loop's threading: run() advances many steps in one parallel region, and the
// threads meet at barriers and ready flags instead of a region per step (simulation_verlet.cc,
// verlet_steps). Whatever the batching, the result must be the one of stepping one at a time,
// bit for bit; and forces that one thread scatters into another thread's rows must arrive.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>
#include <tuple>

#include <Eigen/Geometry>

#include "impact_fixture.h"
#include "solver/mesh.h"
#include "solver/packing_fcc.h"
#include "solver/rigid_body.h"
#include "solver/simulation.h"

#ifdef DEMCAL_HAVE_OPENMP
#include <omp.h>
#endif

namespace demcal::solver {
namespace {

// A block hit by a cluster (rods yield and break, contacts with friction, heat), one face
// driven at a prescribed velocity and, optionally, a rigid plate rising under it.
std::unique_ptr<Simulation> busy_block(int threads, bool plate) {
  const double r = 0.4e-3, a = fcc_lattice_constant(r);
  SimulationOptions o = testing::impact_options();
  o.heat.max_interval = 7;  // several heat steps in the run
  o.threads = threads;
  auto sim = testing::impact_block(o);
  sim->prescribe_velocity(sim->select([](double x, double, double z) { return x < 1e-4 && z < 4e-3; }), {0, 0, -2.0});
  if (plate) {
    const auto added = sim->add_body(RigidBody::kinematic(make_rectangle(4 * a, 4 * a), Eigen::Vector3d(1.5 * a, 1.5 * a, -1.3 * r),
                                                          Eigen::Matrix3d::Identity(),
                                                          KinematicMotion{Eigen::Vector3d(0, 0, 20.0), Eigen::Vector3d::Zero()}));
    EXPECT_TRUE(added.ok()) << added.error().message();
  }
  return sim;
}

void expect_same_state(const Simulation& a, const Simulation& b) {
  EXPECT_EQ(a.steps(), b.steps());
  EXPECT_EQ(a.time(), b.time());
  EXPECT_EQ(a.particles().x, b.particles().x);
  EXPECT_EQ(a.particles().z, b.particles().z);
  EXPECT_EQ(a.particles().vx, b.particles().vx);
  EXPECT_EQ(a.particles().vz, b.particles().vz);
  EXPECT_EQ(a.particles().wy, b.particles().wy);
  EXPECT_EQ(a.particles().fz, b.particles().fz);
  EXPECT_EQ(a.particles().temperature, b.particles().temperature);
  EXPECT_EQ(a.rods().plastic_strain, b.rods().plastic_strain);
  EXPECT_EQ(a.rods().broken, b.rods().broken);
  EXPECT_EQ(a.neighbors().builds(), b.neighbors().builds());
  const EnergyBook ea = a.energy(), eb = b.energy();
  EXPECT_EQ(ea.kinetic, eb.kinetic);
  EXPECT_EQ(ea.rod_elastic, eb.rod_elastic);
  EXPECT_EQ(ea.contact_elastic, eb.contact_elastic);
  EXPECT_EQ(ea.plastic, eb.plastic);
  EXPECT_EQ(ea.viscous, eb.viscous);
  EXPECT_EQ(ea.friction, eb.friction);
  EXPECT_EQ(ea.external_work, eb.external_work);
  EXPECT_EQ(ea.heat, eb.heat);
}

class TimeLoopBatching : public ::testing::TestWithParam<std::tuple<int, bool>> {};

TEST_P(TimeLoopBatching, ManyStepsInOneCallAreBitIdenticalToOneStepAtATime) {
  const auto [threads, plate] = GetParam();
  constexpr int kSteps = 700;
  auto batched = busy_block(threads, plate), single = busy_block(threads, plate), checked = busy_block(threads, plate);
  batched->advance(kSteps);
  for (int s = 0; s < kSteps; ++s) single->step();
  RunControl c;
  c.max_steps = kSteps;
  c.check_interval = 97;  // batches that do not divide the run, and a last short one
  const RunReport rep = checked->run(c);
  ASSERT_TRUE(rep.ok()) << rep.message;
  // The run reaches every path of the loop: breakage, contacts with friction, changes of the
  // neighbour list (builds, or broken pairs and movers listed without one), heat steps, the
  // prescribed face's work and, with the plate, the mesh pass.
  EXPECT_GT(single->broken_rods(), 0u);
  EXPECT_GT(single->energy().friction, 0.0);
  EXPECT_GT(single->neighbors().revision(), 2u);
  EXPECT_NE(single->energy().external_work, 0.0);
  EXPECT_GT(single->energy().heat, 0.0);
  if (plate) {
    EXPECT_NE(single->bodies()[0].load_work(), 0.0);
  }
  expect_same_state(*batched, *single);
  expect_same_state(*checked, *single);
}

TEST_P(TimeLoopBatching, AnObserverSeesEachStepsBodiesStepCountAndTimeAsSteppingOneAtATimeLeavesThem) {
  // The observer runs inside the region, on the thread of the step's mesh pass, while other
  // threads move on: what it reads of the plate must be that step's, and the particles must
  // end as without it.
  const auto [threads, plate] = GetParam();
  constexpr int kSteps = 700;  // the plate reaches the block after about 500
  auto observed = busy_block(threads, plate), single = busy_block(threads, plate);
  std::vector<std::uint64_t> steps;
  std::vector<double> times, loads;
  const Simulation& o = *observed;
  const bool with_plate = plate;  // a structured binding cannot be captured in C++20 (clang)
  const std::uint64_t ran = observed->advance(kSteps, [&](std::uint64_t step, double time) {
    steps.push_back(step), times.push_back(time);
    if (with_plate) loads.push_back(o.bodies()[0].force.z());
    return false;
  });
  EXPECT_EQ(ran, static_cast<std::uint64_t>(kSteps));
  ASSERT_EQ(steps.size(), static_cast<std::size_t>(kSteps));
  double touched = 0;
  for (int s = 0; s < kSteps; ++s) {
    single->step();
    EXPECT_EQ(steps[static_cast<std::size_t>(s)], single->steps());
    EXPECT_EQ(times[static_cast<std::size_t>(s)], single->time());
    if (plate) {
      EXPECT_EQ(loads[static_cast<std::size_t>(s)], single->bodies()[0].force.z()) << "step " << s;
      touched = std::max(touched, std::abs(single->bodies()[0].force.z()));
    }
  }
  if (plate) {
    EXPECT_GT(touched, 0.0);  // the plate is loaded in this run, so the loads compared are not all zero
  }
  expect_same_state(*observed, *single);
}

TEST_P(TimeLoopBatching, AnObserverThatAsksForTheStateEndsTheCallAfterThatStep) {
  const auto [threads, plate] = GetParam();
  constexpr std::uint64_t kStop = 137, kSteps = 300;
  auto observed = busy_block(threads, plate), single = busy_block(threads, plate);
  const std::uint64_t ran = observed->advance(kSteps, [&](std::uint64_t step, double) { return step == kStop; });
  EXPECT_EQ(ran, kStop);
  for (std::uint64_t s = 0; s < kStop; ++s) single->step();
  expect_same_state(*observed, *single);  // whole-step velocities: the kick left to the next drift was done
  // And it goes on from there as if never stopped.
  EXPECT_EQ(observed->advance(kSteps - kStop, [](std::uint64_t, double) { return false; }), kSteps - kStop);
  for (std::uint64_t s = kStop; s < kSteps; ++s) single->step();
  expect_same_state(*observed, *single);
}

TEST_P(TimeLoopBatching, ARecorderSeesEachStepsLoadsAndAStopTestTheStepsPositionsAndEndsTheCallAfterIt) {
  // The observer in two parts: the stop test on thread 0 before the step's forces (the
  // plate moved, its loads not yet computed), the record after the mesh pass, waited for by
  // nobody. Each must read that step's bodies, and a stop must leave the state step() does.
  const auto [threads, plate] = GetParam();
  constexpr std::uint64_t kStop = 611, kSteps = 700;  // the plate reaches the block after about 500
  auto observed = busy_block(threads, plate), single = busy_block(threads, plate);
  std::vector<std::uint64_t> recorded, tested;
  std::vector<double> loads, heights;
  const Simulation& o = *observed;
  const bool with_plate = plate;
  const std::uint64_t ran = observed->advance(
      kSteps,
      [&](std::uint64_t step, double) {
        recorded.push_back(step);
        if (with_plate) loads.push_back(o.bodies()[0].force.z());
      },
      [&](std::uint64_t step, double) {
        tested.push_back(step);
        if (with_plate) heights.push_back(o.bodies()[0].position().z());
        return step == kStop;
      });
  EXPECT_EQ(ran, kStop);
  ASSERT_EQ(recorded.size(), kStop);
  ASSERT_EQ(tested.size(), kStop);
  double touched = 0;
  for (std::uint64_t s = 0; s < kStop; ++s) {
    single->step();
    EXPECT_EQ(recorded[s], single->steps());
    EXPECT_EQ(tested[s], single->steps());
    if (plate) {
      EXPECT_EQ(loads[s], single->bodies()[0].force.z()) << "step " << s;
      EXPECT_EQ(heights[s], single->bodies()[0].position().z()) << "step " << s;
      touched = std::max(touched, std::abs(single->bodies()[0].force.z()));
    }
  }
  if (plate) {
    EXPECT_GT(touched, 0.0);  // the plate is loaded before the stop, so the loads compared are not all zero
  }
  expect_same_state(*observed, *single);
}

INSTANTIATE_TEST_SUITE_P(ThreadsAndPlate, TimeLoopBatching,
                         ::testing::Combine(::testing::Values(1, 2, 3), ::testing::Bool()));

#ifdef DEMCAL_HAVE_OPENMP
TEST(TimeLoopThreads, ASmallerTeamThanAskedForRunsOnTheThreadsThereAre) {
  // Nested in another parallel region, a region gets one thread (max-active-levels 1): a
  // run asked for two must then run as a one-thread run, not wait for a thread that never
  // comes, and not leave half the rows unmoved.
  const int levels = omp_get_max_active_levels();
  omp_set_max_active_levels(1);
  auto reference = busy_block(1, true);
  RunControl c;
  c.max_steps = 300;
  ASSERT_TRUE(reference->run(c).ok());
  std::unique_ptr<Simulation> nested;
  RunReport rep;
#pragma omp parallel num_threads(2)
  {
#pragma omp master
    {
      nested = busy_block(2, true);
      rep = nested->run(c);
    }
  }
  omp_set_max_active_levels(levels);
  ASSERT_TRUE(rep.ok()) << rep.message;
  EXPECT_EQ(rep.threads, 1);
  expect_same_state(*nested, *reference);
}
#endif

// Two blocks side by side in index order, the second thrown at the first: every contact
// between them joins a lower row to a higher one, so with several threads the contact forces
// cross from one thread's rows into another's halo and back.
std::unique_ptr<Simulation> two_blocks(int threads, std::size_t* first_block) {
  const double r = 0.4e-3, a = fcc_lattice_constant(r);
  Particles p;
  *first_block = add_fcc_block(p, {.radius = r, .size_x = 3 * a, .size_y = 3 * a, .size_z = 5 * a});
  add_fcc_block(p, {.radius = r, .size_x = 3 * a, .size_y = 3 * a, .size_z = 5 * a, .origin_x = 3 * a + 2.1 * r});
  SimulationOptions o;
  o.contact.friction = 0.2;
  o.threads = threads;
  auto created = Simulation::create(std::move(p), o);
  EXPECT_TRUE(created.ok()) << created.error().message();
  auto sim = created ? std::move(created).value() : nullptr;
  ParticleGroup second;
  for (std::uint32_t i = static_cast<std::uint32_t>(*first_block); i < sim->particles().size(); ++i) second.push_back(i);
  sim->set_velocity(second, {-20.0, 0, 0});
  RunControl c;
  c.max_steps = 1500;
  const RunReport rep = sim->run(c);
  EXPECT_TRUE(rep.ok()) << rep.message;
  return sim;
}

double momentum_x(const Particles& p, std::size_t from, std::size_t to) {
  double m = 0;
  for (std::size_t i = from; i < to; ++i) m += p.mass[i] * p.vx[i];
  return m;
}

TEST(TimeLoopHalo, ContactForcesBetweenTwoThreadsRowsReachBothSides) {
  std::size_t n1 = 0;
  auto one = two_blocks(1, &n1);
  const Particles& q = one->particles();
  double thrown_mass = 0;
  for (std::size_t i = n1; i < q.size(); ++i) thrown_mass += q.mass[i];
  const double start = -20.0 * thrown_mass;  // all of it in the second block at t = 0
  // The collision happened: the first block was pushed back, the second slowed down.
  ASSERT_LT(momentum_x(q, 0, n1), 0.1 * start);
  ASSERT_GT(momentum_x(q, n1, q.size()), 0.9 * start);
  for (int threads : {2, 3}) {
    std::size_t n = 0;
    auto many = two_blocks(threads, &n);
    const Particles& p = many->particles();
    // Newton's third law across the threads: no force lost in a halo.
    EXPECT_NEAR(momentum_x(p, 0, p.size()) / start, 1.0, 1e-12) << threads << " threads";
    double worst = 0;
    for (std::size_t i = 0; i < p.size(); ++i) worst = std::max(worst, std::abs(p.x[i] - q.x[i]));
    EXPECT_LT(worst / 6e-3, 1e-9) << threads << " threads";
  }
  EXPECT_NEAR(momentum_x(q, 0, q.size()) / start, 1.0, 1e-12);
}


// A bonded bar pulled along its length until its rods yield: the plastic heat of the rods
// that join two threads' rows is booked on the higher thread's particles through the lower
// thread's halo, which waits there until a heat step (simulation_threads.cc,
// flush_heat_halos). No listed pairs, so the threads run on flags alone.
std::unique_ptr<Simulation> pulled_bar(int threads) {
  const double r = 0.4e-3, a = fcc_lattice_constant(r);
  Particles p;
  add_fcc_block(p, {.radius = r, .size_x = 2 * a, .size_y = 2 * a, .size_z = 8 * a});
  SimulationOptions o;
  o.rods.max_strain = 0.5;  // yield, harden, never break
  o.heat.max_interval = 50;
  o.threads = threads;
  auto created = Simulation::create(std::move(p), o);
  EXPECT_TRUE(created.ok()) << created.error().message();
  auto sim = created ? std::move(created).value() : nullptr;
  sim->fix(sim->select([&](double, double, double z) { return z < 0.1 * a; }));
  sim->prescribe_velocity(sim->select([&](double, double, double z) { return z > 7.4 * a; }), {0, 0, 4.0});
  RunControl c;
  c.max_steps = 2000;
  c.check_interval = 333;
  const RunReport rep = sim->run(c);
  EXPECT_TRUE(rep.ok()) << rep.message;
  return sim;
}

TEST(TimeLoopHeat, PlasticHeatOfRodsAcrossTwoThreadsRowsIsBookedOnBothEnds) {
  auto one = pulled_bar(1);
  const EnergyBook e1 = one->energy();
  ASSERT_GT(e1.plastic, 0.0);
  ASSERT_GT(e1.heat_generated, 0.0);
  EXPECT_EQ(one->neighbors().second.size(), 0u);  // no contacts: the flags-only loop
  const std::vector<double>& t1 = one->particles().temperature;
  const double rise = *std::max_element(t1.begin(), t1.end()) - *std::min_element(t1.begin(), t1.end());
  ASSERT_GT(rise, 0.0);
  for (int threads : {1, 2, 3}) {
    auto many = pulled_bar(threads);
    const EnergyBook e = many->energy();
    // Every joule of plastic heat is in some particle (or still pending): none left in a halo.
    EXPECT_NEAR(e.heat / e.heat_generated, 1.0, 1e-12) << threads << " threads";
    EXPECT_NEAR(e.plastic / e1.plastic, 1.0, 1e-9) << threads << " threads";
    const std::vector<double>& t = many->particles().temperature;
    double worst = 0;
    for (std::size_t i = 0; i < t.size(); ++i) worst = std::max(worst, std::abs(t[i] - t1[i]));
    EXPECT_LT(worst / rise, 1e-9) << threads << " threads";
  }
}

// A bonded block pressed from above by a plate: only the top rows, the last thread's, touch
// it, and no listed pair joins two threads' rows (the cutting slice's case: the tool in the
// last thread's rows). The mesh pass then runs on the last thread while thread 0, whose rows
// it does not touch, goes on to its kick without waiting for it (verlet_steps). The rods are
// gathered per particle in rod order and the pass reads the threads' candidate lists in row
// order, so on any number of threads the particles must move as on one, bit for bit.
std::unique_ptr<Simulation> pressed_block(int threads, std::uint64_t steps) {
  const double r = 0.4e-3, a = fcc_lattice_constant(r);
  Particles p;
  add_fcc_block(p, {.radius = r, .size_x = 3 * a, .size_y = 3 * a, .size_z = 6 * a});
  double top = 0;
  for (std::size_t i = 0; i < p.size(); ++i) top = std::max(top, p.z[i] + p.radius[i]);
  SimulationOptions o;
  o.rods.rod_damping = 0.05;
  o.heat.enabled = false;
  o.threads = threads;
  auto created = Simulation::create(std::move(p), o);
  EXPECT_TRUE(created.ok()) << created.error().message();
  auto sim = created ? std::move(created).value() : nullptr;
  if (sim == nullptr) return sim;
  sim->fix(sim->select([&](double, double, double z) { return z < 0.1 * a; }));
  constexpr double kSpeed = 4.0;  // [m/s], downwards
  const double gap = 100 * kSpeed * sim->time_step();  // it touches after about 100 steps
  // Upside down (normal along -z), so that the spheres below are pushed down.
  const Eigen::Matrix3d down = Eigen::AngleAxisd(std::acos(-1.0), Eigen::Vector3d::UnitX()).toRotationMatrix();
  const auto added = sim->add_body(RigidBody::kinematic(make_rectangle(4 * a, 4 * a),
                                                        Eigen::Vector3d(1.5 * a, 1.5 * a, top + gap), down,
                                                        KinematicMotion{Eigen::Vector3d(0, 0, -kSpeed), Eigen::Vector3d::Zero()}));
  EXPECT_TRUE(added.ok()) << added.error().message();
  // In regions of 97 steps (advance, not run: the book is zero until the plate touches, so
  // run()'s relative balance check would read round-off as divergence).
  for (std::uint64_t done = 0; done < steps; done += 97) sim->advance(std::min<std::uint64_t>(97, steps - done));
  return sim;
}

TEST(TimeLoopMesh, APlateOnTheLastThreadsRowsMovesTheParticlesAsOnOneThread) {
  constexpr std::uint64_t kSteps = 600;
  auto one = pressed_block(1, kSteps);
  ASSERT_NE(one, nullptr);
  const Particles& q = one->particles();
  ASSERT_GT(one->bodies()[0].force.z(), 0.0) << "the block pushes back on the plate at the end";
  EXPECT_EQ(one->neighbors().second.size(), 0u) << "no listed pairs: every neighbour is bonded";
  double top = 0;
  for (std::size_t i = 0; i < q.size(); ++i) top = std::max(top, q.z[i]);
  for (int threads : {2, 3}) {
    auto many = pressed_block(threads, kSteps);
    ASSERT_NE(many, nullptr);
    const std::vector<std::uint32_t>& rows = many->thread_rows();
    ASSERT_EQ(rows.size(), static_cast<std::size_t>(threads) + 1);
    // The case this test is about: every sphere of the top layer is in the last thread's rows.
    for (std::uint32_t i = 0; i < rows[static_cast<std::size_t>(threads) - 1]; ++i) {
      ASSERT_LT(q.z[i], top - 0.5 * q.radius[i]) << "sphere " << i << " of thread 0's rows is in the top layer";
    }
    const Particles& p = many->particles();
    EXPECT_EQ(p.x, q.x) << threads << " threads";
    EXPECT_EQ(p.z, q.z) << threads << " threads";
    EXPECT_EQ(p.vx, q.vx) << threads << " threads";
    EXPECT_EQ(p.vz, q.vz) << threads << " threads";
    EXPECT_EQ(p.wy, q.wy) << threads << " threads";
    EXPECT_EQ(many->bodies()[0].force.z(), one->bodies()[0].force.z()) << threads << " threads";
    EXPECT_EQ(many->bodies()[0].load_work(), one->bodies()[0].load_work()) << threads << " threads";
  }
}

}  // namespace
}  // namespace demcal::solver
