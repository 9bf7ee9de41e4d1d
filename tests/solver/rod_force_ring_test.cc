// The rods' force ring (SimulationOptions::rod_ring_min_bytes, RodForceView in solver/rod_pass.h)
// is a layout, not a law: a run whose rod forces pass through each thread's ring gives the
// bits of the same run with one slot per rod (but the dashpots' power, summed in other groups),
// on one thread and on several, with rods that yield and break on the way.
#include <gtest/gtest.h>

#include <limits>
#include <memory>
#include <utility>

#include "impact_fixture.h"
#include "solver/packing_fcc.h"
#include "solver/simulation.h"

namespace demcal::solver {
namespace {

// A column of 2 x 2 x 40 fcc cells, long against its cross-section so that a rod's partner is
// a few dozen rows away and the ring is far smaller than the rods, struck at its top end.
std::unique_ptr<Simulation> struck_column(int threads, bool ring) {
  SimulationOptions o = testing::impact_options();
  o.threads = threads;
  o.rod_ring_min_bytes = ring ? 0 : std::numeric_limits<std::size_t>::max();
  const double r = 0.4e-3, a = fcc_lattice_constant(r);
  Particles p;
  add_fcc_block(p, {.radius = r, .size_x = 2 * a, .size_y = 2 * a, .size_z = 40 * a});
  const std::size_t column = p.size();
  add_fcc_block(p, {.radius = r, .size_x = a, .size_y = a, .size_z = a, .origin_x = 0.5 * a, .origin_y = 0.5 * a,
                    .origin_z = 40 * a + 2.2 * r});
  auto created = Simulation::create(std::move(p), o);
  EXPECT_TRUE(created.ok()) << created.error().message();
  if (!created) return nullptr;
  auto sim = std::move(created).value();
  ParticleGroup cluster;
  for (std::uint32_t i = static_cast<std::uint32_t>(column); i < sim->particles().size(); ++i) cluster.push_back(i);
  sim->set_velocity(cluster, {0, 0, -150.0});
  sim->fix(sim->select([](double, double, double z) { return z < 1e-4; }));
  RunControl c;
  c.max_steps = 1500;
  const RunReport rep = sim->run(c);
  EXPECT_TRUE(rep.ok()) << rep.message;
  return sim;
}

class RodForceRing : public ::testing::TestWithParam<int> {};

TEST_P(RodForceRing, GivesTheBitsOfOneSlotPerRod) {
  const int threads = GetParam();
  auto ring = struck_column(threads, true), whole = struck_column(threads, false);
  ASSERT_TRUE(ring && whole);
  // The ring is in use (or the comparison proves nothing), and smaller than the rods.
  EXPECT_GT(ring->rod_ring_slots(), 0u);
  EXPECT_LT(ring->rod_ring_slots(), ring->rods().size());
  EXPECT_EQ(whole->rod_ring_slots(), 0u);
  EXPECT_GT(ring->broken_rods(), 0u);
  EXPECT_GT(ring->energy().plastic, 0.0);
  EXPECT_EQ(ring->particles().x, whole->particles().x);
  EXPECT_EQ(ring->particles().z, whole->particles().z);
  EXPECT_EQ(ring->particles().vz, whole->particles().vz);
  EXPECT_EQ(ring->particles().temperature, whole->particles().temperature);
  EXPECT_EQ(ring->rods().plastic_strain, whole->rods().plastic_strain);
  EXPECT_EQ(ring->rods().broken, whole->rods().broken);
  // Only the dashpots' power is summed in other groups of four (the ring's start at a
  // multiple of four), so it agrees to round-off, not to the bit; it feeds no force.
  EXPECT_NEAR(ring->energy().viscous, whole->energy().viscous, 1e-12 * whole->energy().viscous);
  EXPECT_GT(whole->energy().viscous, 0.0);
}

INSTANTIATE_TEST_SUITE_P(Threads, RodForceRing, ::testing::Values(1, 2, 3));

}  // namespace
}  // namespace demcal::solver
