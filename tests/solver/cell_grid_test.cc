// The cell grid behind the neighbour list: its candidates must hold every pair within one cell
// edge (checked against all pairs), and a fragment far from the rest must not make the cells
// large (it once did: a cutting slice whose chip shed spheres ran 50 times slower, every pair
// of the workpiece a candidate in a handful of cells).
#include "solver/cell_grid.h"

#include <gtest/gtest.h>

#include <cmath>
#include <set>
#include <utility>

#include "solver/packing_fcc.h"

namespace demcal::solver {
namespace {

constexpr double kR = 1e-3;

std::set<std::pair<std::uint32_t, std::uint32_t>> candidates(const CellGrid& g, const Particles& p) {
  std::set<std::pair<std::uint32_t, std::uint32_t>> out;
  for (std::uint32_t i = 0; i < p.size(); ++i) {
    g.for_each_candidate_of(i, p, [&](std::uint32_t a, std::uint32_t b) {
      EXPECT_TRUE(out.emplace(a, b).second) << "pair " << a << "-" << b << " offered twice";
    });
  }
  return out;
}

// Every pair closer than `cut` must be a candidate.
void expect_complete(const std::set<std::pair<std::uint32_t, std::uint32_t>>& c, const Particles& p, double cut) {
  for (std::uint32_t i = 0; i < p.size(); ++i) {
    for (std::uint32_t j = i + 1; j < p.size(); ++j) {
      const double d = std::hypot(p.x[i] - p.x[j], p.y[i] - p.y[j], p.z[i] - p.z[j]);
      if (d < cut) {
        EXPECT_EQ(c.count({i, j}), 1u) << i << "-" << j << " at " << d;
      }
    }
  }
}

Particles block() {
  Particles p;
  add_fcc_block(p, {.radius = kR, .size_x = 12 * kR, .size_y = 12 * kR, .size_z = 12 * kR});
  return p;
}

TEST(CellGrid, AnOrdinaryBlockGetsCellsOfTheCutOff) {
  const Particles p = block();
  CellGrid g;
  const double cut = 2.5 * kR;
  g.build(p, cut);
  EXPECT_DOUBLE_EQ(1 / g.inv_edge, cut);
  expect_complete(candidates(g, p), p, cut);
}

TEST(CellGrid, FragmentsFarAwayKeepTheCellsSmallAndTheCandidatesComplete) {
  Particles p = block();
  const std::size_t bulk = p.size();
  // Three spheres flung a metre away in three directions, and two that touch each other there.
  p.add(1.0, 0, 0, kR, 1, 0, 293.15);
  p.add(0, -0.7, 0.5, kR, 1, 0, 293.15);
  p.add(0.3, 0.3, -2.0, kR, 1, 0, 293.15);
  p.add(0.5, 0.5, 0.5, kR, 1, 0, 293.15);
  p.add(0.5 + 1.9 * kR, 0.5, 0.5, kR, 1, 0, 293.15);
  CellGrid g;
  const double cut = 2.5 * kR;
  g.build(p, cut);
  EXPECT_LT(1 / g.inv_edge, 2 * cut) << "the bulk's cells stay near the cut-off";
  const auto c = candidates(g, p);
  expect_complete(c, p, cut);
  EXPECT_EQ(c.count({static_cast<std::uint32_t>(bulk + 3), static_cast<std::uint32_t>(bulk + 4)}), 1u)
      << "two fragments in contact far outside the grid are still found";
  // Without the trimmed extent a metre-wide box would put the bulk (about 864 spheres) in one
  // cell: some 370,000 candidate pairs; with it, a few tens per sphere.
  EXPECT_LT(c.size(), 60 * p.size());
}

}  // namespace
}  // namespace demcal::solver
