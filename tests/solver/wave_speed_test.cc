// Verification 2: a longitudinal wave along [001] travels at v_L = sqrt(C11 / rho_bulk)
// = a sqrt(k / (2 m)) (verification.md). Measured by the time of flight of a smooth velocity
// step between two stations on the axis of a block wide enough that the release from its free
// sides reaches the axis only after the front has passed both stations.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "solver/packing_fcc.h"
#include "solver/simulation.h"

namespace demcal::solver {
namespace {

constexpr double kR = 0.4e-3, kErod = 5.31e10;

TEST(WaveSpeed, LongitudinalWaveAlongCubeAxisMatchesSqrtC11OverRho) {
  const double a = fcc_lattice_constant(kR);
  const double width = 16 * a, length = 14 * a;
  Particles p;
  add_fcc_block(p, {.radius = kR, .size_x = width, .size_y = width, .size_z = length});
  SimulationOptions o;
  o.rods.rod_modulus = kErod;
  o.rods.yield_strain = 0.01;
  o.heat.enabled = false;
  auto created = Simulation::create(std::move(p), o);
  ASSERT_TRUE(created.ok()) << created.error().message();
  auto sim = std::move(created).value();
  const double m = sim->particles().mass[0];
  const double k = kErod * std::numbers::pi * kR * kR / (2 * kR);
  const double v_expected = a * std::sqrt(k / (2 * m));
  // Bulk density 4 m / a^3 is the material's density: the packing-fraction conversion.
  EXPECT_NEAR(4 * m / (a * a * a) / o.material.density, 1.0, 1e-12);

  const double cx = 8 * a;
  const auto station = [&](double z) {
    return sim->select([&](double x, double y, double zz) {
      return std::abs(zz - z) < 0.1 * a && std::hypot(x - cx, y - cx) < 1.6 * a;
    });
  };
  const double z1 = 3 * a, z2 = 11 * a;
  const ParticleGroup s1 = station(z1), s2 = station(z2);
  ASSERT_GE(s1.size(), 5u);
  ASSERT_EQ(s1.size(), s2.size());
  const ParticleGroup face = sim->select([&](double, double, double z) { return z < 0.1 * a; });
  const double v0 = 0.01, rise = 3 * std::sqrt(m / k);
  const auto mean_vz = [&](const ParticleGroup& g) {
    double s = 0;
    for (auto i : g) s += sim->particles().vz[i];
    return s / g.size();
  };
  double t1 = -1, t2 = -1;
  double prev1 = 0, prev2 = 0;
  while (t2 < 0 && sim->time() < 3 * length / v_expected) {
    const double t = sim->time() + sim->time_step();
    const double u = std::min(1.0, t / rise);
    sim->prescribe_velocity(face, {0, 0, v0 * u * u * (3 - 2 * u)});  // smoothstep ramp
    sim->step();
    const double now1 = mean_vz(s1), now2 = mean_vz(s2);
    const double half = 0.5 * v0;
    if (t1 < 0 && now1 >= half) t1 = sim->time() - sim->time_step() * (now1 - half) / (now1 - prev1);
    if (t2 < 0 && now2 >= half) t2 = sim->time() - sim->time_step() * (now2 - half) / (now2 - prev2);
    prev1 = now1, prev2 = now2;
  }
  ASSERT_GT(t1, 0);
  ASSERT_GT(t2, 0);
  const double measured = (z2 - z1) / (t2 - t1);
  std::printf("v_L measured %.1f m/s, expected %.1f m/s (%.2f %%)\n", measured, v_expected,
              100 * (measured / v_expected - 1));
  EXPECT_NEAR(measured / v_expected, 1.0, 0.03);
}

}  // namespace
}  // namespace demcal::solver
