// The neighbour list's updates without a build, each against build() itself as the reference,
// pair for pair and in the same order, with the contact history of the pairs listed before
// carried and the new pairs' history zero:
//  - the pairs of rods that break between builds (list_broken_pairs): the list must become the
//    one a build at the last build's positions gives with those rods broken; a pair that was
//    farther than the cut at the build stays off the list, as the build leaves it off;
//  - a few particles that moved past half the skin (relist_movers): the list a build gives at
//    the movers' new positions and the others' listed ones, after which no particle is past
//    half the skin; with more movers than allowed, nothing changes.
#include "solver/neighbor_list.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <optional>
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

// A loose block (no rods: every close pair is listed), three particles moved 0.6-2.8 skins,
// two of them together, so that pairs of a mover with a resting particle are both lost and
// gained, and a pair of two movers stays.
TEST(NeighborList, AFewParticlesPastHalfTheSkinAreListedAgainAsABuildAtTheirNewPositionsListsThem) {
  Particles built;
  add_fcc_block(built, {.radius = kR, .size_x = 6e-3, .size_y = 6e-3, .size_z = 6e-3});
  Rods rods;  // none
  rods.row_start.assign(built.size() + 1, 0);
  NeighborList list;
  list.build(built, rods, kSkin);
  ASSERT_GT(list.size(), 200u);
  for (std::size_t k = 0; k < list.size(); ++k) list.sx[k] = 1.0 + static_cast<double>(k);
  const NeighborList before = list;
  const std::uint64_t builds = list.builds(), revision = list.revision();

  Particles now = built;
  const std::uint32_t a = 5, b = static_cast<std::uint32_t>(built.size() / 2), c = b + 1;
  now.x[a] += 0.6 * kSkin;                       // stays near its old partners
  // 0.7 r along a cube axis: its second neighbours there (2 sqrt(2) r) come within the cut
  // (2 r + skin), its nearest ones behind it leave it.
  now.y[b] += 2.8 * kSkin, now.z[b] -= 0.2 * kSkin;
  now.y[c] += 2.8 * kSkin, now.x[c] += 0.4 * kSkin;  // and the next particle, a mover too, with it
  EXPECT_FALSE(list.relist_movers(now, rods, 2).has_value()) << "three movers, two allowed";
  EXPECT_EQ(list.second, before.second);
  EXPECT_EQ(list.revision(), revision);

  const std::optional<double> moved_most = list.relist_movers(now, rods, 3);
  ASSERT_TRUE(moved_most.has_value());
  EXPECT_EQ(*moved_most, list.max_displacement(now));
  EXPECT_EQ(list.builds(), builds);
  EXPECT_NE(list.revision(), revision);
  EXPECT_LE(list.max_displacement(now), 0.5 * kSkin);
  Particles listed_at = built;
  for (std::uint32_t m : {a, b, c}) listed_at.x[m] = now.x[m], listed_at.y[m] = now.y[m], listed_at.z[m] = now.z[m];
  NeighborList reference;
  reference.build(listed_at, rods, kSkin);
  ASSERT_EQ(list.row_start, reference.row_start);
  ASSERT_EQ(list.second, reference.second);
  EXPECT_NE(list.second, before.second) << "the moves must change the pairs for this test to mean anything";
  std::size_t carried = 0, fresh = 0;
  for (std::uint32_t i = 0; i < built.size(); ++i) {
    for (std::uint32_t k = list.row_start[i]; k < list.row_start[i + 1]; ++k) {
      const auto first = before.second.begin() + before.row_start[i], last = before.second.begin() + before.row_start[i + 1];
      const auto at = std::lower_bound(first, last, list.second[k]);
      const bool old = at != last && *at == list.second[k];
      EXPECT_EQ(list.sx[k], old ? before.sx[static_cast<std::size_t>(at - before.second.begin())] : 0.0)
          << i << "-" << list.second[k];
      ++(old ? carried : fresh);
    }
  }
  EXPECT_GT(fresh, 0u);
  EXPECT_GT(carried, 0u);
  const auto listed = [](const NeighborList& l, std::uint32_t i, std::uint32_t j) {
    return std::binary_search(l.second.begin() + l.row_start[i], l.second.begin() + l.row_start[i + 1], j);
  };
  EXPECT_TRUE(listed(before, b, c) && listed(list, b, c)) << "the two movers' pair stays listed";
  // Nobody past half the skin now: nothing to do.
  EXPECT_EQ(list.relist_movers(now, rods, 0), list.max_displacement(now));
  EXPECT_EQ(list.second, reference.second);
}

}  // namespace
}  // namespace demcal::solver
