// Determinism: the same inputs give bit-identical results for a given thread count, and
// results that differ across thread counts only at round-off (issue 3, "Determinism").
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "impact_fixture.h"
#include "solver/simulation.h"

namespace demcal::solver {
namespace {

// A block hit by a cluster: rods yielding and breaking, Hertz contacts with friction, heat;
// sphere_rolling_friction mu_r between the spheres when given.
std::unique_ptr<Simulation> impact(int threads, double mu_r = 0.0) {
  SimulationOptions o = testing::impact_options();
  o.contact.sphere_rolling_friction = mu_r;
  o.threads = threads;
  auto sim = testing::impact_block(o);
  sim->fix(sim->select([](double, double, double z) { return z < 1e-4; }));
  RunControl c;
  c.max_steps = 1000;
  const RunReport rep = sim->run(c);
  EXPECT_TRUE(rep.ok()) << rep.message;
  return sim;
}

TEST(Determinism, SameInputsAndThreadsGiveBitIdenticalResults) {
  auto a = impact(1), b = impact(1);
  EXPECT_GT(a->broken_rods(), 0u);  // the run exercises breakage and contacts
  EXPECT_GT(a->energy().friction + a->energy().contact_elastic, 0.0);
  EXPECT_EQ(a->particles().x, b->particles().x);
  EXPECT_EQ(a->particles().vz, b->particles().vz);
  EXPECT_EQ(a->particles().temperature, b->particles().temperature);
  EXPECT_EQ(a->rods().plastic_strain, b->rods().plastic_strain);
  auto c = impact(2), d = impact(2);
  EXPECT_EQ(c->particles().x, d->particles().x);
  EXPECT_EQ(c->particles().wx, d->particles().wx);
}

TEST(Determinism, OneAndTwoThreadsAgreeToRoundOff) {
  auto a = impact(1), b = impact(2);
  double worst = 0, scale = 0;
  for (std::size_t i = 0; i < a->particles().size(); ++i) {
    worst = std::max(worst, std::abs(a->particles().z[i] - b->particles().z[i]));
    scale = std::max(scale, std::abs(a->particles().z[i]));
  }
  // 1000 steps of a fracturing, colliding system amplify round-off; 1e-9 of the size is still
  // far below anything physical (and a race would show as a gross difference).
  EXPECT_LT(worst / scale, 1e-9);
  EXPECT_EQ(a->broken_rods(), b->broken_rods());
}

TEST(Determinism, RollingResistanceBetweenSpheresKeepsTheBookAndTheThreadsAgreeing) {
  // The busy block with rolling springs between the spheres as well: every joule they take
  // booked, and one and two threads agreeing to round-off (the couples go through the torque
  // halos).
  auto a = impact(1, 0.3), b = impact(2, 0.3), plain = impact(1);
  // The block's own book (its 150 m/s impact) is 1.2e-3 without them; they add under 1e-4.
  const double with = a->energy().balance_error(), without = plain->energy().balance_error();
  std::printf("[ figure ] energy book %.3e with rolling springs, %.3e without\n", with, without);
  EXPECT_GT(a->energy().friction, plain->energy().friction);
  EXPECT_LT(std::abs(with - without), 1e-4);
  double worst = 0, scale = 0;
  for (std::size_t i = 0; i < a->particles().size(); ++i) {
    worst = std::max(worst, std::abs(a->particles().wx[i] - b->particles().wx[i]));
    scale = std::max(scale, std::abs(a->particles().wx[i]));
  }
  EXPECT_LT(worst / scale, 1e-9);
}

}  // namespace
}  // namespace demcal::solver
