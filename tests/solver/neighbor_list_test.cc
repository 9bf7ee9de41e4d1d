// The neighbour list's pairs of rods that break between builds (list_broken_pairs): the list
// must become the one that build() itself gives at the last build's positions with those rods
// broken (the reference here), pair for pair and in the same order, with the contact history
// of the pairs listed before carried and the new pairs' history zero; a pair that was farther
// than the cut at the build stays off the list, as the build leaves it off.
#include "solver/neighbor_list.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <random>

#include "solver/packing_fcc.h"
#include "solver/rods.h"

namespace demcal::solver {
namespace {

constexpr double kR = 1e-3;
constexpr double kSkin = 0.25 * kR;

TEST(NeighborList, PairsOfRodsBrokenBetweenBuildsAreListedAsABuildAtTheLastBuildsPositionsListsThem) {
  Particles built;
  add_fcc_block(built, {.radius = kR, .size_x = 6e-3, .size_y = 6e-3, .size_z = 6e-3});
  Rods rods = connect_touching_particles(built, 1e-6);
  ASSERT_GT(rods.size(), 200u);
  // Rods broken before the build: their pairs are on the list from the start.
  for (std::size_t r = 0; r < rods.size(); r += 7) rods.broken[r] = 1;
  // One rod to break later whose spheres are pulled past the cut before the build: its pair
  // must stay off the list. The particle pulled is one with no other rod, so no other pair
  // moves with it.
  std::uint32_t far_i = 0, far_j = 0;
  std::size_t far_rod = rods.size();
  for (std::uint32_t i = 0; i < built.size() && far_rod == rods.size(); ++i) {
    for (std::uint32_t r = rods.row_start[i]; r < rods.row_start[i + 1]; ++r) {
      if (r % 7 == 0 || r % 5 != 0) continue;
      far_rod = r, far_i = i, far_j = rods.second[r];
      break;
    }
  }
  ASSERT_LT(far_rod, rods.size());
  const double gap = 2 * kR + kSkin + 0.05 * kR;  // past the cut r_i + r_j + skin
  const double dx = built.x[far_j] - built.x[far_i], dy = built.y[far_j] - built.y[far_i],
               dz = built.z[far_j] - built.z[far_i];
  const double d = std::sqrt(dx * dx + dy * dy + dz * dz);
  built.x[far_j] = built.x[far_i] + dx * gap / d, built.y[far_j] = built.y[far_i] + dy * gap / d;
  built.z[far_j] = built.z[far_i] + dz * gap / d;

  NeighborList list;
  list.build(built, rods, kSkin);
  ASSERT_GT(list.size(), 20u);
  const std::uint64_t builds = list.builds(), revision = list.revision();
  for (std::size_t k = 0; k < list.size(); ++k) {  // a history to carry
    list.sx[k] = 1.0 + static_cast<double>(k), list.ry[k] = -2.0 - static_cast<double>(k);
  }
  const NeighborList before = list;

  // The particles move (within half the skin), and more rods break.
  Particles now = built;
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> jiggle(-0.25 * kSkin, 0.25 * kSkin);
  for (std::size_t i = 0; i < now.size(); ++i) now.x[i] += jiggle(rng), now.y[i] += jiggle(rng), now.z[i] += jiggle(rng);
  std::size_t newly_broken = 0;
  for (std::size_t r = 0; r < rods.size(); r += 5) {
    if (rods.broken[r] == 0) rods.broken[r] = 1, ++newly_broken;
  }
  ASSERT_EQ(rods.broken[far_rod], 1);

  const std::size_t listed = list.list_broken_pairs(now, rods);
  EXPECT_EQ(listed, newly_broken - 1) << "every newly broken pair but the far one";
  EXPECT_EQ(list.builds(), builds);
  EXPECT_NE(list.revision(), revision);

  NeighborList reference;
  reference.build(built, rods, kSkin);
  ASSERT_EQ(list.row_start, reference.row_start);
  ASSERT_EQ(list.second, reference.second);
  for (std::uint32_t i = 0; i < built.size(); ++i) {
    std::uint32_t o = before.row_start[i];
    for (std::uint32_t k = list.row_start[i]; k < list.row_start[i + 1]; ++k) {
      const bool old = o < before.row_start[i + 1] && before.second[o] == list.second[k];
      EXPECT_EQ(list.sx[k], old ? before.sx[o] : 0.0) << i << "-" << list.second[k];
      EXPECT_EQ(list.ry[k], old ? before.ry[o] : 0.0) << i << "-" << list.second[k];
      EXPECT_EQ(list.sz[k], 0.0);
      if (old) ++o;
    }
    EXPECT_EQ(o, before.row_start[i + 1]) << "row " << i << " lost a pair";
  }
  for (std::uint32_t k = list.row_start[far_i]; k < list.row_start[far_i + 1]; ++k) {
    EXPECT_NE(list.second[k], far_j) << "the pair past the cut at the build was listed";
  }

  // Nothing more to list: the list stays as it is.
  const std::uint64_t listed_revision = list.revision();
  EXPECT_EQ(list.list_broken_pairs(now, rods), 0u);
  EXPECT_EQ(list.revision(), listed_revision);
  EXPECT_EQ(list.second, reference.second);
}

}  // namespace
}  // namespace demcal::solver
