// Verification 1: the fcc lattice of rods has C11 = 2k/a, C12 = C44 = k/a, hence
// E[100] = pi / (3 sqrt 2) E_rod = 0.7405 E_rod and nu[100] = 1/3 (verification.md).
// Measured on the periodic lattice: the virial stress of interior particles under an affine
// strain (a free block's surfaces and edges deviate; docs/validation.md gives by how much).
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "solver/packing_fcc.h"
#include "solver/simulation.h"

namespace demcal::solver {
namespace {

constexpr double kR = 0.4e-3, kErod = 5.31e10;
const double kA = fcc_lattice_constant(kR);

TEST(FccPacking, BondedBlockHasTheBenchmarkCounts) {
  Particles p;
  EXPECT_EQ(add_fcc_block(p, FccBlock{}), 15876u);
  const Rods rods = connect_touching_particles(p, 1e-3);
  EXPECT_EQ(rods.size(), 87686u);
  EXPECT_EQ(p.x[0], 0.0);
  EXPECT_EQ(p.y[0], 0.0);
  EXPECT_EQ(p.z[0], 0.0);
}

TEST(FccPacking, InteriorParticlesHaveTwelveRodsOfLengthTwoR) {
  Particles p;
  add_fcc_block(p, {.radius = kR, .size_x = 4 * kA, .size_y = 4 * kA, .size_z = 4 * kA});
  const Rods rods = connect_touching_particles(p, 1e-3);
  std::vector<int> count(p.size(), 0);
  for (std::uint32_t i = 0; i < p.size(); ++i) {
    for (std::uint32_t r = rods.row_start[i]; r < rods.row_start[i + 1]; ++r) {
      ++count[i], ++count[rods.second[r]];
      EXPECT_NEAR(rods.rest_length(r), 2 * kR, 1e-15);
      EXPECT_NEAR(rods.area[r], std::numbers::pi * kR * kR, 1e-20);
    }
  }
  for (std::uint32_t i = 0; i < p.size(); ++i) {
    const bool interior = p.x[i] > 0.1 * kA && p.x[i] < 3.9 * kA && p.y[i] > 0.1 * kA && p.y[i] < 3.9 * kA &&
                          p.z[i] > 0.1 * kA && p.z[i] < 3.9 * kA;
    if (interior) {
      EXPECT_EQ(count[i], 12) << i;
    }
  }
}

SimulationOptions elastic_options() {
  SimulationOptions o;
  o.rods.rod_modulus = kErod;
  o.rods.yield_strain = 0.01;  // stays elastic at the strains below
  o.rods.max_strain = 0.08;
  o.heat.enabled = false;
  return o;
}

// sigma_xx, sigma_yy of interior particles after the affine strain (exx, eyy, ezz).
std::array<double, 9> affine_stress(double exx, double eyy, double ezz) {
  Particles p;
  add_fcc_block(p, {.radius = kR, .size_x = 5 * kA, .size_y = 5 * kA, .size_z = 5 * kA});
  auto created = Simulation::create(std::move(p), elastic_options());
  EXPECT_TRUE(created.ok()) << created.error().message();
  auto sim = created ? std::move(created).value() : nullptr;
  Particles& q = sim->mutable_particles();
  for (std::size_t i = 0; i < q.size(); ++i) q.x[i] *= 1 + exx, q.y[i] *= 1 + eyy, q.z[i] *= 1 + ezz;
  const ParticleGroup interior = sim->select([](double x, double y, double z) {
    const auto in = [](double v) { return v > 1.4 * kA && v < 3.6 * kA; };
    return in(x) && in(y) && in(z);
  });
  EXPECT_GT(interior.size(), 50u);
  return sim->virial_stress(interior, kA * kA * kA / 4);
}

TEST(LatticeElasticity, PeriodicLatticeHasCauchyConstants) {
  const double eps = 1e-5;
  const double k = kErod * std::numbers::pi * kR * kR / (2 * kR);
  const auto s = affine_stress(eps, 0, 0);
  const double c11 = s[0] / eps, c12 = s[4] / eps;
  EXPECT_NEAR(c11 / (2 * k / kA), 1.0, 1e-4);
  EXPECT_NEAR(c12 / (k / kA), 1.0, 1e-4);
  // E[100] and nu[100] of a cubic crystal from C11, C12.
  const double e100 = (c11 - c12) * (c11 + 2 * c12) / (c11 + c12);
  const double nu100 = c12 / (c11 + c12);
  EXPECT_NEAR(e100 / (0.7405 * kErod), 1.0, 0.02) << e100;
  EXPECT_NEAR(e100 / (std::numbers::pi / (3 * std::sqrt(2.0)) * kErod), 1.0, 1e-4);
  EXPECT_NEAR(nu100, 1.0 / 3.0, 1e-4);
}

TEST(LatticeElasticity, UniaxialStressStateLeavesLateralStressZero) {
  // Under eps_yy = eps_zz = -eps/3 the lateral stress vanishes and sigma_xx = E[100] eps.
  const double eps = 1e-5;
  const auto s = affine_stress(eps, -eps / 3, -eps / 3);
  EXPECT_NEAR(s[4] / s[0], 0.0, 1e-4);
  EXPECT_NEAR(s[0] / (eps * std::numbers::pi / (3 * std::sqrt(2.0)) * kErod), 1.0, 1e-4);
}

}  // namespace
}  // namespace demcal::solver
