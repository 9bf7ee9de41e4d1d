// Verification 6: conduction (eq. 6-7) follows the heat equation and conserves heat.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "solver/packing_fcc.h"
#include "solver/simulation.h"

namespace demcal::solver {
namespace {

constexpr double kR = 0.4e-3;

SimulationOptions heat_only() {
  SimulationOptions o;
  o.mechanics = false;
  o.heat.initial_temperature = 300;
  return o;
}

TEST(Heat, SemiInfiniteBarFollowsErfcWithTheChainsDiffusivity) {
  Particles p;
  const int n = 80;
  for (int i = 0; i < n; ++i) p.add(2 * kR * i, 0, 0, kR, 1, 0, 0);
  SimulationOptions o = heat_only();
  auto created = Simulation::create(std::move(p), o);
  ASSERT_TRUE(created.ok()) << created.error().message();
  auto sim = std::move(created).value();
  ASSERT_EQ(sim->rods().size(), static_cast<std::size_t>(n - 1));
  const double ts = 400, t0 = 300;
  sim->hold_temperature(ParticleGroup{0}, ts);
  // Chain diffusivity alpha = G L0^2 / C with G = lambda A / L0, lambda = conductivity / factor.
  const Particles& q = sim->particles();
  const double lambda = o.material.conductivity / o.conductivity_factor;
  const double l0 = 2 * kR;
  const double g = lambda * std::numbers::pi * kR * kR / l0;
  const double alpha = g * l0 * l0 / q.heat_capacity[1];
  const double t_end = 100 * l0 * l0 / alpha;  // diffusion length 10 L0, far end untouched
  RunControl c;
  c.end_time = t_end;
  sim->run(c);
  double worst = 0;
  for (int i = 1; i <= 30; ++i) {
    const double x = i * l0;
    const double exact = t0 + (ts - t0) * std::erfc(x / (2 * std::sqrt(alpha * sim->time())));
    worst = std::max(worst, std::abs(q.temperature[static_cast<std::size_t>(i)] - exact) / (ts - t0));
  }
  std::printf("bar: worst deviation from erfc %.3f %% of the step\n", 100 * worst);
  EXPECT_LT(worst, 0.03);
}

TEST(Heat, TwoParticlesEquilibrateExponentially) {
  Particles p;
  p.add(0, 0, 0, kR, 1, 0, 0);
  p.add(2 * kR, 0, 0, kR, 1, 0, 0);
  SimulationOptions o = heat_only();
  o.heat.time_step_safety = 0.01;  // forward Euler close to the exact exponential
  auto created = Simulation::create(std::move(p), o);
  ASSERT_TRUE(created.ok()) << created.error().message();
  auto sim = std::move(created).value();
  sim->mutable_particles().temperature[0] = 400;
  const Particles& q = sim->particles();
  const double g = o.material.conductivity / o.conductivity_factor * std::numbers::pi * kR * kR / (2 * kR);
  const double rate = g * 2 / q.heat_capacity[0];
  RunControl c;
  c.end_time = 1.0 / rate;
  sim->run(c);
  EXPECT_NEAR((q.temperature[0] - q.temperature[1]) / (100 * std::exp(-rate * sim->time())), 1.0, 0.01);
  EXPECT_NEAR(q.temperature[0] + q.temperature[1], 700, 1e-10);
}

TEST(Heat, IsolatedBlockConservesHeatToRoundOff) {
  Particles p;
  const double a = fcc_lattice_constant(kR);
  add_fcc_block(p, {.radius = kR, .size_x = 3 * a, .size_y = 3 * a, .size_z = 3 * a});
  auto created = Simulation::create(std::move(p), heat_only());
  ASSERT_TRUE(created.ok()) << created.error().message();
  auto sim = std::move(created).value();
  Particles& q = sim->mutable_particles();
  std::uint64_t state = 12345;
  for (double& t : q.temperature) {
    state = state * 6364136223846793005ULL + 1442695040888963407ULL;
    t = 300 + 200.0 * static_cast<double>(state >> 11) / 9007199254740992.0;
  }
  const auto total = [&] {
    double s = 0;
    for (std::size_t i = 0; i < q.size(); ++i) s += q.heat_capacity[i] * q.temperature[i];
    return s;
  };
  const double before = total();
  RunControl c;
  c.max_steps = 2000;
  sim->run(c);
  EXPECT_NEAR(total() / before, 1.0, 1e-13);
  // and it has equalised noticeably
  double lo = 1e9, hi = 0;
  for (double t : q.temperature) lo = std::min(lo, t), hi = std::max(hi, t);
  EXPECT_LT(hi - lo, 100);
}

TEST(Heat, FccBulkConductivityIsTheHandbookValue) {
  // Steady flux through a block with two held faces: kappa = q L / (A dT) must equal the
  // material's conductivity after the 2.221 conversion (a bar along [001], 3 x 3 x 10 cells).
  Particles p;
  const double a = fcc_lattice_constant(kR);
  const double lz = 10 * a;
  add_fcc_block(p, {.radius = kR, .size_x = 3 * a, .size_y = 3 * a, .size_z = lz});
  SimulationOptions o = heat_only();
  auto created = Simulation::create(std::move(p), o);
  ASSERT_TRUE(created.ok()) << created.error().message();
  auto sim = std::move(created).value();
  const ParticleGroup cold = sim->select([](double, double, double z) { return z < 0.1 * 1.2e-3; });
  const ParticleGroup hot = sim->select([&](double, double, double z) { return z > lz - 0.1e-3; });
  sim->hold_temperature(cold, 300);
  sim->hold_temperature(hot, 400);
  const double diffusivity = o.material.conductivity / (o.material.density * o.material.specific_heat);
  RunControl c;
  c.end_time = 3 * lz * lz / diffusivity;
  sim->run(c);
  // Flux across the mid-plane through the rods that cross it.
  const Particles& q = sim->particles();
  const Rods& rods = sim->rods();
  const double lambda = o.material.conductivity / o.conductivity_factor;
  double flux = 0;
  int crossing = 0;
  for (std::uint32_t i = 0; i < q.size(); ++i) {
    for (std::uint32_t r = rods.row_start[i]; r < rods.row_start[i + 1]; ++r) {
      const std::uint32_t j = rods.second[r];
      const double zm = 0.5 * lz + 0.25 * a;
      if ((q.z[i] < zm) != (q.z[j] < zm)) {
        const double sign = q.z[j] > q.z[i] ? 1.0 : -1.0;
        ++crossing;
        flux += sign * lambda * rods.area[r] * rods.inv_rest_length[r] * (q.temperature[j] - q.temperature[i]);
      }
    }
  }
  // In the bulk 4 rods per a^2 / 2 of a (001) plane cross it, so the rods that cross stand
  // for a^2 / 8 each (a free side changes the count, not the flux per rod, since the
  // steady profile is linear in z); the gradient is set by the two held faces.
  const double area = crossing * a * a / 8;
  const double kappa = flux / area / (100.0 / lz);
  std::printf("fcc bar: kappa %.2f W/(m K) for handbook %.1f\n", kappa, o.material.conductivity);
  EXPECT_NEAR(kappa / o.material.conductivity, 1.0, 0.03);
}

}  // namespace
}  // namespace demcal::solver
