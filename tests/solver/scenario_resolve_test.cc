#include <gtest/gtest.h>

#include "solver/rod_law.h"

#include "solver/scenarios/scenario.h"
#include "solver/scenarios/scenario_registry.h"
#include "solver/scenarios/scenario_support.h"

namespace demcal::solver {
namespace {

// A scenario that only declares parameters: resolve_parameters is about declarations.
class DeclaringScenario final : public Scenario {
 public:
  DeclaringScenario() {
    specs_ = {
        {"max_strain", "", ParamKind::kReal, 0.08, 0.001, 1.0, {}, "rod rupture strain"},
        {"seed", "", ParamKind::kInteger, 1, 0, 1e9, {}, "random seed"},
        {"packing", "", ParamKind::kChoice, 0, 0, 0, {"fcc", "inflated"}, "particle arrangement"},
    };
    presets_ = {{"quick", {{"max_strain", 0.07}}}};
  }
  const std::vector<ParamSpec>& parameters() const override { return specs_; }
  const std::map<std::string, ParameterSet>& presets() const override { return presets_; }
  const std::vector<std::pair<std::string, std::string>>& results() const override { return results_; }
  std::optional<ScenarioError> check(const ParameterSet&) const override { return std::nullopt; }
  ScenarioResult run(const ParameterSet&, const RunContext&) const override { return ScenarioOutput{}; }

 private:
  std::vector<ParamSpec> specs_;
  std::map<std::string, ParameterSet> presets_;
  std::vector<std::pair<std::string, std::string>> results_;
};

ScenarioError error_of(const Result<ParameterSet, ScenarioError>& r) {
  EXPECT_TRUE(!r.ok());
  return !r.ok() ? r.error() : ScenarioError{};
}

TEST(ResolveParameters, DefaultsThenPresetThenGivenValues) {
  DeclaringScenario s;
  auto r = resolve_parameters(s, "quick", {{"packing", std::string("inflated")}});
  ASSERT_TRUE(r.ok());
  const auto& p = r.value();
  EXPECT_EQ(std::get<double>(p.at("max_strain")), 0.07);
  EXPECT_EQ(std::get<std::string>(p.at("packing")), "inflated");
  EXPECT_EQ(std::get<double>(p.at("seed")), 1.0);
  auto given = resolve_parameters(s, "quick", {{"max_strain", 0.09}});
  EXPECT_EQ(std::get<double>(given.value().at("max_strain")), 0.09);
}

TEST(ResolveParameters, UnknownParameterIsAnErrorNamingIt) {
  DeclaringScenario s;
  const auto e = error_of(resolve_parameters(s, "", {{"max_strian", 0.08}}));
  EXPECT_EQ(e.kind, ScenarioError::Kind::kRefusedParameters);
  EXPECT_EQ(e.parameters, std::vector<std::string>{"max_strian"});
  EXPECT_EQ(e.message, "max_strian: unknown parameter");
}

TEST(ResolveParameters, OutOfRangeWrongTypeAndFractionalIntegerAreRefused) {
  DeclaringScenario s;
  EXPECT_EQ(error_of(resolve_parameters(s, "", {{"max_strain", 2.0}})).message,
            "max_strain: 2 is above the maximum 1");
  EXPECT_EQ(error_of(resolve_parameters(s, "", {{"max_strain", std::string("x")}})).message,
            "max_strain: expects a number, got text");
  EXPECT_EQ(error_of(resolve_parameters(s, "", {{"seed", 1.5}})).message, "seed: 1.5 must be a whole number");
  EXPECT_EQ(error_of(resolve_parameters(s, "", {{"packing", std::string("hcp")}})).message,
            "packing: 'hcp' is not one of fcc, inflated");
}

TEST(ResolveParameters, UnknownPresetListsTheKnownOnes) {
  DeclaringScenario s;
  EXPECT_EQ(error_of(resolve_parameters(s, "huge", {})).message, "preset: unknown preset 'huge' (known: quick)");
}

TEST(ScenarioRegistry, AddReplacesByNameAndFindsByName) {
  ScenarioRegistry r;
  r.add({"demo", "first", "1", [] { return std::make_unique<DeclaringScenario>(); }});
  r.add({"demo", "second", "2", [] { return std::make_unique<DeclaringScenario>(); }});
  ASSERT_EQ(r.entries().size(), 1u);
  ASSERT_NE(r.find("demo"), nullptr);
  EXPECT_EQ(r.find("demo")->description, "second");
  EXPECT_EQ(r.find("nothing"), nullptr);
}

SimulationOptions options_of(const ParameterSet& given) {
  auto o = material_options(ParamValues(given), 1);
  EXPECT_TRUE(o.ok());
  return o.ok() ? o.value() : SimulationOptions{};
}

TEST(MaterialOptions, BondedContactOneSwitchesHertzOnBetweenBondedSpheresAndZeroOrAbsentLeavesItOff) {
  ParameterSet given{{"bonded_contact", 1.0}};
  EXPECT_TRUE(options_of(given).contact.bonded_pairs);
  given["bonded_contact"] = 0.0;
  EXPECT_FALSE(options_of(given).contact.bonded_pairs);
  EXPECT_FALSE(options_of({}).contact.bonded_pairs);
}

TEST(MaterialOptions, MaxStrainRadiusScalesTheRuptureStrainToTheParticleRadiusAndZeroLeavesIt) {
  const ParameterSet base{{"rod_modulus", 5.31e10}, {"yield_strain", 0.00285}, {"hardening_ratio", 0.01},
                          {"max_strain", 0.08}, {"particle_radius", 1e-3}};
  EXPECT_EQ(options_of(base).rods.max_strain, 0.08);
  ParameterSet scaled = base;
  scaled["max_strain_radius"] = 0.0;
  EXPECT_EQ(options_of(scaled).rods.max_strain, 0.08);
  scaled["max_strain_radius"] = 0.4e-3;
  EXPECT_DOUBLE_EQ(options_of(scaled).rods.max_strain,
                   scaled_rupture_strain(5.31e10, 0.00285, 0.01, 0.08, 0.4e-3, 1e-3));
  EXPECT_LT(options_of(scaled).rods.max_strain, 0.08);  // coarser spheres break earlier
  scaled["particle_radius"] = 0.4e-3;
  EXPECT_EQ(options_of(scaled).rods.max_strain, 0.08);  // at the reference radius, as given
}

}  // namespace
}  // namespace demcal::solver
