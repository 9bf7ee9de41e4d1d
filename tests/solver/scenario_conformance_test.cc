// One conformance test over the whole registry (style.md, practice 13): every registered
// scenario describes its parameters from the shared declarations, has the quick and paper
// presets, refuses an out-of-range value by name, runs its quick preset with every result it
// declares, closes its energy book within 1%, and repeats bit for bit.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <set>

#include "solver/scenarios/common_params.h"
#include "solver/scenarios/scenario_registry.h"

namespace demcal::solver {
namespace {

// The unit symbols the study parser knows (studies/units.cc); "" is dimensionless.
const std::set<std::string> kKnownUnits = {"",  "m", "Pa", "deg", "m/s", "kg", "kg/m^3", "1/s", "J/(kg K)",
                                           "W/(m K)", "s", "K", "N", "J", "N/m", "Hz",
                                           "N m/rad", "N m s/rad", "kg m^2"};

class EveryScenario : public ::testing::TestWithParam<std::string> {
 protected:
  std::unique_ptr<Scenario> make() const {
    const ScenarioEntry* entry = ScenarioRegistry::builtin().find(GetParam());
    EXPECT_NE(entry, nullptr);
    return entry->factory();
  }
};

std::vector<std::string> registered_names() {
  std::vector<std::string> names;
  for (const ScenarioEntry& e : ScenarioRegistry::builtin().entries()) names.push_back(e.name);
  return names;
}

TEST(ScenarioRegistryContents, HoldsTheFourExperimentsOfTheChapter) {
  const auto names = registered_names();
  EXPECT_NE(std::find(names.begin(), names.end(), "tensile"), names.end());
  EXPECT_NE(std::find(names.begin(), names.end(), "charpy"), names.end());
  EXPECT_NE(std::find(names.begin(), names.end(), "cutting"), names.end());
  EXPECT_NE(std::find(names.begin(), names.end(), "cutting_elastic_tool"), names.end());
  for (const ScenarioEntry& e : ScenarioRegistry::builtin().entries()) {
    EXPECT_FALSE(e.description.empty()) << e.name;
    EXPECT_FALSE(e.version.empty()) << e.name;
  }
}

TEST_P(EveryScenario, DeclaresEachParameterOnceWithTheSharedMeaning) {
  const auto scenario = make();
  std::set<std::string> seen;
  for (const ParamSpec& spec : scenario->parameters()) {
    EXPECT_TRUE(seen.insert(spec.name).second) << "declared twice: " << spec.name;
    const auto& shared = shared_parameters();
    const auto it = std::find_if(shared.begin(), shared.end(), [&](const ParamSpec& s) { return s.name == spec.name; });
    ASSERT_NE(it, shared.end()) << spec.name << " is not a shared declaration (common_params.cc)";
    EXPECT_EQ(spec.unit, it->unit) << spec.name;
    EXPECT_EQ(spec.meaning, it->meaning) << spec.name;
    EXPECT_EQ(spec.min, it->min) << spec.name;
    EXPECT_EQ(spec.max, it->max) << spec.name;
    EXPECT_FALSE(spec.meaning.empty()) << spec.name;
    EXPECT_TRUE(kKnownUnits.count(spec.unit)) << spec.name << " has unit '" << spec.unit << "'";
    if (spec.kind == ParamKind::kChoice) {
      EXPECT_LT(spec.default_value, static_cast<double>(spec.choices.size())) << spec.name;
    } else {
      EXPECT_LE(spec.min, spec.default_value) << spec.name;
      EXPECT_LE(spec.default_value, spec.max) << spec.name;
    }
  }
  for (const auto& [name, unit] : scenario->results()) {
    EXPECT_TRUE(kKnownUnits.count(unit)) << "result " << name << " has unit '" << unit << "'";
  }
}

TEST_P(EveryScenario, HasQuickAndPaperPresetsThatResolve) {
  const auto scenario = make();
  for (const char* preset : {"quick", "paper"}) {
    const auto resolved = resolve_parameters(*scenario, preset, {});
    EXPECT_TRUE(resolved.ok())
        << preset << ": " << resolved.error().message;
  }
}

TEST_P(EveryScenario, ItsPresetsAndDefaultsPassTheChecksBeforeARun) {
  const auto scenario = make();
  std::vector<std::string> presets{""};
  for (const auto& [name, values] : scenario->presets()) presets.push_back(name);
  for (const std::string& preset : presets) {
    const auto resolved = resolve_parameters(*scenario, preset, {});
    ASSERT_TRUE(resolved.ok()) << preset;
    const auto refusal = scenario->check(resolved.value());
    EXPECT_FALSE(refusal.has_value()) << preset << ": " << refusal->message;
  }
}

TEST_P(EveryScenario, ChecksBeforeARunAsTheRunItselfRefuses) {
  // check() (what submit asks for every point) refuses what run() refuses before its first
  // step, with the same message, without packing: relations between parameters, the
  // specimen's geometry, the particle limit. Each case is one the run refuses quickly.
  const auto scenario = make();
  std::vector<ParameterSet> cases = {
      {{"max_strain", 0.001}, {"yield_strain", 0.003}},  // breaks before it yields
      {{"particle_radius", 2e-6}},                         // far over the particle limit
  };
  if (GetParam() == "charpy") cases.push_back({{"particle_radius", 1.5e-3}});  // too large for the notch
  if (GetParam() == "tensile") cases.push_back({{"particle_radius", 2e-3}, {"workpiece_length", 0.01}});
  if (GetParam().starts_with("cutting")) {
    cases.push_back({{"rake_angle", 60.0}, {"clearance_angle", 40.0}});
    cases.push_back({{"depth_of_cut", 2e-3}});
    cases.push_back({{"edge_radius", 5e-4}});
  }
  for (const ParameterSet& given : cases) {
    const auto resolved = resolve_parameters(*scenario, "quick", given);
    ASSERT_TRUE(resolved.ok());
    const ParameterSet& set = resolved.value();
    const auto refusal = scenario->check(set);
    ASSERT_TRUE(refusal.has_value()) << given.begin()->first;
    const ScenarioResult ran = scenario->run(set, RunContext{});
    ASSERT_TRUE(!ran.ok()) << given.begin()->first;
    EXPECT_EQ(ran.error().kind, ScenarioError::Kind::kRefusedParameters);
    EXPECT_EQ(refusal->message, ran.error().message);
    EXPECT_EQ(refusal->parameters, ran.error().parameters);
  }
}

TEST_P(EveryScenario, RefusesEveryOutOfRangeNumberByName) {
  const auto scenario = make();
  for (const ParamSpec& spec : scenario->parameters()) {
    if (spec.kind == ParamKind::kChoice) continue;
    const double above = spec.max + std::abs(spec.max) + 1;
    // run() re-checks its input, so a caller that skipped resolve_parameters is refused too.
    const ScenarioResult result = scenario->run({{spec.name, above}}, RunContext{});
    ASSERT_TRUE(!result.ok()) << spec.name;
    const auto& error = result.error();
    EXPECT_EQ(error.kind, ScenarioError::Kind::kRefusedParameters) << spec.name;
    EXPECT_EQ(error.parameters, std::vector<std::string>{spec.name});
    EXPECT_EQ(error.message.rfind(spec.name + ": ", 0), 0u) << error.message;
  }
}

TEST_P(EveryScenario, RunsItsQuickPresetClosesItsEnergyBookAndRepeatsBitForBit) {
  const auto scenario = make();
  const auto resolved = resolve_parameters(*scenario, "quick", {});
  ASSERT_TRUE(resolved.ok());
  const ParameterSet& parameters = resolved.value();
  const ScenarioResult first = scenario->run(parameters, RunContext{});
  ASSERT_TRUE(first.ok()) << first.error().message;
  const auto& a = first.value();
  for (const auto& [name, unit] : scenario->results()) {
    // Captured by copy: clang 14 (scripts/tsan.sh) cannot capture a structured binding.
    const auto it = std::find_if(a.scalars.begin(), a.scalars.end(),
                                 [wanted = name](const ScalarResult& s) { return s.name == wanted; });
    ASSERT_NE(it, a.scalars.end()) << "declared result missing: " << name;
    EXPECT_EQ(it->unit, unit) << name;
    EXPECT_TRUE(std::isfinite(it->value)) << name;
  }
  EXPECT_GT(a.provenance.particles, 0);
  EXPECT_GT(a.provenance.rods, 0);
  EXPECT_GT(a.provenance.steps, 0);
  EXPECT_GT(a.provenance.time_step, 0);
  EXPECT_FALSE(a.provenance.stop_reason.empty());
  EXPECT_LT(a.provenance.energy_balance_error, 0.01) << GetParam();
  std::printf("%s quick: %lld particles, %lld steps, %.2f s, energy error %.2e, stop: %s\n", GetParam().c_str(),
              a.provenance.particles, a.provenance.steps, a.provenance.wall_time, a.provenance.energy_balance_error,
              a.provenance.stop_reason.c_str());
  for (const SeriesResult& s : a.series) {
    ASSERT_EQ(s.columns.size(), s.values.size()) << s.name;
    ASSERT_EQ(s.units.size(), s.values.size()) << s.name;
    for (const auto& column : s.values) EXPECT_EQ(column.size(), s.values[0].size()) << s.name;
    EXPECT_GT(s.values[0].size(), 10u) << s.name;
  }

  const ScenarioResult second = scenario->run(parameters, RunContext{});
  ASSERT_TRUE(second.ok());
  const auto& b = second.value();
  ASSERT_EQ(a.scalars.size(), b.scalars.size());
  for (std::size_t i = 0; i < a.scalars.size(); ++i) {
    EXPECT_EQ(a.scalars[i].value, b.scalars[i].value) << a.scalars[i].name;  // bit for bit
  }
  ASSERT_EQ(a.series.size(), b.series.size());
  for (std::size_t i = 0; i < a.series.size(); ++i) EXPECT_EQ(a.series[i].values, b.series[i].values) << a.series[i].name;
  EXPECT_EQ(a.provenance.steps, b.provenance.steps);
}

TEST_P(EveryScenario, StopsWhenCancelled) {
  const auto scenario = make();
  const auto resolved = resolve_parameters(*scenario, "quick", {});
  std::atomic<bool> cancel{true};
  RunContext context;
  context.cancel = &cancel;
  const ScenarioResult result = scenario->run(resolved.value(), context);
  ASSERT_TRUE(!result.ok());
  EXPECT_EQ(result.error().kind, ScenarioError::Kind::kCancelled);
}

INSTANTIATE_TEST_SUITE_P(Registry, EveryScenario, ::testing::ValuesIn(registered_names()),
                         [](const auto& info) { return info.param; });

}  // namespace
}  // namespace demcal::solver
