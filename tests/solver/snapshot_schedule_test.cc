// The frame-capture seam of the shared step loop (issue 8): how many frames each schedule
// captures and at which steps, that capturing does not change
// the run (bit-identical results), and that a sink's error stops the run with that message.
#include <gtest/gtest.h>

#include <cmath>

#include "solver/scenarios/scenario_registry.h"
#include "solver/simulation.h"

namespace demcal::solver {
namespace {

struct CountingSink final : FrameSink {
  std::vector<std::uint64_t> steps;
  std::vector<double> times;
  std::size_t bodies = 0, particles = 0;
  std::size_t fail_at = SIZE_MAX;
  std::string capture(const Simulation& sim) override {
    steps.push_back(sim.steps());
    times.push_back(sim.time());
    bodies = sim.bodies().size();
    particles = sim.particles().size();
    return steps.size() == fail_at ? "disk full (test)" : "";
  }
};

ScenarioResult run_with(const std::string& name, const RunContext& context) {
  auto scenario = ScenarioRegistry::builtin().find(name)->factory();
  auto resolved = resolve_parameters(*scenario, "quick", {});
  return scenario->run(resolved.value(), context);
}

const ScenarioOutput& output(const ScenarioResult& r) {
  if (!r.ok()) ADD_FAILURE() << r.error().message;
  return r.value();
}

TEST(SnapshotSchedule, EveryNStepsCapturesTheStartEveryNthStepAndTheEnd) {
  CountingSink sink;
  RunContext context;
  context.frames = &sink;
  context.snapshots = {SnapshotSchedule::Kind::kEvery, 500};
  const ScenarioResult r = run_with("tensile", context);
  const auto steps = static_cast<std::uint64_t>(output(r).provenance.steps);
  ASSERT_GE(sink.steps.size(), 2u);
  for (std::size_t k = 1; k + 1 < sink.steps.size(); ++k) EXPECT_EQ(sink.steps[k] - sink.steps[k - 1], 500u) << k;
  EXPECT_EQ(sink.steps.back(), steps);  // and the state at the end
  const std::uint64_t looped = steps - sink.steps.front();
  EXPECT_EQ(sink.steps.size(), 1 + looped / 500 + (looped % 500 != 0 ? 1 : 0));
}

TEST(SnapshotSchedule, NFramesAreEvenlySpacedOverTheEndTimeAndSeeTheBodies) {
  CountingSink sink;
  RunContext context;
  context.frames = &sink;
  context.snapshots = {SnapshotSchedule::Kind::kFrames, 6};
  const ScenarioResult r = run_with("cutting", context);
  const ScenarioOutput& out = output(r);
  ASSERT_EQ(out.provenance.stop_reason, "end_time");
  // 6 frames: t = 0 and 5 equal gaps up to the end time (the last gap may be shorter by the
  // rounding of the interval to whole steps).
  ASSERT_EQ(sink.times.size(), 6u);
  EXPECT_EQ(sink.times.front(), 0.0);
  EXPECT_NEAR(sink.times.back(), out.provenance.simulated_time, 1e-12);
  const double gap = sink.times[1] - sink.times[0];
  for (std::size_t k = 2; k + 1 < sink.times.size(); ++k) EXPECT_NEAR(sink.times[k] - sink.times[k - 1], gap, gap * 1e-9);
  EXPECT_LE(sink.times[5] - sink.times[4], gap * (1 + 1e-9));
  EXPECT_EQ(static_cast<long long>(sink.particles), out.provenance.particles);
}

TEST(SnapshotSchedule, CapturingDoesNotChangeTheRun) {
  const ScenarioResult plain = run_with("tensile", RunContext{});
  CountingSink sink;
  RunContext context;
  context.frames = &sink;
  context.snapshots = {SnapshotSchedule::Kind::kEvery, 97};
  const ScenarioResult captured = run_with("tensile", context);
  const auto& a = output(plain).scalars;
  const auto& b = output(captured).scalars;
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (std::isnan(a[i].value)) {
      EXPECT_TRUE(std::isnan(b[i].value)) << a[i].name;
    } else {
      EXPECT_EQ(a[i].value, b[i].value) << a[i].name;  // bit-identical
    }
  }
  EXPECT_GT(sink.steps.size(), 3u);
}

TEST(SnapshotSchedule, OffOrWithoutASinkNothingIsCaptured) {
  CountingSink sink;
  RunContext context;
  context.frames = &sink;  // schedule off
  (void)output(run_with("tensile", context));
  EXPECT_TRUE(sink.steps.empty());
  RunContext no_sink;
  no_sink.snapshots = {SnapshotSchedule::Kind::kEvery, 10};
  (void)output(run_with("tensile", no_sink));  // a schedule without a sink: nothing to call
}

TEST(SnapshotSchedule, ASinkErrorStopsTheRunWithItsMessage) {
  CountingSink sink;
  sink.fail_at = 2;
  RunContext context;
  context.frames = &sink;
  context.snapshots = {SnapshotSchedule::Kind::kEvery, 50};
  const ScenarioResult r = run_with("tensile", context);
  ASSERT_TRUE(!r.ok());
  EXPECT_EQ(r.error().kind, ScenarioError::Kind::kInternal);
  EXPECT_EQ(r.error().message, "snapshots: disk full (test)");
  EXPECT_EQ(sink.steps.size(), 2u);
}

}  // namespace
}  // namespace demcal::solver
