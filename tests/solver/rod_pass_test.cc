// The rod pass in two halves (solver/rod_pass.h): the AVX2 kernel against the scalar one,
// bit for bit, on a lattice whose rods are elastic, yielding, breaking and already broken;
// and the gathered forces against the plain sum of each rod's pull on both its ends.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <iostream>
#include <random>
#include <vector>

#include "solver/packing_fcc.h"
#include "solver/rod_pass.h"
#include "solver/rods.h"

namespace demcal::solver {
namespace {

constexpr double kPeriod = 2.5e-3;  // [m], more than twice the rods' length

// A 3 x 3 x 4 mm fcc block of 0.4 mm spheres, shaken so that its rods span the whole law:
// most stay on the elastic line, some yield in tension or compression, the rods of every 23rd
// sphere reach max_strain, and every 17th rod is broken already.
struct ShakenBlock {
  Particles p;
  Rods rods;
  std::vector<std::uint32_t> first, in_start, in_rod;
  std::vector<Quad> pos, vel, g;
  std::vector<double> pending, halo;

  // period > 0: every fifth sphere sits one period up in y, so that its rods need the
  // minimum image to be the rods they are. (A lane that folded wrongly would look stretched
  // past max_strain and go to the scalar law, so this pins the results, not which path ran.)
  explicit ShakenBlock(double shake, double period = 0) {
    FccBlock block;
    block.size_x = 3e-3, block.size_y = 3e-3, block.size_z = 4e-3;
    add_fcc_block(p, block);
    rods = connect_touching_particles(p, 1e-3);
    std::mt19937 random(7);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    const std::size_t n = p.size(), m = rods.size();
    pos.resize(n), vel.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
      pos[i] = Quad{{p.x[i] + shake * u(random), p.y[i] + shake * u(random), p.z[i] + shake * u(random), 0.0}};
      vel[i] = Quad{{u(random), u(random), u(random), 0.0}};
      if (i % 23 == 0) pos[i].v[0] += 2e-5;  // 2.5 % on its rods along x: past max_strain
      if (period > 0 && i % 5 == 0) pos[i].v[1] += period;
    }
    rods.damping.assign(m, 0.0);
    for (std::size_t r = 0; r < m; ++r) {
      rods.damping[r] = 1e-3 * (1.5 + u(random));
      rods.plastic_strain[r] = 5e-4 * u(random);
      if (r % 17 == 5) rods.broken[r] = 1;
    }
    first.resize(m);
    in_start.assign(n + 1, 0);
    for (std::uint32_t i = 0; i < n; ++i) {
      for (std::uint32_t r = rods.row_start[i]; r < rods.row_start[i + 1]; ++r) first[r] = i, ++in_start[rods.second[r] + 1];
    }
    for (std::size_t i = 0; i < n; ++i) in_start[i + 1] += in_start[i];
    in_rod.resize(m);
    std::vector<std::uint32_t> next(in_start.begin(), in_start.end() - 1);
    for (std::uint32_t r = 0; r < m; ++r) in_rod[next[rods.second[r]]++] = r;
    g.assign(m, Quad{{-1.0, -1.0, -1.0, -1.0}});
    pending.assign(n, 0.0), halo.assign(n, 0.0);
  }

