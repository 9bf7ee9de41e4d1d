#include "solver/packing_inflated.h"

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <iostream>
#include <numbers>

namespace demcal::solver {
namespace {

// About 2,000 spheres of 0.4 mm (the chapter's Charpy radius) in a 10 x 10 x 10 mm box.
InflatedPackingOptions Cube(double spread, std::uint64_t seed) {
  InflatedPackingOptions o;
  o.lower = {0, 0, 0};
  o.upper = {10e-3, 10e-3, 10e-3};
  o.mean_radius = 0.4e-3;
  o.radius_spread = spread;
  o.count = 2000;
  o.seed = seed;
  return o;
}

double MaxPairOverlap(const InflatedPacking& p) {
  double worst = 0;
  for (std::size_t i = 0; i < p.x.size(); ++i) {
    for (std::size_t j = i + 1; j < p.x.size(); ++j) {
      const double d = std::hypot(p.x[j] - p.x[i], p.y[j] - p.y[i], p.z[j] - p.z[i]);
      worst = std::max(worst, p.radius[i] + p.radius[j] - d);
    }
  }
  return worst;
}

TEST(InflatedPacking, MonodisperseReachesRandomClosePackingWithoutOverlap) {
  const auto start = std::chrono::steady_clock::now();
  const auto made = make_inflated_packing(Cube(0.0, 42));
  ASSERT_TRUE(made.ok()) << made.error().message();
  const InflatedPacking& p = *made;
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::cout << "[ figure ] mono 2000: fraction " << p.packing_fraction << ", coordination " << p.coordination
            << ", rattlers " << p.rattler_fraction << ", pressure/E " << p.wall_pressure << ", max overlap/r "
            << p.max_overlap << ", steps " << p.steps << ", " << seconds << " s\n";
  ASSERT_EQ(p.x.size(), 2000u);
  // Frictionless random close packing is ~0.64 in bulk; the walls of a 25-diameter box thin
  // it by a few per cent.
  EXPECT_GT(p.packing_fraction, 0.55);
  EXPECT_LT(p.packing_fraction, 0.66);
  // The wall pressure that froze the packing, and overlaps of the order it implies.
  EXPECT_GE(p.wall_pressure, 1e-4);
  EXPECT_LE(p.wall_pressure, 3e-4);
  EXPECT_LT(MaxPairOverlap(p), 0.01 * 0.4e-3 * p.radius_scale);
  // Jammed frictionless spheres are isostatic: about 6 contacts each (rattlers lower it).
  EXPECT_GT(p.coordination, 5.0);
  EXPECT_LT(p.coordination, 7.0);
  for (std::size_t i = 0; i < p.x.size(); ++i) {
    // Inside the box up to the same small overlap.
    EXPECT_GT(p.x[i] - p.radius[i], -0.01 * p.radius[i]);
    EXPECT_LT(p.z[i] + p.radius[i], 10e-3 + 0.01 * p.radius[i]);
  }
}

TEST(InflatedPacking, SameSeedSameBitsOtherSeedOtherPacking) {
  InflatedPackingOptions o = Cube(0.2, 7);
  o.count = 500;
  const auto made_a = make_inflated_packing(o), made_b = make_inflated_packing(o);
  ASSERT_TRUE(made_a.ok() && made_b.ok());
  const InflatedPacking &a = *made_a, &b = *made_b;
  EXPECT_EQ(a.x, b.x);
  EXPECT_EQ(a.y, b.y);
  EXPECT_EQ(a.z, b.z);
  EXPECT_EQ(a.radius, b.radius);
  o.seed = 8;
  const auto made_c = make_inflated_packing(o);
  ASSERT_TRUE(made_c.ok());
  const InflatedPacking& c = *made_c;
  EXPECT_NE(a.x, c.x);
}

TEST(InflatedPacking, PolydisperseRadiiKeepTheirSpread) {
  InflatedPackingOptions o = Cube(0.3, 3);
  o.count = 800;
  const auto made = make_inflated_packing(o);
  ASSERT_TRUE(made.ok());
  const InflatedPacking& p = *made;
  const auto [lo, hi] = std::minmax_element(p.radius.begin(), p.radius.end());
  const double mean = 0.4e-3 * p.radius_scale;
  EXPECT_GE(*lo, mean * 0.7 * (1 - 1e-12));
  EXPECT_LE(*hi, mean * 1.3 * (1 + 1e-12));
  EXPECT_GT(*hi / *lo, 1.7);  // the drawn radii actually fill the band
  EXPECT_LT(MaxPairOverlap(p), 0.01 * mean);
  std::cout << "[ figure ] poly 0.3, 800: fraction " << p.packing_fraction << ", coordination " << p.coordination
            << "\n";
}

TEST(InflatedPacking, RefusesParticlesLargerThanTheBox) {
  InflatedPackingOptions o = Cube(0.0, 1);
  o.mean_radius = 6e-3;
  const auto made = make_inflated_packing(o);
  ASSERT_FALSE(made.ok());
  EXPECT_EQ(made.error().names.front(), "mean_radius");
}

}  // namespace
}  // namespace demcal::solver
