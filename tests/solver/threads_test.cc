// Every registered scenario's quick preset, a few hundred steps, on one and on four OpenMP
// threads: the same steps, the same result names, and numbers that agree to round-off
// (simulation_options.h: results depend on the thread count only at round-off). This is also
// the test that gives scripts/tsan.sh real threads in the rods, contact, heat and mesh loops.
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>

#include "solver/scenarios/scenario_registry.h"

namespace demcal::solver {
namespace {

ScenarioResult run(const std::string& name, int threads) {
  const ScenarioEntry* entry = ScenarioRegistry::builtin().find(name);
  EXPECT_NE(entry, nullptr);
  auto scenario = entry->factory();
  // 2 us of simulated time: some hundreds of steps at the quick presets' time steps.
  auto resolved = resolve_parameters(*scenario, "quick", {{"end_time", 2e-6}});
  EXPECT_TRUE(resolved.ok());
  RunContext context;
  context.threads = threads;
  return scenario->run(resolved.value(), context);
}

class EveryScenarioThreads : public ::testing::TestWithParam<std::string> {};

TEST_P(EveryScenarioThreads, FourThreadsAgreeWithOneToRoundOff) {
  const ScenarioResult one = run(GetParam(), 1), four = run(GetParam(), 4);
  ASSERT_EQ(one.ok(), four.ok());
  if (!one.ok()) {
    // A run this short may be too short for the scenario's analysis: then both say the same.
    EXPECT_EQ(one.error().kind, four.error().kind) << one.error().message;
    std::cout << GetParam() << ": both refused the short run: " << one.error().message << "\n";
    return;
  }
  const auto& a = one.value();
  const auto& b = four.value();
  EXPECT_EQ(a.provenance.steps, b.provenance.steps);
  std::cout << GetParam() << ": " << a.provenance.steps << " steps on 1 and on 4 threads\n";
  ASSERT_EQ(a.scalars.size(), b.scalars.size());
  for (std::size_t i = 0; i < a.scalars.size(); ++i) {
    EXPECT_EQ(a.scalars[i].name, b.scalars[i].name);
    const double x = a.scalars[i].value, y = b.scalars[i].value;
    EXPECT_TRUE(std::isfinite(x) && std::isfinite(y)) << a.scalars[i].name;
    EXPECT_LE(std::abs(x - y), 1e-6 * std::max(std::abs(x), std::abs(y)) + 1e-12) << a.scalars[i].name;
  }
}

INSTANTIATE_TEST_SUITE_P(Registry, EveryScenarioThreads,
                         ::testing::Values("tensile", "charpy", "cutting", "cutting_elastic_tool"));

}  // namespace
}  // namespace demcal::solver