  RodPass pass(bool periodic, bool bonded_hertz) {
    RodPass s;
    s.pos = pos.data(), s.vel = vel.data(), s.first = first.data(), s.second = rods.second.data();
    s.inv_rest_length = rods.inv_rest_length.data(), s.area = rods.area.data(), s.damping = rods.damping.data();
    s.radius = p.radius.data(), s.plastic_strain = rods.plastic_strain.data();
    s.plastic_work = rods.plastic_work.data(), s.broken = rods.broken.data(), s.g = g.data();
    s.pending_heat = pending.data(), s.halo_heat = halo.data();
    s.own_end = static_cast<std::uint32_t>(p.size() / 2);  // the upper half plays a thread's halo
    s.law = RodLawCoefficients::from(5.31e10, 0.00285, 0.01, 0.015);
    if (periodic) s.periodic = PeriodicY{kPeriod, 0.0};
    s.bonded_hertz = bonded_hertz;
    s.hertz_modulus = 4.0 / 3.0 * 3.8e10;
    s.taylor_quinney_half = 0.45;
    return s;
  }
};

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

class RodPassKernels : public ::testing::TestWithParam<std::tuple<bool, bool>> {};

TEST_P(RodPassKernels, Avx2KernelMatchesTheScalarKernelBitForBit) {
  const auto [periodic, bonded_hertz] = GetParam();
  const double period = periodic ? kPeriod : 0.0;
  ShakenBlock scalar(2e-6, period), avx(2e-6, period);
  RodPassSums scalar_sums, avx_sums;
  const std::uint32_t m = static_cast<std::uint32_t>(scalar.rods.size());
  // An odd range, so both the four-rod body and the scalar tail run.
  rod_forces_scalar(scalar.pass(periodic, bonded_hertz), 3, m, scalar_sums);
  if (!rod_forces_avx2(avx.pass(periodic, bonded_hertz), 3, m, avx_sums)) GTEST_SKIP() << "this CPU has no AVX2";

  std::size_t yielded = 0, elastic = 0, elastic_in_overlap = 0;
  for (std::uint32_t r = 3; r < m; ++r) {
    const Quad& a = scalar.pos[scalar.first[r]];
    const Quad& b = scalar.pos[scalar.rods.second[r]];
    const double dy = periodic ? PeriodicY{kPeriod, 0.0}.image(b.v[1] - a.v[1]) : b.v[1] - a.v[1];
    const double d = std::hypot(b.v[0] - a.v[0], dy, b.v[2] - a.v[2]);
    const bool overlap = d < scalar.p.radius[scalar.first[r]] + scalar.p.radius[scalar.rods.second[r]];
    for (int c = 0; c < 4; ++c) ASSERT_TRUE(same_bits(scalar.g[r].v[c], avx.g[r].v[c])) << "rod " << r << " component " << c;
    ASSERT_TRUE(same_bits(scalar.rods.plastic_strain[r], avx.rods.plastic_strain[r])) << "rod " << r;
    ASSERT_TRUE(same_bits(scalar.rods.plastic_work[r], avx.rods.plastic_work[r])) << "rod " << r;
    ASSERT_EQ(scalar.rods.broken[r], avx.rods.broken[r]) << "rod " << r;
    yielded += scalar.rods.plastic_work[r] > 0;
    elastic += scalar.rods.plastic_work[r] == 0 && !scalar.rods.broken[r];
    elastic_in_overlap += scalar.rods.plastic_work[r] == 0 && !scalar.rods.broken[r] && overlap;
  }
  for (std::size_t i = 0; i < scalar.pending.size(); ++i) {
    ASSERT_TRUE(same_bits(scalar.pending[i], avx.pending[i])) << "particle " << i;
    ASSERT_TRUE(same_bits(scalar.halo[i], avx.halo[i])) << "particle " << i;
  }
  // The shake must reach every branch, or the comparison proves little.
  EXPECT_GT(yielded, m / 20) << "of " << m << " rods";
  EXPECT_GT(elastic, m / 4) << "of " << m << " rods";
  // Elastic rods in overlap: with bonded Hertz the vector lanes add its push themselves.
  EXPECT_GT(elastic_in_overlap, m / 10) << "of " << m << " rods";
  std::cout << m << " rods: " << elastic << " elastic, " << yielded << " yielded, " << scalar_sums.broken_count
            << " broke\n";
  EXPECT_GT(scalar_sums.broken_count, 10u);
  EXPECT_LT(scalar_sums.broken_count, m / 4);
  EXPECT_EQ(scalar_sums.broken_count, avx_sums.broken_count);
  EXPECT_TRUE(same_bits(scalar_sums.plastic, avx_sums.plastic));
  EXPECT_TRUE(same_bits(scalar_sums.broken, avx_sums.broken));
  EXPECT_TRUE(same_bits(scalar_sums.heat, avx_sums.heat));
  // Only the viscous power is summed in another order (four lanes).
  EXPECT_NEAR(avx_sums.viscous_power, scalar_sums.viscous_power, 1e-12 * scalar_sums.viscous_power);
  EXPECT_GT(scalar_sums.viscous_power, 0.0);
}

TEST_P(RodPassKernels, PrefetchingTheRodArraysAheadChangesNoBit) {
  // The prefetch reads ahead, never writes: the same forces, plastic state and sums, the
  // viscous power included, for ranges that end before, near and at the arrays' end.
  const auto [periodic, bonded_hertz] = GetParam();
  const double period = periodic ? kPeriod : 0.0;
  ShakenBlock plain(2e-6, period), ahead(2e-6, period);
  const std::uint32_t m = static_cast<std::uint32_t>(plain.rods.size());
  ASSERT_GT(m, 4 * kRodPrefetchAhead);
  RodPass with_prefetch = ahead.pass(periodic, bonded_hertz);
  with_prefetch.prefetch_end = m;
  for (const std::uint32_t end : {m / 2 + 1, m - kRodPrefetchAhead / 2, m}) {
    RodPassSums plain_sums, ahead_sums;
    const std::uint32_t begin = end - m / 3;
    if (!rod_forces_avx2(plain.pass(periodic, bonded_hertz), begin, end, plain_sums)) GTEST_SKIP() << "this CPU has no AVX2";
    ASSERT_TRUE(rod_forces_avx2(with_prefetch, begin, end, ahead_sums));
    for (std::uint32_t r = begin; r < end; ++r) {
      for (int c = 0; c < 4; ++c) ASSERT_TRUE(same_bits(plain.g[r].v[c], ahead.g[r].v[c])) << "rod " << r;
      ASSERT_TRUE(same_bits(plain.rods.plastic_strain[r], ahead.rods.plastic_strain[r])) << "rod " << r;
      ASSERT_EQ(plain.rods.broken[r], ahead.rods.broken[r]) << "rod " << r;
    }
    EXPECT_GT(plain_sums.plastic, 0.0);
    EXPECT_TRUE(same_bits(plain_sums.plastic, ahead_sums.plastic));
    EXPECT_TRUE(same_bits(plain_sums.viscous_power, ahead_sums.viscous_power));
    EXPECT_TRUE(same_bits(plain_sums.heat, ahead_sums.heat));
    EXPECT_EQ(plain_sums.broken_count, ahead_sums.broken_count);
  }
}

INSTANTIATE_TEST_SUITE_P(PeriodicAndBondedHertz, RodPassKernels,
                         ::testing::Combine(::testing::Bool(), ::testing::Bool()));

TEST(RodPassGather, EachParticleGetsItsRowsPullLessItsIncomingRodsPullInPlaceOfItsLastForce) {
  ShakenBlock b(2e-6);
  RodPassSums sums;
  const std::uint32_t n = static_cast<std::uint32_t>(b.p.size()), m = static_cast<std::uint32_t>(b.rods.size());
  rod_forces(b.pass(false, false), 0, m, sums);
  // The last step's forces are still there (the drift does not zero them): the gather sets f.
  std::vector<double> fx(n, 1.0), fy(n, -2.0), fz(n, std::nan(""));
  gather_rod_forces(b.rods.row_start.data(), b.in_start.data(), b.in_rod.data(), b.g.data(), 0, n, fx.data(), fy.data(),
                    fz.data());
  // The plain scatter: +g on the first end, -g on the second, summed in long double.
  std::vector<long double> ex(n, 0.0L), ey(n, 0.0L), ez(n, 0.0L);
  long double scale = 0;
  for (std::uint32_t r = 0; r < m; ++r) {
    const std::uint32_t i = b.first[r], j = b.rods.second[r];
    ex[i] += b.g[r].v[0], ey[i] += b.g[r].v[1], ez[i] += b.g[r].v[2];
    ex[j] -= b.g[r].v[0], ey[j] -= b.g[r].v[1], ez[j] -= b.g[r].v[2];
    scale = std::max(scale, std::abs(static_cast<long double>(b.g[r].v[0])));
  }
  ASSERT_GT(scale, 0.0L);
  double total_x = 0, total_y = 0, total_z = 0;
  for (std::uint32_t i = 0; i < n; ++i) {
    EXPECT_NEAR(fx[i], static_cast<double>(ex[i]), 1e-13 * static_cast<double>(scale)) << "particle " << i;
    EXPECT_NEAR(fy[i], static_cast<double>(ey[i]), 1e-13 * static_cast<double>(scale)) << "particle " << i;
    EXPECT_NEAR(fz[i], static_cast<double>(ez[i]), 1e-13 * static_cast<double>(scale)) << "particle " << i;
    total_x += fx[i], total_y += fy[i], total_z += fz[i];
  }
  // Newton's third law: the rods' forces cancel over the block.
  EXPECT_NEAR(total_x, 0.0, 1e-11 * static_cast<double>(scale));
  EXPECT_NEAR(total_y, 0.0, 1e-11 * static_cast<double>(scale));
  EXPECT_NEAR(total_z, 0.0, 1e-11 * static_cast<double>(scale));
}

TEST(RodPassGather, SumsTheOwnRowsThenTheIncomingRodsInRodOrder) {
  // The order the scalar and the AVX2 versions share (so a run's forces do not depend on which
  // one this CPU takes): each component summed alone, own rows first.
  ShakenBlock b(2e-6);
  RodPassSums sums;
  const std::uint32_t n = static_cast<std::uint32_t>(b.p.size()), m = static_cast<std::uint32_t>(b.rods.size());
  rod_forces_scalar(b.pass(false, false), 0, m, sums);
  std::vector<double> fx(n, 0.0), fy(n, 0.0), fz(n, 0.0);
  gather_rod_forces(b.rods.row_start.data(), b.in_start.data(), b.in_rod.data(), b.g.data(), 0, n, fx.data(), fy.data(),
                    fz.data());
  for (std::uint32_t i = 0; i < n; ++i) {
    double own[3] = {0, 0, 0}, in[3] = {0, 0, 0};
    for (std::uint32_t r = b.rods.row_start[i]; r < b.rods.row_start[i + 1]; ++r) {
      for (int c = 0; c < 3; ++c) own[c] += b.g[r].v[c];
    }
    for (std::uint32_t k = b.in_start[i]; k < b.in_start[i + 1]; ++k) {
      for (int c = 0; c < 3; ++c) in[c] += b.g[b.in_rod[k]].v[c];
    }
    ASSERT_TRUE(same_bits(fx[i], 0.0 + (own[0] - in[0]))) << "particle " << i;
    ASSERT_TRUE(same_bits(fy[i], 0.0 + (own[1] - in[1]))) << "particle " << i;
    ASSERT_TRUE(same_bits(fz[i], 0.0 + (own[2] - in[2]))) << "particle " << i;
  }
}

}  // namespace
}  // namespace demcal::solver
