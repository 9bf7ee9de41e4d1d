// The tensile scenario against the closed forms of verification.md: an fcc specimen's
// modulus along the cube axis is E[100] = pi / (3 sqrt 2) E_rod = 0.7405 E_rod, it scales
// with rod_modulus, its yield with yield_strain, and its run closes the energy book.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "solver/scenarios/scenario_registry.h"

namespace demcal::solver {
namespace {

const double kE100PerErod = std::numbers::pi / (3 * std::sqrt(2.0));

ScenarioOutput run_tensile(const std::string& preset, const ParameterSet& given) {
  const ScenarioEntry* entry = ScenarioRegistry::builtin().find("tensile");
  EXPECT_NE(entry, nullptr);
  auto scenario = entry->factory();
  auto resolved = resolve_parameters(*scenario, preset, given);
  EXPECT_TRUE(resolved.ok()) << resolved.error().message;
  auto result = scenario->run(resolved.value(), RunContext{});
  if (!result.ok()) {
    ADD_FAILURE() << result.error().message;
    return {};
  }
  return result.value();
}

double scalar(const ScenarioOutput& out, const std::string& name) {
  for (const ScalarResult& s : out.scalars) {
    if (s.name == name) return s.value;
  }
  ADD_FAILURE() << "no scalar " << name;
  return 0;
}

// Only the elastic window is needed: stop after the gauge has passed yield_strain.
ParameterSet elastic_window(double rod_modulus) {
  return {{"rod_modulus", rod_modulus}, {"end_time", 3.5e-5}, {"workpiece_length", 20e-3}};
}

TEST(TensileScenario, FccModulusIsTheLatticesE100AtTheChaptersSection) {
  // Table 14.3's spheres (r = 0.4 mm) in the Charpy specimen's 10 x 10 mm section.
  ParameterSet given = elastic_window(5.31e10);
  given["workpiece_width"] = 10e-3;
  given["workpiece_height"] = 10e-3;
  const ScenarioOutput out = run_tensile("quick", given);
  const double ratio = scalar(out, "youngs_modulus") / (kE100PerErod * 5.31e10);
  std::printf("E / (0.7405 E_rod) = %.4f (%lld particles)\n", ratio, out.provenance.particles);
  EXPECT_NEAR(ratio, 1.0, 0.03);
}

TEST(TensileScenario, ModulusScalesWithRodModulus) {
  const double e1 = scalar(run_tensile("quick", elastic_window(5.31e10)), "youngs_modulus");
  const double e2 = scalar(run_tensile("quick", elastic_window(2 * 5.31e10)), "youngs_modulus");
  EXPECT_NEAR(e2 / e1, 2.0, 0.02);
}

TEST(TensileScenario, NewmarkAtTenTimesTheExplicitLimitReadsVerletsModulus) {
  // The chapter's implicit scheme as a study parameter: at 10x Verlet's stable step the
  // quasi-static modulus must be the explicit run's (simulation_options.h: Newmark pays off
  // for slow loading), and the step must really be 10x larger.
  // A slow pull (50/s, the paper preset's rate) through the elastic window only.
  ParameterSet slow = elastic_window(5.31e10);
  slow["strain_rate"] = 50.0;
  slow["end_time"] = 1.4e-4;
  const ScenarioOutput verlet = run_tensile("quick", slow);
  ParameterSet given = slow;
  given["integrator"] = std::string("newmark");
  given["newmark_step_factor"] = 10.0;
  const ScenarioOutput newmark = run_tensile("quick", given);
  const double ratio = scalar(newmark, "youngs_modulus") / scalar(verlet, "youngs_modulus");
  std::printf("Newmark / Verlet modulus = %.5f, steps %lld / %lld, dt %.3e / %.3e s\n", ratio,
              static_cast<long long>(newmark.provenance.steps),
              static_cast<long long>(verlet.provenance.steps), newmark.provenance.time_step,
              verlet.provenance.time_step);
  EXPECT_NEAR(ratio, 1.0, 0.01);
  // quick's time_step_safety is 0.4: Newmark's 10x the limit is 25x Verlet's step.
  EXPECT_NEAR(newmark.provenance.time_step / verlet.provenance.time_step, 10.0 / 0.4, 0.01 * 25);
  EXPECT_LT(newmark.provenance.energy_balance_error, 1e-2);
}

TEST(TensileScenario, NewmarkWithFrictionIsRefusedNamingBoth) {
  const ScenarioEntry* entry = ScenarioRegistry::builtin().find("tensile");
  ASSERT_NE(entry, nullptr);
  auto scenario = entry->factory();
  ParameterSet given = elastic_window(5.31e10);
  given["integrator"] = std::string("newmark");
  given["friction"] = 0.3;
  auto resolved = resolve_parameters(*scenario, "quick", given);
  ASSERT_TRUE(resolved.ok());
  auto result = scenario->run(resolved.value(), RunContext{});
  ASSERT_TRUE(!result.ok());
  const ScenarioError& e = result.error();
  EXPECT_NE(e.message.find("integrator"), std::string::npos) << e.message;
  EXPECT_NE(e.message.find("friction"), std::string::npos) << e.message;
}

TEST(TensileScenario, QuickSpecimenYieldsHardensBreaksAndClosesItsEnergyBook) {
  const ScenarioOutput out = run_tensile("quick", {});
  const double e = scalar(out, "youngs_modulus"), yield = scalar(out, "yield_stress");
  const double strength = scalar(out, "tensile_strength");
  // The lattice yields at 3 yield_strain (every rod strains by a third of the axial strain):
  // the offset yield lies between that elastic limit and 0.2% beyond it.
  EXPECT_GT(yield, 0.8 * e * 3 * 0.00285);
  EXPECT_LT(yield, e * (3 * 0.00285 + 0.002));
  EXPECT_GT(strength, yield);
  EXPECT_GT(scalar(out, "broken_rods"), 0);
  EXPECT_GT(scalar(out, "elongation_at_break"), 3 * 0.00285);
  EXPECT_LT(scalar(out, "elongation_at_break"), 5 * 0.08);
  EXPECT_EQ(out.provenance.stop_reason, "stop_condition: specimen broken (stress below 10% of its peak)");
  EXPECT_LT(out.provenance.energy_balance_error, 0.01);
  ASSERT_EQ(out.series.size(), 1u);
  EXPECT_EQ(out.series[0].columns, (std::vector<std::string>{"time", "grip_strain", "gauge_strain", "stress"}));
}

TEST(TensileScenario, TensileStrengthRisesWithMaxStrain) {
  const double low = scalar(run_tensile("quick", {{"max_strain", 0.04}}), "tensile_strength");
  const double high = scalar(run_tensile("quick", {{"max_strain", 0.08}}), "tensile_strength");
  EXPECT_GT(high, low);
}

TEST(TensileScenario, TooShortSpecimenIsRefusedNamingLengthAndRadius) {
  auto scenario = ScenarioRegistry::builtin().find("tensile")->factory();
  auto resolved = resolve_parameters(*scenario, "quick", {{"workpiece_length", 2e-3}});
  auto result = scenario->run(resolved.value(), RunContext{});
  ASSERT_TRUE(!result.ok());
  const auto& e = result.error();
  EXPECT_EQ(e.kind, ScenarioError::Kind::kRefusedParameters);
  EXPECT_EQ(e.parameters, (std::vector<std::string>{"workpiece_length", "particle_radius"}));
}

}  // namespace
}  // namespace demcal::solver
