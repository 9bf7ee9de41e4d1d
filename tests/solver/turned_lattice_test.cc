// lattice_angle (issue 18): the fcc lattice turned about y before the box is cut from it. The
// turn must leave the lattice itself intact: every sphere away from the box's faces keeps its
// 12 touching neighbours at 2 r, the y period of whole cells stays a period (every sphere
// has its 12 across it), and no (001) plane lies along x any more.
#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "solver/packing_fcc.h"
#include "solver/rods.h"
#include "solver/scenarios/scenario_support.h"

namespace demcal::solver {
namespace {

constexpr double kR = 1e-3;

struct Turned {
  PackedBlock block;
  PeriodicY periodic;
};

Turned pack(double angle_deg) {
  const double a = fcc_lattice_constant(kR);
  ParameterSet set{{"particle_radius", kR}, {"packing", std::string("fcc")}, {"lattice_angle", angle_deg}};
  const ParamValues v(set);
  // Two cells across the period, less a quarter cell so the period's upper edge holds no
  // image of the lower one (as the cutting rig cuts its slice).
  const Box box{0, 0, 0, 20 * kR, 2 * a - 0.25 * a, 12 * kR};
  auto packed = pack_box(v, box);
  EXPECT_TRUE(packed.ok());
  return {std::move(packed).value(), PeriodicY{2 * a, -0.25 * a}};
}

TEST(TurnedLattice, InteriorSpheresKeepTwelveNeighboursAndThePeriodHolds) {
  for (double angle : {22.5, 35.0}) {
    Turned t = pack(angle);
    const Particles& p = t.block.particles;
    ASSERT_GT(p.size(), 100u);
    const Rods rods = connect_touching_particles(p, 1e-3, t.periodic);
    std::vector<int> count(p.size(), 0);
    for (std::uint32_t i = 0; i < p.size(); ++i) {
      for (std::uint32_t r = rods.row_start[i]; r < rods.row_start[i + 1]; ++r) {
        ++count[i], ++count[rods.second[r]];
        EXPECT_NEAR(rods.rest_length(r), 2 * kR, 1e-12) << "a rod of the turned lattice is not a nearest-neighbour bond";
      }
    }
    int interior = 0;
    for (std::uint32_t i = 0; i < p.size(); ++i) {
      // Away from the x and z faces (y is periodic): the full fcc coordination.
      if (p.x[i] > 3 * kR && p.x[i] < 17 * kR && p.z[i] > 3 * kR && p.z[i] < 9 * kR) {
        ++interior;
        EXPECT_EQ(count[i], 12) << "angle " << angle << ", sphere " << i << " at " << p.x[i] << ", " << p.z[i];
      }
    }
    EXPECT_GT(interior, 50);
  }
}

TEST(TurnedLattice, NoLatticePlaneLiesAlongTheCuttingPlaneAnyMore) {
  // Unturned, the spheres' heights take a/2-spaced values only ((001) planes along x); turned
  // by 22.5 deg they take many.
  auto heights = [](const Particles& p) {
    std::set<long> levels;
    for (double z : p.z) levels.insert(std::lround(z / (1e-3 * kR)));
    return levels.size();
  };
  const Turned flat = pack(0.0), turned = pack(22.5);
  EXPECT_LE(heights(flat.block.particles), 10u);  // 12 r / (a / 2) + 1 = 9 layers
  EXPECT_GT(heights(turned.block.particles), 50u);
}

}  // namespace
}  // namespace demcal::solver
