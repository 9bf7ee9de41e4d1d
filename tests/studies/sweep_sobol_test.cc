#include "studies/sweep_sobol.h"

#include <gtest/gtest.h>

#include <cmath>
#include <set>

namespace demcal::studies {
namespace {

// The first eight points of dimensions 1-3 with Joe-Kuo's numbers in Gray-code order, as
// SciPy's scipy.stats.qmc.Sobol(d=3, scramble=False) gives them (and as derived by hand from
// m = (1), (1), (1, 3) with the recurrence).
TEST(Sobol, FirstPointsMatchTheReferenceSequence) {
  const double expected[8][3] = {{0, 0, 0},           {0.5, 0.5, 0.5},       {0.75, 0.25, 0.25},
                                 {0.25, 0.75, 0.75},  {0.375, 0.375, 0.625}, {0.875, 0.875, 0.125},
                                 {0.625, 0.125, 0.875}, {0.125, 0.625, 0.375}};
  const auto points = sobol_points(8, 3, false, 0);
  for (int i = 0; i < 8; ++i) {
    for (int d = 0; d < 3; ++d) EXPECT_EQ(points[i][d], expected[i][d]) << "point " << i << " dim " << d;
  }
}

TEST(Sobol, EveryDimensionFillsItsDyadicCellsOnce) {
  // A (0,m,1)-net in each dimension: the first 2^m points put one point in each of 2^m cells.
  for (unsigned m = 1; m <= 10; ++m) {
    const std::size_t n = std::size_t{1} << m;
    const auto points = sobol_points(n, kSobolMaxDimensions, false, 0);
    for (std::size_t d = 0; d < kSobolMaxDimensions; ++d) {
      std::set<long> cells;
      for (const auto& p : points) cells.insert(static_cast<long>(std::floor(p[d] * static_cast<double>(n))));
      ASSERT_EQ(cells.size(), n) << "m = " << m << ", dimension " << d;
    }
  }
}

TEST(Sobol, FirstTwoDimensionsFormAZeroTNet) {
  // Dimensions 1 and 2 are a (0,2)-sequence: for every split 2^a x 2^b with a + b = m, each
  // elementary box holds exactly one of the first 2^m points.
  const unsigned m = 8;
  const std::size_t n = std::size_t{1} << m;
  const auto points = sobol_points(n, 2, false, 0);
  for (unsigned a = 0; a <= m; ++a) {
    const double cx = std::ldexp(1.0, static_cast<int>(a));
    const double cy = std::ldexp(1.0, static_cast<int>(m - a));
    std::set<std::pair<long, long>> boxes;
    for (const auto& p : points) boxes.insert({static_cast<long>(p[0] * cx), static_cast<long>(p[1] * cy)});
    EXPECT_EQ(boxes.size(), n) << "split 2^" << a << " x 2^" << m - a;
  }
}

TEST(Sobol, ScrambleKeepsTheNetAndChangesThePoints) {
  const std::size_t n = 64;
  const auto plain = sobol_points(n, 5, false, 0);
  const auto shifted = sobol_points(n, 5, true, 42);
  EXPECT_NE(plain, shifted);
  EXPECT_EQ(shifted, sobol_points(n, 5, true, 42));
  EXPECT_NE(shifted, sobol_points(n, 5, true, 43));
  for (std::size_t d = 0; d < 5; ++d) {
    std::set<long> cells;
    for (const auto& p : shifted) cells.insert(static_cast<long>(std::floor(p[d] * static_cast<double>(n))));
    EXPECT_EQ(cells.size(), n) << "dimension " << d;
  }
}

TEST(Sobol, PointsDiscrepancyBeatsTheCentreOfMassOfRandomPoints) {
  // The mean of f(x) = prod_d 2 x_d (exact integral 1) over 1024 Sobol points in 6 dimensions
  // is within 1% (random points would be off by ~ sqrt((4/3)^6 - 1) / 32 = 4%).
  const auto points = sobol_points(1024, 6, false, 0);
  double sum = 0.0;
  for (const auto& p : points) {
    double f = 1.0;
    for (double x : p) f *= 2.0 * (x + 0.5 / 1024.0);  // the midpoint of each point's cell
    sum += f;
  }
  EXPECT_NEAR(sum / 1024.0, 1.0, 0.01);
}

}  // namespace
}  // namespace demcal::studies
