// The drift's AVX2 kernel against the portable one (solver/drift_kernel.h), bit for bit: the
// positions, velocities, mirrors and largest speed of a drift, with and without the last
// step's half kick first, and the spins' half kicks with their torques zeroed; over ranges
// that start off a multiple of four (the vector body on rows that are not groups of the
// array's) and leave a scalar tail.
#include <gtest/gtest.h>

#include <cstring>
#include <random>
#include <vector>

#include "solver/drift_kernel.h"

namespace demcal::solver {
namespace {

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

// Rows of random state; every seventh particle held (zero inverse mass and inertia).
struct RandomRows {
  static constexpr std::size_t kRows = 203;
  std::vector<double> x, y, z, vx, vy, vz, fx, fy, fz, inv_mass, wx, wy, wz, tx, ty, tz, inv_inertia;
  std::vector<Quad> pos, vel;

  RandomRows() {
    std::mt19937 random(11);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    for (auto* v : {&x, &y, &z, &vx, &vy, &vz, &fx, &fy, &fz, &inv_mass, &wx, &wy, &wz, &tx, &ty, &tz, &inv_inertia}) {
      v->resize(kRows);
      for (double& e : *v) e = u(random);
    }
    for (std::size_t i = 0; i < kRows; ++i) {
      inv_mass[i] = i % 7 == 0 ? 0.0 : 1e6 * (1.5 + inv_mass[i]);
      inv_inertia[i] = i % 7 == 0 ? 0.0 : 1e12 * (1.5 + inv_inertia[i]);
      fx[i] *= 1e-3, fy[i] *= 1e-3, fz[i] *= 1e-3, tx[i] *= 1e-9, ty[i] *= 1e-9, tz[i] *= 1e-9;
    }
    vx[5] = 40.0;  // the fastest, inside the vector body
    pos.assign(kRows, Quad{{-1, -1, -1, -1}}), vel = pos;
  }
  DriftRows drift() {
    DriftRows d;
    d.x = x.data(), d.y = y.data(), d.z = z.data(), d.vx = vx.data(), d.vy = vy.data(), d.vz = vz.data();
    d.fx = fx.data(), d.fy = fy.data(), d.fz = fz.data(), d.inv_mass = inv_mass.data();
    d.pos = pos.data(), d.vel = vel.data(), d.half_dt = 0.5e-7, d.dt = 1e-7;
    return d;
  }
  SpinRows spins() {
    SpinRows s;
    s.wx = wx.data(), s.wy = wy.data(), s.wz = wz.data(), s.tx = tx.data(), s.ty = ty.data(), s.tz = tz.data();
    s.inv_inertia = inv_inertia.data(), s.half_dt = 0.5e-7;
    return s;
  }
};

void expect_same(const std::vector<double>& a, const std::vector<double>& b, const char* what) {
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) ASSERT_TRUE(same_bits(a[i], b[i])) << what << "[" << i << "]";
}

TEST(DriftKernels, Avx2DriftMatchesThePortableOneBitForBit) {
  for (const bool kick_first : {false, true}) {
    RandomRows scalar, avx;
    const double v2_scalar = drift_rows_scalar(scalar.drift(), 3, 198, kick_first);
    double v2_avx = -1;
    if (!drift_rows_avx2(avx.drift(), 3, 198, kick_first, &v2_avx)) GTEST_SKIP() << "this CPU has no AVX2";
    EXPECT_TRUE(same_bits(v2_scalar, v2_avx)) << v2_scalar << " against " << v2_avx;
    EXPECT_GT(v2_scalar, 1599.0);  // row 5's speed, about 40 m/s
    expect_same(scalar.x, avx.x, "x"), expect_same(scalar.y, avx.y, "y"), expect_same(scalar.z, avx.z, "z");
    expect_same(scalar.vx, avx.vx, "vx"), expect_same(scalar.vy, avx.vy, "vy"), expect_same(scalar.vz, avx.vz, "vz");
    for (std::size_t i = 0; i < RandomRows::kRows; ++i) {
      for (int c = 0; c < 4; ++c) {
        ASSERT_TRUE(same_bits(scalar.pos[i].v[c], avx.pos[i].v[c])) << "position mirror " << i;
        ASSERT_TRUE(same_bits(scalar.vel[i].v[c], avx.vel[i].v[c])) << "velocity mirror " << i;
      }
    }
    // Rows outside the range are left alone; inside, the mirror is the new state.
    EXPECT_EQ(avx.pos[2].v[0], -1.0);
    EXPECT_EQ(avx.pos[198].v[0], -1.0);
    EXPECT_EQ(avx.pos[100].v[0], avx.x[100]);
    EXPECT_EQ(avx.vel[100].v[3], 0.0);
  }
}

TEST(DriftKernels, Avx2SpinKicksMatchThePortableOnesAndZeroTheTorques) {
  for (const bool kick_first : {false, true}) {
    RandomRows scalar, avx;
    const std::vector<double> w0 = scalar.wx;
    spin_rows_scalar(scalar.spins(), 1, 202, kick_first);
    if (!spin_rows_avx2(avx.spins(), 1, 202, kick_first)) GTEST_SKIP() << "this CPU has no AVX2";
    expect_same(scalar.wx, avx.wx, "wx"), expect_same(scalar.wy, avx.wy, "wy"), expect_same(scalar.wz, avx.wz, "wz");
    for (std::size_t i = 1; i < 202; ++i) {
      ASSERT_EQ(avx.tx[i], 0.0) << i;
      ASSERT_EQ(avx.tz[i], 0.0) << i;
    }
    EXPECT_NE(avx.tx[0], 0.0);  // outside the range
    EXPECT_NE(avx.wx[10], w0[10]);
    EXPECT_EQ(avx.wx[14], w0[14]);  // held: zero inverse inertia
  }
}

}  // namespace
}  // namespace demcal::solver
