// The paper presets at the chapter's resolution, once each (label long: minutes per run, not in
// the default suite). They assert what the physics guarantees at any resolution (the energy
// book closes, the striker's loss equals the book's external work, the fcc modulus) and print
// the figures docs/validation.md compares with the chapter (6.99 J; Figs. 14.13, 14.17-14.20,
// 14.23).
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "solver/scenarios/scenario_registry.h"

namespace demcal::solver {
namespace {

ScenarioOutput run_paper(const std::string& name, const ParameterSet& given = {}) {
  auto scenario = ScenarioRegistry::builtin().find(name)->factory();
  auto resolved = resolve_parameters(*scenario, "paper", given);
  EXPECT_TRUE(resolved.ok());
  auto result = scenario->run(resolved.value(), RunContext{});
  if (!result.ok()) {
    ADD_FAILURE() << result.error().message;
    return {};
  }
  const auto& out = result.value();
  std::printf("%s paper: %lld particles, %lld rods, %lld steps of %.3g s, %.1f s wall, energy error %.2e, %s\n",
              name.c_str(), out.provenance.particles, out.provenance.rods, out.provenance.steps,
              out.provenance.time_step, out.provenance.wall_time, out.provenance.energy_balance_error,
              out.provenance.stop_reason.c_str());
  for (const ScalarResult& s : out.scalars) std::printf("  %s = %.6g %s\n", s.name.c_str(), s.value, s.unit.c_str());
  return out;
}

double scalar(const ScenarioOutput& out, const std::string& name) {
  for (const ScalarResult& s : out.scalars) {
    if (s.name == name) return s.value;
  }
  ADD_FAILURE() << "no scalar " << name;
  return 0;
}

TEST(PaperPresets, TensileModulusIsTheLatticesE100) {
  const ScenarioOutput out = run_paper("tensile");
  EXPECT_NEAR(scalar(out, "youngs_modulus") / (std::numbers::pi / (3 * std::sqrt(2.0)) * 5.31e10), 1.0, 0.03);
  EXPECT_LT(out.provenance.energy_balance_error, 0.01);
}

TEST(PaperPresets, CharpyRegularSpecimenBreaksAndClosesItsBooks) {
  // The preset's beam bonds separate Table 14.3's bar into two pieces, as the chapter's does
  // (docs/validation.md, charpy); their book closes to 1e-3 at the preset's time_step_safety.
  const ScenarioOutput out = run_paper("charpy");
  EXPECT_NEAR(scalar(out, "absorbed_energy_book") / scalar(out, "absorbed_energy"), 1.0, 1e-6);
  EXPECT_EQ(scalar(out, "fractured"), 1.0);
  EXPECT_LT(out.provenance.energy_balance_error, 1e-3);
  std::printf("  absorbed / measured 6.99 J = %.3f\n", scalar(out, "absorbed_energy") / 6.99);
}

TEST(PaperPresets, CuttingAndElasticToolCloseTheirEnergyBooks) {
  for (const char* name : {"cutting", "cutting_elastic_tool"}) {
    const ScenarioOutput out = run_paper(name);
    EXPECT_LT(out.provenance.energy_balance_error, 0.01) << name;
  }
}

}  // namespace
}  // namespace demcal::solver
