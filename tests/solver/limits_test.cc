// The solver's bounds (docs/reliability.md, Limits): a specimen that would hold more than
// kMaxParticles spheres is refused by name before anything is allocated, and a run longer than
// kMaxSteps steps is refused up front, in every registered scenario.
#include <gtest/gtest.h>
#include <sys/resource.h>

#include "solver/scenarios/scenario_registry.h"
#include "solver/scenarios/scenario_support.h"

namespace demcal::solver {
namespace {

ScenarioResult run(const std::string& name, const ParameterSet& given) {
  const ScenarioEntry* entry = ScenarioRegistry::builtin().find(name);
  EXPECT_NE(entry, nullptr);
  auto scenario = entry->factory();
  auto resolved = resolve_parameters(*scenario, "quick", given);
  if (!resolved) return resolved.error();
  return scenario->run(resolved.value(), RunContext{});
}

class EveryScenarioLimit : public ::testing::TestWithParam<std::string> {};

TEST_P(EveryScenarioLimit, TooManyParticlesAreRefusedByNameWithoutRunningOutOfMemory) {
  // 1 um spheres in a 0.1 m specimen: some 1e14 particles. With the address space capped at
  // 4 GiB the refusal must come before any allocation of that size.
  rlimit old{};
  getrlimit(RLIMIT_AS, &old);
  const bool sanitized =
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
      true;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(thread_sanitizer)
      true;
#else
      false;
#endif
#else
      false;
#endif
  if (!sanitized) {  // the sanitizers reserve terabytes of shadow address space
    rlimit capped = old;
    capped.rlim_cur = 4ull << 30;
    setrlimit(RLIMIT_AS, &capped);
  }
  auto r = run(GetParam(), {{"particle_radius", 1e-6}, {"workpiece_length", 0.1}, {"workpiece_height", 0.1},
                            {"workpiece_width", 0.1}});
  if (!sanitized) setrlimit(RLIMIT_AS, &old);
  ASSERT_TRUE(!r.ok());
  const ScenarioError& e = r.error();
  EXPECT_EQ(e.kind, ScenarioError::Kind::kRefusedParameters) << e.message;
  EXPECT_NE(e.message.find("more than the limit " + std::to_string(kMaxParticles)), std::string::npos) << e.message;
  EXPECT_NE(e.message.find("particle_radius"), std::string::npos) << e.message;
}

INSTANTIATE_TEST_SUITE_P(Registry, EveryScenarioLimit, ::testing::Values("tensile", "charpy", "cutting",
                                                                        "cutting_elastic_tool"));

TEST(StepLimit, ARunOfMoreThanTheStepLimitIsRefusedBeforeItStarts) {
  // A tiny specimen of 3 um spheres (a few thousand particles, a time step near 1e-10 s) asked
  // to run for 10 s: some 1e11 steps.
  auto r = run("tensile", {{"particle_radius", 3e-6}, {"workpiece_length", 2e-4}, {"workpiece_height", 1e-4},
                           {"workpiece_width", 1e-4}, {"end_time", 10.0}});
  ASSERT_TRUE(!r.ok());
  const ScenarioError& e = r.error();
  EXPECT_EQ(e.kind, ScenarioError::Kind::kRefusedParameters) << e.message;
  EXPECT_NE(e.message.find("more than the limit " + std::to_string(kMaxSteps)), std::string::npos) << e.message;
}

}  // namespace
}  // namespace demcal::solver
