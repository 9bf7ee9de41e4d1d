// Periodic boundary along y (periodic.h): an fcc block whose width tiles the period is, for the
// rods and for the virial stress, the infinite lattice across y (C11 = 2k/a, C12 = k/a,
// verification.md), including its particles on the y faces, which a free block lacks; and
// particles that cross the boundary keep their rods and meet their contacts by the minimum
// image.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "solver/packing_fcc.h"
#include "solver/simulation.h"

namespace demcal::solver {
namespace {

constexpr double kR = 0.4e-3, kErod = 5.31e10;
const double kA = fcc_lattice_constant(kR);

SimulationOptions elastic_options(double period) {
  SimulationOptions o;
  o.rods.rod_modulus = kErod;
  o.rods.yield_strain = 0.01;
  o.rods.max_strain = 0.08;
  o.heat.enabled = false;
  o.periodic_y = period;
  return o;
}

// A 4 x 3 x 4-cell block whose y sites 0 .. 2.5 a tile the period 3 a (the sites at y = 3 a
// are the images of those at 0 and are left out).
Particles periodic_block() {
  Particles p;
  add_fcc_block(p, {.radius = kR, .size_x = 4 * kA, .size_y = 2.75 * kA, .size_z = 4 * kA});
  return p;
}

TEST(PeriodicY, EveryParticleAwayFromTheFreeFacesHasTwelveRods) {
  const Particles p = periodic_block();
  const Rods rods = connect_touching_particles(p, 1e-3, {3 * kA, 0});
  const Rods open = connect_touching_particles(p, 1e-3);
  std::vector<int> count(p.size(), 0), count_open(p.size(), 0);
  for (std::uint32_t i = 0; i < p.size(); ++i) {
    for (std::uint32_t r = rods.row_start[i]; r < rods.row_start[i + 1]; ++r) {
      ++count[i], ++count[rods.second[r]];
      EXPECT_NEAR(rods.rest_length(r), 2 * kR, 1e-15);
    }
    for (std::uint32_t r = open.row_start[i]; r < open.row_start[i + 1]; ++r) ++count_open[i], ++count_open[open.second[r]];
  }
  int y_face = 0, y_face_short_open = 0;
  for (std::uint32_t i = 0; i < p.size(); ++i) {
    const bool inside_xz = p.x[i] > 0.1 * kA && p.x[i] < 3.9 * kA && p.z[i] > 0.1 * kA && p.z[i] < 3.9 * kA;
    if (!inside_xz) continue;
    EXPECT_EQ(count[i], 12) << i << " at y = " << p.y[i];
    if (p.y[i] < 0.1 * kA) {
      ++y_face;
      if (count_open[i] < 12) ++y_face_short_open;
    }
  }
  EXPECT_GT(y_face, 0);
  EXPECT_EQ(y_face_short_open, y_face);  // without the period the same particles lack rods
}

// Virial stress after the affine strain eps_xx = exx (rods joined in the unstrained lattice,
// then every x scaled), over the particles away from the free x and z faces, all y.
std::array<double, 9> affine_stress(double exx, double period) {
  auto created = Simulation::create(periodic_block(), elastic_options(period));
  EXPECT_TRUE(created.ok()) << created.error().message();
  auto sim = created ? std::move(created).value() : nullptr;
  if (sim == nullptr) return {};
  Particles& q = sim->mutable_particles();
  for (std::size_t i = 0; i < q.size(); ++i) q.x[i] *= 1 + exx;
  // All y, interior in x and z (the free faces there are not periodic).
  const ParticleGroup inner = sim->select([](double x, double, double z) {
    return x > 0.9 * kA && x < 3.1 * kA && z > 0.9 * kA && z < 3.1 * kA;
  });
  return sim->virial_stress(inner, kA * kA * kA / 4);
}

TEST(PeriodicY, AffineStrainGivesTheLatticesC11AndC12AcrossTheWholePeriod) {
  const double k = kErod * std::numbers::pi * kR * kR / (2 * kR);
  const double c11 = 2 * k / kA, c12 = k / kA, e = 1e-5;
  const std::array<double, 9> s = affine_stress(e, 3 * kA);
  EXPECT_NEAR(s[0] / (c11 * e), 1.0, 1e-3);  // sigma_xx = C11 eps_xx
  EXPECT_NEAR(s[4] / (c12 * e), 1.0, 1e-3);  // sigma_yy = C12 eps_xx, carried by rods across the boundary too
  // E[100] of the lattice from the same constants: 0.7405 E_rod.
  EXPECT_NEAR((c11 - c12) * (c11 + 2 * c12) / (c11 + c12) / kErod, std::numbers::pi / (3 * std::sqrt(2.0)), 1e-12);
  // The same group without the period misses the rods across y = 0: a stress deficit.
  const std::array<double, 9> open = affine_stress(e, 0);
  EXPECT_LT(open[0] / (c11 * e), 0.95);
}

TEST(PeriodicY, ABondAcrossTheBoundaryHoldsWhileItsParticleCrossesIt) {
  // Two spheres, one just below the top of the period [0, L), one just above its bottom: their
  // image distance is 2r, so a rod joins them. Both move up at 0.5 m/s, the upper one a little
  // faster: it crosses y = L while the rod oscillates elastically, intact, energy kept.
  const double period = 12 * kR;
  Particles p;
  p.add(0, period - kR, 0, kR, 1, 0, 293.15);
  p.add(0, kR, 0, kR, 1, 0, 293.15);
  p.vy[0] = 0.501;
  p.vy[1] = 0.5;
  SimulationOptions o = elastic_options(period);
  o.time_step_safety = 0.05;
  auto created = Simulation::create(std::move(p), o);
  ASSERT_TRUE(created.ok()) << created.error().message();
  auto sim = std::move(created).value();
  ASSERT_EQ(sim->rods().size(), 1u);
  const double e0 = sim->energy().stored();
  double y_max = 0, strain_max = 0;
  while (sim->time() < 4 * kR / 0.5) {
    sim->step();
    const Particles& q = sim->particles();
    y_max = std::max(y_max, q.y[0]);
    const double gap = q.y[1] + period - q.y[0];
    strain_max = std::max(strain_max, std::abs(gap / (2 * kR) - 1));
  }
  EXPECT_GT(y_max, period);  // it did cross the boundary
  EXPECT_EQ(sim->broken_rods(), 0u);
  // The rod oscillates with amplitude dv / (omega L0) = 1.5e-7; unbonded, the gap would have
  // opened by dv t, a strain of 4e-3.
  EXPECT_GT(strain_max, 1e-8);
  EXPECT_LT(strain_max, 1e-6);
  EXPECT_NEAR(sim->energy().stored() / e0, 1.0, 1e-3);
  EXPECT_LT(std::abs(sim->energy().balance_error()), 1e-3);
}

TEST(PeriodicY, UnbondedSpheresCollideThroughTheBoundary) {
  // A sphere near the top of the period moving up meets, through the boundary, one at rest just
  // above the bottom: equal masses, elastic Hertz, so the first stops and the second leaves.
  const double period = 20 * kR;
  Particles p;
  p.add(0, period - 2 * kR, 0, kR, 1, 0, 293.15);
  p.add(0, 1.5 * kR, 0, kR, 1, 0, 293.15);
  p.vy[0] = 1.0;
  SimulationOptions o = elastic_options(period);
  auto created = Simulation::create(std::move(p), o);
  ASSERT_TRUE(created.ok()) << created.error().message();
  auto sim = std::move(created).value();
  ASSERT_EQ(sim->rods().size(), 0u);
  while (sim->time() < 3 * kR / 1.0) sim->step();
  EXPECT_NEAR(sim->particles().vy[1], 1.0, 1e-3);
  EXPECT_NEAR(sim->particles().vy[0], 0.0, 1e-3);
  EXPECT_LT(std::abs(sim->energy().balance_error()), 1e-3);
}

TEST(PeriodicY, APeriodShorterThanTwiceTheCutoffIsRefused) {
  Particles p;
  p.add(0, 0, 0, kR, 1, 0, 293.15);
  const auto created = Simulation::create(std::move(p), elastic_options(3 * kR));
  ASSERT_FALSE(created.ok());
  EXPECT_EQ(created.error().names, std::vector<std::string>{"periodic_y"});
}

}  // namespace
}  // namespace demcal::solver
