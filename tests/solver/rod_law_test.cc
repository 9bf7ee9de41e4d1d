// Verification 4: a single rod through tension, unloading and compression follows eq. (3) and
// its shifted elastic line to round-off, and breaks at max_strain (eq. 5).
#include "solver/rod_law.h"

#include <gtest/gtest.h>

#include <cmath>

namespace demcal::solver {
namespace {

constexpr double kE = 5.31e10, kYield = 0.00285, kRatio = 0.01, kMax = 0.08;
const RodLawCoefficients kLaw = RodLawCoefficients::from(kE, kYield, kRatio, kMax);

// Drives the strain from `from` to `to` in n equal steps, keeping the state.
double drive(double from, double to, int n, double& plastic, double& work, double& stress) {
  for (int s = 1; s <= n; ++s) {
    const double eps = from + (to - from) * s / n;
    const RodStressUpdate u = rod_stress(kLaw, eps, plastic);
    plastic = u.plastic_strain;
    work += u.plastic_work;
    stress = u.stress;
  }
  return stress;
}

TEST(RodLaw, ElasticBelowYieldWithRodModulus) {
  const RodStressUpdate u = rod_stress(kLaw, 0.5 * kYield, 0.0);
  EXPECT_DOUBLE_EQ(u.stress, kE * 0.5 * kYield);
  EXPECT_EQ(u.plastic_strain, 0.0);
  EXPECT_EQ(u.plastic_work, 0.0);
}

TEST(RodLaw, MonotonicTensionFollowsEquation3) {
  double plastic = 0, work = 0, stress = 0;
  for (double eps : {0.004, 0.01, 0.03, 0.06}) {
    drive(eps - 0.001, eps, 10, plastic, work, stress);
    const double eq3 = kE * kYield + kRatio * kE * (eps - kYield);
    EXPECT_NEAR(stress, eq3, 1e-12 * eq3) << "eps = " << eps;
  }
}

TEST(RodLaw, UnloadingFollowsShiftedElasticLine) {
  double plastic = 0, work = 0, stress = 0;
  drive(0.0, 0.02, 200, plastic, work, stress);
  const double peak = stress;
  // Unload by 0.3 yield strains: slope E_rod, no plastic change.
  const double ep = plastic;
  drive(0.02, 0.02 - 0.3 * kYield, 7, plastic, work, stress);
  EXPECT_EQ(plastic, ep);
  EXPECT_NEAR(stress, peak - kE * 0.3 * kYield, 1e-12 * peak);
  // The shifted line crosses zero stress at the plastic strain.
  EXPECT_NEAR(rod_stress(kLaw, ep, ep).stress, 0.0, 1e-6);
}

TEST(RodLaw, ReverseYieldAtBackStressMinusYieldStress) {
  // Kinematic hardening: after tension to 2 %, compression yields at alpha - sigma_y,
  // i.e. after an elastic range of exactly 2 sigma_y.
  double plastic = 0, work = 0, stress = 0;
  drive(0.0, 0.02, 200, plastic, work, stress);
  const double peak = stress;
  const double back = kLaw.plastic_modulus * plastic;
  EXPECT_NEAR(peak - back, kLaw.yield_stress, 1e-9 * kLaw.yield_stress);
  // Just inside the elastic range: no new plastic strain.
  const double ep = plastic;
  drive(0.02, 0.02 - 2.0 * kYield * (1 - 1e-9), 50, plastic, work, stress);
  EXPECT_EQ(plastic, ep);
  // Beyond it the compressive branch has the hardening slope.
  drive(0.02 - 2.0 * kYield, -0.01, 300, plastic, work, stress);
  const double eps_reverse = 0.02 - 2.0 * kYield;
  const double expected = (peak - 2.0 * kLaw.yield_stress) + kRatio * kE * (-0.01 - eps_reverse);
  EXPECT_NEAR(stress, expected, 1e-9 * std::abs(expected));
  EXPECT_LT(plastic, ep);
}

TEST(RodLaw, CompressionMirrorsTension) {
  double p1 = 0, w1 = 0, s1 = 0, p2 = 0, w2 = 0, s2 = 0;
  drive(0.0, 0.03, 100, p1, w1, s1);
  drive(0.0, -0.03, 100, p2, w2, s2);
  EXPECT_DOUBLE_EQ(s1, -s2);
  EXPECT_DOUBLE_EQ(p1, -p2);
  EXPECT_DOUBLE_EQ(w1, w2);
}

TEST(RodLaw, PlasticWorkIsTheAreaOfTheLoopWhateverTheStepSize) {
  // Tension to 3 %: the plastic work is the integral of sigma d eps_p, which along the
  // hardening line is closed-form; the kernel's trapezoid is exact for every step count.
  for (int n : {1, 7, 1000}) {
    double plastic = 0, work = 0, stress = 0;
    drive(0.0, 0.03, n, plastic, work, stress);
    const double sigma_end = stress;
    const double exact = 0.5 * (kLaw.yield_stress + sigma_end) * plastic;
    EXPECT_NEAR(work, exact, 1e-12 * exact) << n << " steps";
  }
}

TEST(RodLaw, BreaksAtMaxStrainInTensionOnly) {
  EXPECT_FALSE(rod_breaks(kLaw, kMax * (1 - 1e-12)));
  EXPECT_TRUE(rod_breaks(kLaw, kMax));
  EXPECT_FALSE(rod_breaks(kLaw, -2 * kMax));
}

TEST(RodLaw, PerfectPlasticityWithZeroHardening) {
  const RodLawCoefficients flat = RodLawCoefficients::from(kE, kYield, 0.0, kMax);
  double plastic = 0;
  for (int s = 1; s <= 100; ++s) plastic = rod_stress(flat, 0.0005 * s, plastic).plastic_strain;
  EXPECT_NEAR(rod_stress(flat, 0.05, plastic).stress, kE * kYield, 1e-9 * kE * kYield);
}

}  // namespace

TEST(RodLaw, RuptureWorkDensityIsTheIntegralOfTheStressOfEq3) {
  // The closed form against the kernel itself: sigma d eps summed along a monotonic pull.
  for (const double to : {0.5 * kYield, 2 * kYield, 0.03, kMax}) {
    double plastic = 0, work = 0, stress = 0, integral = 0, before = 0;
    const int n = 20000;
    for (int s = 1; s <= n; ++s) {
      drive(to * (s - 1) / n, to * s / n, 1, plastic, work, stress);
      integral += 0.5 * (before + stress) * to / n;
      before = stress;
    }
    EXPECT_NEAR(rupture_work_density(kE, kYield, kRatio, to) / integral, 1.0, 1e-6) << "eps " << to;
  }
}

TEST(RodLaw, ScaledRuptureStrainKeepsTheFractureEnergyPerArea) {
  // r w(eps_r) = r_ref w(eps_ref): the crack band scaling of rod_law.h, on both branches
  // (coarse spheres that break before yield, fine ones far up the hardening line).
  const double r_ref = 0.4e-3;
  EXPECT_EQ(scaled_rupture_strain(kE, kYield, kRatio, kMax, r_ref, r_ref), kMax);
  double previous = 1e9;
  for (const double r : {0.04e-3, 0.1e-3, 0.4e-3, 0.7e-3, 1e-3, 5e-3, 1e-1}) {
    const double eps = scaled_rupture_strain(kE, kYield, kRatio, kMax, r_ref, r);
    EXPECT_NEAR(r * rupture_work_density(kE, kYield, kRatio, eps) / (r_ref * rupture_work_density(kE, kYield, kRatio, kMax)),
                1.0, 1e-12)
        << "r " << r;
    EXPECT_LT(eps, previous) << "larger spheres must break earlier";
    previous = eps;
  }
  EXPECT_LT(scaled_rupture_strain(kE, kYield, kRatio, kMax, r_ref, 1e-1), kYield);  // elastic branch reached
  // Without hardening the hardening line is flat: eps grows linearly with the work.
  const double flat = scaled_rupture_strain(kE, kYield, 0.0, kMax, r_ref, 0.5 * r_ref);
  EXPECT_NEAR(rupture_work_density(kE, kYield, 0.0, flat), 2 * rupture_work_density(kE, kYield, 0.0, kMax),
              1e-9 * rupture_work_density(kE, kYield, 0.0, kMax));
}

}  // namespace demcal::solver
