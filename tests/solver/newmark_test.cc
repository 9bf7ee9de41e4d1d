// Issue 3, verification 7: the implicit Newmark integrator against velocity Verlet on a
// smooth elastic problem, and its stability far above Verlet's limit.
//
// The problem: an fcc column, bottom layer fixed, set vibrating in its first longitudinal
// mode (initial velocity v_z = V sin(pi z / 2L), the fixed-free bar's quarter-wave shape).
// That motion is smooth in time (its period 4 L / c is about 350 of Verlet's stable steps),
// so both
// integrators must give the same top displacement history; Newmark's phase error per
// period is (omega h)^2 / 12 (average acceleration, no numerical damping).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

#include "solver/packing_fcc.h"
#include "solver/simulation.h"

namespace demcal::solver {
namespace {

constexpr double kR = 0.4e-3;

SimulationOptions elastic_options(Integrator integrator) {
  SimulationOptions o;
  o.integrator = integrator;
  o.rods.yield_strain = 0.5;  // stays elastic
  o.rods.max_strain = 0.9;
  o.heat.enabled = false;
  return o;
}

struct Column {
  std::unique_ptr<Simulation> sim;
  ParticleGroup top;
  double length = 0;
};

Column vibrating_column(const SimulationOptions& o, double speed) {
  const double a = fcc_lattice_constant(kR);
  Particles p;
  add_fcc_block(p, {.radius = kR, .size_x = 2 * a, .size_y = 2 * a, .size_z = 40 * a});
  Column c;
  auto created = Simulation::create(std::move(p), o);
  EXPECT_TRUE(created.ok()) << created.error().message();
  c.sim = created ? std::move(created).value() : nullptr;
  if (!c.sim) return c;
  double z_max = 0;
  for (double z : c.sim->particles().z) z_max = std::max(z_max, z);
  c.length = z_max;
  c.sim->fix(c.sim->select([](double, double, double z) { return z < 0.1 * kR; }));
  c.top = c.sim->select([&](double, double, double z) { return z > z_max - 0.1 * kR; });
  Particles& q = c.sim->mutable_particles();
  for (std::size_t i = 0; i < q.size(); ++i) {
    if (q.inv_mass[i] > 0) q.vz[i] = speed * std::sin(0.5 * std::numbers::pi * q.z[i] / z_max);
  }
  return c;
}

double mean_top_z(const Column& c) {
  double s = 0;
  for (std::uint32_t i : c.top) s += c.sim->particles().z[i];
  return s / static_cast<double>(c.top.size());
}

// Top displacement sampled every `interval` seconds until `end`.
std::vector<double> history(Column& c, double interval, double end) {
  std::vector<double> out;
  const double z0 = mean_top_z(c);
  for (double t = interval; t <= end * (1 + 1e-9); t += interval) {
    while (c.sim->time() < t * (1 - 1e-12)) c.sim->step();
    out.push_back(mean_top_z(c) - z0);
  }
  return out;
}

TEST(Newmark, AgreesWithVelocityVerletOnASmoothElasticVibration) {
  Column verlet = vibrating_column(elastic_options(Integrator::kVelocityVerlet), 0.5);
  ASSERT_NE(verlet.sim, nullptr);
  // Newmark at 4 times Verlet's stable limit: about 90 steps per period of the mode, a phase
  // error of 2 pi (omega h)^2 / 12 = 0.3% per period.
  SimulationOptions o = elastic_options(Integrator::kNewmark);
  o.newmark.step_factor = 4.0;
  Column newmark = vibrating_column(o, 0.5);
  ASSERT_NE(newmark.sim, nullptr);
  ASSERT_NEAR(newmark.sim->time_step() / verlet.sim->stable_time_step(), 4.0, 1e-9);
  // The fixed-free bar's first period, 4 L / c with c = sqrt(C11 / rho) = 4.67 km/s for the
  // lattice (verification.md), is 3.9e-5 s here; sample one period.
  const double h = newmark.sim->time_step();
  const double end = 4 * verlet.length / 4672.0;
  const std::vector<double> a = history(verlet, 4 * h, end), b = history(newmark, 4 * h, end);
  ASSERT_EQ(a.size(), b.size());
  double amplitude = 0, deviation = 0;
  for (std::size_t k = 0; k < a.size(); ++k) {
    amplitude = std::max(amplitude, std::abs(a[k]));
    deviation = std::max(deviation, std::abs(a[k] - b[k]));
  }
  ASSERT_GT(amplitude, 0);
  EXPECT_LT(deviation / amplitude, 0.01) << "amplitude " << amplitude << " m, largest deviation " << deviation << " m";
  EXPECT_LE(newmark.sim->max_newton_iterations(), 6);
}

TEST(Newmark, StaysStableAndConservesEnergyFarAboveVerletsLimit) {
  for (double factor : {10.0, 50.0}) {
    SimulationOptions o = elastic_options(Integrator::kNewmark);
    o.newmark.step_factor = factor;
    Column c = vibrating_column(o, 0.5);
    ASSERT_NE(c.sim, nullptr);
    const double e0 = c.sim->energy().stored();
    RunControl control;
    control.max_steps = 100;  // at factor 50: 5,000 of Verlet's stable steps, 14 periods of the mode
    control.check_interval = 25;
    const RunReport report = c.sim->run(control);
    ASSERT_TRUE(report.ok()) << report.message;
    const EnergyBook book = c.sim->energy();
    // Average acceleration keeps the energy of a linear system exactly; the lattice is
    // geometrically non-linear, so allow the O(h^2) remainder.
    EXPECT_LT(std::abs(book.balance_error()), 1e-3) << "step factor " << factor;
    EXPECT_LT(book.stored(), 1.001 * (e0 + book.external_work)) << "step factor " << factor;
    EXPECT_GT(book.kinetic + book.rod_elastic, 0.99 * e0) << "no numerical damping at factor " << factor;
  }
}

TEST(Newmark, PlasticStepsCloseTheEnergyBook) {
  // A column pulled fast at its top: rods yield; plastic + viscous + stored = work put in.
  SimulationOptions o;
  o.integrator = Integrator::kNewmark;
  o.newmark.step_factor = 5.0;
  o.rods.rod_damping = 0.05;
  o.heat.enabled = false;
  Column c = vibrating_column(o, 0.0);
  ASSERT_NE(c.sim, nullptr);
  c.sim->prescribe_velocity(c.top, {0, 0, 2.0});
  RunControl control;
  control.max_steps = 300;  // 0.7% nominal strain, 2.5 times the yield strain
  const RunReport report = c.sim->run(control);
  ASSERT_TRUE(report.ok()) << report.message;
  const EnergyBook book = c.sim->energy();
  EXPECT_GT(book.plastic, 0);
  EXPECT_GT(book.external_work, 0);
  EXPECT_LT(std::abs(book.balance_error()), 1e-3);
}

TEST(Newmark, AClampPrescribedAfterTheFirstStepMovesWithItsVelocity) {
  // A clamp that starts to pull once the run is under way (the tensile scenario ramps its
  // grip): its particles leave the implicit unknowns, so they travel exactly v h per step
  // instead of moving by their forces.
  SimulationOptions o = elastic_options(Integrator::kNewmark);
  o.newmark.step_factor = 5.0;
  Column c = vibrating_column(o, 0.0);
  ASSERT_NE(c.sim, nullptr);
  c.sim->step();  // the implicit workspace exists from here on
  const double z0 = mean_top_z(c);
  c.sim->prescribe_velocity(c.top, {0, 0, 2.0});
  for (int k = 0; k < 20; ++k) c.sim->step();
  const double travelled = mean_top_z(c) - z0;
  EXPECT_NEAR(travelled, 2.0 * 20 * c.sim->time_step(), 1e-9 * c.length);
  EXPECT_LT(std::abs(c.sim->energy().balance_error()), 1e-3);
}

TEST(Newmark, FrictionIsRefusedByName) {
  SimulationOptions o = elastic_options(Integrator::kNewmark);
  o.contact.friction = 0.3;
  const auto e = validate(o);
  ASSERT_TRUE(e.has_value());
  EXPECT_EQ(e->message(),
            "integrator, friction: integrator = newmark: friction = 0.3 must be 0 (the implicit step has no tangential "
            "springs; use velocity Verlet)");
}

TEST(Newmark, RollingFrictionIsRefusedByName) {
  SimulationOptions o = elastic_options(Integrator::kNewmark);
  o.contact.rolling_friction = 0.2;
  const auto e = validate(o);
  ASSERT_TRUE(e.has_value());
  EXPECT_EQ(e->names, (std::vector<std::string>{"integrator", "rolling_friction"}));
}

}  // namespace
}  // namespace demcal::solver
