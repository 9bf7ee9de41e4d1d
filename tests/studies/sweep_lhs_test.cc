#include "studies/sweep_lhs.h"

#include <gtest/gtest.h>

#include <cmath>
#include <set>

namespace demcal::studies {
namespace {

TEST(LatinHypercube, EveryDimensionHasOneSampleInEachStratum) {
  const std::size_t n = 97;
  const auto points = latin_hypercube(n, 6, 12345);
  ASSERT_EQ(points.size(), n);
  for (std::size_t d = 0; d < 6; ++d) {
    std::set<long> strata;
    for (const auto& p : points) {
      ASSERT_GE(p[d], 0.0);
      ASSERT_LT(p[d], 1.0);
      strata.insert(static_cast<long>(std::floor(p[d] * static_cast<double>(n))));
    }
    EXPECT_EQ(strata.size(), n) << "dimension " << d;
  }
}

TEST(LatinHypercube, SameSeedSamePointsOtherSeedOtherPoints) {
  EXPECT_EQ(latin_hypercube(20, 3, 7), latin_hypercube(20, 3, 7));
  EXPECT_NE(latin_hypercube(20, 3, 7), latin_hypercube(20, 3, 8));
}

TEST(LatinHypercube, DimensionsAreNotPermutedAlike) {
  // Independent shuffles per dimension: the rank correlation of two columns stays small.
  const std::size_t n = 400;
  const auto points = latin_hypercube(n, 2, 99);
  double sxy = 0.0;
  for (const auto& p : points) sxy += (p[0] - 0.5) * (p[1] - 0.5);
  const double correlation = sxy / static_cast<double>(n) / (1.0 / 12.0);
  EXPECT_LT(std::abs(correlation), 4.0 / std::sqrt(static_cast<double>(n)));  // 4 sigma of independence
}

TEST(LatinHypercube, ZeroSamplesGiveNoPoints) { EXPECT_TRUE(latin_hypercube(0, 3, 1).empty()); }

}  // namespace
}  // namespace demcal::studies
