// Verification 5: the energy book closes. An undamped elastic block vibrating for 10^5 steps
// keeps its total energy within 1e-4; with plasticity and damping, stored + dissipated energy
// equals the work put in within 1e-3; the plastic heat equals beta times the plastic work.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "solver/packing_fcc.h"
#include "solver/simulation.h"

namespace demcal::solver {
namespace {

constexpr double kR = 0.4e-3;
const double kA = fcc_lattice_constant(kR);

TEST(EnergyBalance, UndampedElasticBlockConservesEnergyOver1e5Steps) {
  Particles p;
  add_fcc_block(p, {.radius = kR, .size_x = 2 * kA, .size_y = 2 * kA, .size_z = 4 * kA});
  SimulationOptions o;
  o.rods.yield_strain = 0.05;  // elastic
  o.rods.max_strain = 0.1;
  o.heat.enabled = false;
  // Verlet's energy error oscillates with amplitude ~ (omega dt)^2 without drifting; at 0.1 of
  // the stability limit it is 4x smaller than at the default 0.2 (2.7e-4 for this block).
  o.time_step_safety = 0.1;
  auto created = Simulation::create(std::move(p), o);
  ASSERT_TRUE(created.ok()) << created.error().message();
  auto sim = std::move(created).value();
  // A smooth bending and stretching velocity field (the block's low modes).
  Particles& q = sim->mutable_particles();
  for (std::size_t i = 0; i < q.size(); ++i) {
    const double s = std::sin(std::numbers::pi * q.z[i] / (4 * kA));
    q.vx[i] = 0.2 * s, q.vz[i] = 0.1 * std::cos(std::numbers::pi * q.z[i] / (4 * kA));
  }
  double worst = 0;
  RunControl c;
  c.max_steps = 100000;
  c.check_interval = 500;
  c.stop_when = [&](const Simulation& s) {
    worst = std::max(worst, std::abs(s.energy().balance_error()));
    return false;
  };
  const RunReport r = sim->run(c);
  EXPECT_EQ(r.reason, StopReason::kMaxSteps) << r.message;
  EXPECT_EQ(r.steps_run, 100000u);
  EXPECT_GT(r.energy.rod_elastic, 0.05 * r.energy.initial);  // it really vibrates
  std::printf("undamped block: %zu particles, worst relative energy error %.3e, at the end %.3e\n", r.particles,
              worst, r.energy_balance_error);
  EXPECT_LT(worst, 1e-4);
}

TEST(EnergyBalance, PlasticDampedTensionBooksEveryJoule) {
  Particles p;
  const double lz = 6 * kA;
  add_fcc_block(p, {.radius = kR, .size_x = 2 * kA, .size_y = 2 * kA, .size_z = lz});
  SimulationOptions o;
  o.rods.rod_damping = 0.05;
  o.heat.taylor_quinney = 0.9;
  auto created = Simulation::create(std::move(p), o);
  ASSERT_TRUE(created.ok()) << created.error().message();
  auto sim = std::move(created).value();
  const ParticleGroup bottom = sim->select([](double, double, double z) { return z < 0.1 * kA; });
  const ParticleGroup top = sim->select([&](double, double, double z) { return z > lz - 0.1 * kA; });
  sim->fix(bottom);
  // Pull to 3 % (well past the lattice's yield at 3 yield_strain), then push back to 1 %.
  const double speed = 1.0;  // [m/s]
  sim->prescribe_velocity(top, {0, 0, speed});
  RunControl c;
  c.end_time = 0.03 * lz / speed;
  RunReport r = sim->run(c);
  sim->prescribe_velocity(top, {0, 0, -speed});
  c.end_time *= 5.0 / 3.0;
  r = sim->run(c);
  const EnergyBook& e = r.energy;
  std::printf("plastic tension: W_ext %.4e J, plastic %.4e, viscous %.4e, stored %.4e, error %.3e\n",
              e.external_work, e.plastic, e.viscous, e.stored(), e.balance_error());
  EXPECT_EQ(r.broken_rods, 0u);
  EXPECT_GT(e.plastic, 0.2 * e.external_work);
  EXPECT_GT(e.viscous, 0.0);
  EXPECT_LT(std::abs(e.balance_error()), 1e-3);
  // Eq. (6) with the Taylor-Quinney share: sum m c dT = beta W_plastic, to round-off.
  EXPECT_NEAR(e.heat / (0.9 * e.plastic), 1.0, 1e-10);
}

TEST(EnergyBalance, BrokenRodsKeepTheirEnergyInTheBook) {
  // Two particles pulled apart past max_strain: the rod breaks once, its elastic energy at
  // that moment is booked as lost, and the balance still closes.
  Particles p;
  p.add(0, 0, 0, kR, 1, 0, 0);
  p.add(2 * kR, 0, 0, kR, 1, 0, 0);
  SimulationOptions o;
  o.rods.yield_strain = 0.01;
  o.rods.max_strain = 0.02;
  o.heat.enabled = false;
  auto created = Simulation::create(std::move(p), o);
  ASSERT_TRUE(created.ok()) << created.error().message();
  auto sim = std::move(created).value();
  ASSERT_EQ(sim->rods().size(), 1u);
  sim->fix(ParticleGroup{0});
  sim->prescribe_velocity(ParticleGroup{1}, {0.5, 0, 0});
  RunControl c;
  c.end_time = 0.03 * 2 * kR / 0.5;
  c.check_interval = 1;
  double strain_at_break = -1;
  c.stop_when = [&](const Simulation& s) {
    if (strain_at_break < 0 && s.broken_rods() == 1) {
      strain_at_break = (s.particles().x[1] - s.particles().x[0]) / (2 * kR) - 1;
    }
    return false;
  };
  const RunReport r = sim->run(c);
  EXPECT_EQ(r.broken_rods, 1u);
  EXPECT_NEAR(strain_at_break, 0.02, 0.5e-4);  // one step moves it by v dt / L0 ~ 1e-5
  EXPECT_GT(r.energy.broken_rods, 0);
  EXPECT_GT(r.energy.plastic, 0);
  EXPECT_EQ(r.energy.rod_elastic, 0);
  EXPECT_LT(std::abs(r.energy.balance_error()), 1e-3);
}

}  // namespace
}  // namespace demcal::solver
