// The scenarios' time loop (solver/scenarios/scenario_support.h, StepLoop): a scenario that
// reads only the rigid bodies every step (observe_step, state_wanted) and the particles now
// and then (full_state_at, after_step) gets its steps in batches, one parallel region each,
// and must see what stepping one at a time with after_step every step shows it.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <memory>
#include <numeric>
#include <vector>

#include "impact_fixture.h"
#include "solver/mesh.h"
#include "solver/packing_fcc.h"
#include "solver/rigid_body.h"
#include "solver/scenarios/scenario_support.h"
#include "solver/simulation.h"

namespace demcal::solver {
namespace {

// The impact block with a rigid plate rising under it, so that the body's loads change.
std::unique_ptr<Simulation> block_on_plate(int threads) {
  const double r = 0.4e-3, a = fcc_lattice_constant(r);
  SimulationOptions o = testing::impact_options();
  o.heat.max_interval = 7;
  o.threads = threads;
  auto sim = testing::impact_block(o);
  const auto added = sim->add_body(RigidBody::kinematic(make_rectangle(4 * a, 4 * a), Eigen::Vector3d(1.5 * a, 1.5 * a, -1.3 * r),
                                                        Eigen::Matrix3d::Identity(),
                                                        KinematicMotion{Eigen::Vector3d(0, 0, 20.0), Eigen::Vector3d::Zero()}));
  EXPECT_TRUE(added.ok()) << added.error().message();
  return sim;
}

struct Record {
  std::vector<std::uint64_t> steps;
  std::vector<double> times, plate_force, plate_z;
  std::vector<std::uint64_t> full_steps;
  std::vector<double> height_sum;  // the particles' z summed, at the full-state steps
};

double height_sum(const Simulation& sim) {
  const auto& z = sim.particles().z;
  return std::accumulate(z.begin(), z.end(), 0.0);
}

class StepLoopBatches : public ::testing::TestWithParam<int> {};

TEST_P(StepLoopBatches, ObservedStepsAndFullStateStepsSeeWhatAfterStepEveryStepSees) {
  const int threads = GetParam();
  constexpr std::uint64_t kAsked = 50;  // a step the observer asks for, off the full-state steps
  const auto full_state = [](std::uint64_t step) { return step % 7 == 0; };
  auto one_by_one = block_on_plate(threads), batched = block_on_plate(threads);
  const double end_time = 700 * one_by_one->time_step();  // the plate reaches the block after about 500 steps
  RunContext context;
  context.threads = threads;

  Record a;
  StepLoop loop_a(*one_by_one, context, end_time);
  loop_a.check_interval = 40;
  loop_a.after_step = [&] {
    a.steps.push_back(one_by_one->steps()), a.times.push_back(one_by_one->time());
    a.plate_force.push_back(one_by_one->bodies()[0].force.z());
    a.plate_z.push_back(one_by_one->bodies()[0].position().z());
    if (full_state(one_by_one->steps()) || one_by_one->steps() == kAsked) {
      a.full_steps.push_back(one_by_one->steps()), a.height_sum.push_back(height_sum(*one_by_one));
    }
  };
  const LoopOutcome out_a = loop_a.run();
  ASSERT_TRUE(out_a.ok) << out_a.error.message;

  Record b;
  int after_calls = 0;
  StepLoop loop_b(*batched, context, end_time);
  loop_b.check_interval = 40;
  const Simulation& observed = *batched;
  loop_b.observe_step = [&](std::uint64_t step, double time) {
    b.steps.push_back(step), b.times.push_back(time), b.plate_force.push_back(observed.bodies()[0].force.z());
  };
  // Called before the step's loads are known: it must see the plate where the step put it.
  loop_b.state_wanted = [&](std::uint64_t step, double) {
    b.plate_z.push_back(observed.bodies()[0].position().z());
    return step == kAsked;
  };
  loop_b.full_state_at = full_state;
  loop_b.after_step = [&] {
    ++after_calls;
    b.full_steps.push_back(batched->steps()), b.height_sum.push_back(height_sum(*batched));
  };
  const LoopOutcome out_b = loop_b.run();
  ASSERT_TRUE(out_b.ok) << out_b.error.message;

  EXPECT_EQ(out_a.stop_reason, "end_time");
  EXPECT_EQ(out_b.stop_reason, "end_time");
  EXPECT_EQ(a.steps.size(), 700u);
  EXPECT_EQ(b.steps, a.steps);
  EXPECT_EQ(b.times, a.times);
  EXPECT_EQ(b.plate_force, a.plate_force);
  EXPECT_EQ(b.plate_z, a.plate_z);
  double pushed = 0;
  for (const double f : a.plate_force) pushed = std::max(pushed, std::abs(f));
  EXPECT_GT(pushed, 0.0);  // the block pushed on the plate, so the loads compared are not all zero
  EXPECT_EQ(b.full_steps, a.full_steps);
  EXPECT_EQ(b.height_sum, a.height_sum);
  EXPECT_EQ(after_calls, 700 / 7 + 1);  // only the full-state steps and the one asked for
  EXPECT_EQ(batched->particles().x, one_by_one->particles().x);
  EXPECT_EQ(batched->particles().vz, one_by_one->particles().vz);
  EXPECT_EQ(batched->energy().external_work, one_by_one->energy().external_work);
}

INSTANTIATE_TEST_SUITE_P(Threads, StepLoopBatches, ::testing::Values(1, 2));

}  // namespace
}  // namespace demcal::solver
