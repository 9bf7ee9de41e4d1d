// The Charpy scenario: the striker's loss of kinetic energy is the work of the contact force
// on it (verification.md, Structural checks) and so equals the energy book's external work;
// the absorbed energy rises with the rods' rupture strain (Fig. 14.13's trend); unbuildable
// set-ups are refused naming their parameters.
#include <gtest/gtest.h>

#include <cmath>

#include "solver/scenarios/scenario_registry.h"

namespace demcal::solver {
namespace {

ScenarioResult run_charpy(const std::string& preset, const ParameterSet& given) {
  auto scenario = ScenarioRegistry::builtin().find("charpy")->factory();
  auto resolved = resolve_parameters(*scenario, preset, given);
  if (!resolved) return resolved.error();
  return scenario->run(resolved.value(), RunContext{});
}

double scalar(const ScenarioOutput& out, const std::string& name) {
  for (const ScalarResult& s : out.scalars) {
    if (s.name == name) return s.value;
  }
  ADD_FAILURE() << "no scalar " << name;
  return 0;
}

// The chapter's own model on the quick bar: central rods (eq. 3-5), no Hertz between bonded
// spheres, max_strain at every radius, and the rods' time_step_safety; the presets use beam
// bonds with bonded Hertz and the crack band scaling instead (charpy.cc).
ParameterSet chapters_rods(ParameterSet given) {
  given["bond_model"] = std::string("rod");
  given["bonded_contact"] = 0.0;
  given.try_emplace("max_strain_radius", 0.0);
  given["time_step_safety"] = 0.7;
  return given;
}

ScenarioOutput output(const ScenarioResult& r) {
  if (!r.ok()) {
    ADD_FAILURE() << r.error().message;
    return {};
  }
  return r.value();
}

TEST(CharpyScenario, PresetBarBreaksAndItsEnergyRisesWithMaxStrainAsInFig1413) {
  // The quick specimen at half its width: the trend survives and the run takes half as long.
  // The preset's beam bonds carry a moment across the last row of spheres under the striker
  // and break at their extreme fibre (solver/beam_bonds.h), so the bar falls into two pieces
  // as the chapter's does; the energy book still closes (docs/validation.md, charpy, has the
  // full-width and paper figures).
  double previous = 0;
  for (double max_strain : {0.07, 0.08, 0.09}) {
    const ScenarioOutput out = output(run_charpy("quick", {{"max_strain", max_strain}, {"workpiece_width", 5e-3}}));
    const double absorbed = scalar(out, "absorbed_energy");
    std::printf("max_strain %.2f: absorbed %.3f J, peak %.0f N, broken %g, fractured %g, energy error %.1e\n",
                max_strain, absorbed, scalar(out, "peak_force"), scalar(out, "broken_rods"), scalar(out, "fractured"),
                out.provenance.energy_balance_error);
    EXPECT_EQ(scalar(out, "fractured"), 1.0) << max_strain;
    EXPECT_GT(absorbed, previous) << max_strain;
    EXPECT_LT(out.provenance.energy_balance_error, 1e-3);
    // The striker's kinetic-energy loss is the work its contact force did: the energy book's
    // external work on the specimen, to round-off of the leapfrog pairing (charpy.h).
    EXPECT_NEAR(scalar(out, "absorbed_energy_book") / absorbed, 1.0, 1e-6);
    // The energy split adds up to what the striker lost, to the book's own balance.
    const double split = scalar(out, "plastic_work_broken_bonds") + scalar(out, "plastic_work_intact_bonds") +
                         scalar(out, "broken_bond_energy") + scalar(out, "kinetic_energy_left") +
                         scalar(out, "elastic_energy_left") + scalar(out, "contact_dissipation");
    EXPECT_NEAR(split / absorbed, 1.0, 0.01);
    previous = absorbed;
  }
}

TEST(CharpyScenario, TheChaptersRodsFoldTheBarEvenWhenAlmostBrittle) {
  // With central-force rods the last row of spheres under the striker is a pin joint: the
  // bar folds and is pushed between the anvils, even when its rods break at 1.1 times
  // yield_strain. This is why the presets use beam bonds.
  ParameterSet brittle_rods = chapters_rods({{"workpiece_width", 5e-3}});
  brittle_rods["max_strain"] = 0.0032;
  const ScenarioOutput rods = output(run_charpy("quick", brittle_rods));
  EXPECT_EQ(scalar(rods, "fractured"), 0.0) << "rods that fail in tension only cannot cut the last row";
  EXPECT_GT(scalar(rods, "broken_rods"), 0.0);
  EXPECT_NEAR(scalar(rods, "absorbed_energy_book") / scalar(rods, "absorbed_energy"), 1.0, 1e-6);
}

TEST(CharpyScenario, MaxStrainRadiusMakesTheAbsorbedEnergyIndependentOfTheSphereSize) {
  // The crack band scaling (rod_law.h): with a fixed max_strain the model's fracture energy
  // grows with the sphere size (Bazant and Oh 1983; docs/validation.md, charpy); with
  // max_strain held at a reference radius it must not. Half-width quick bars of 1 mm and
  // 0.7 mm spheres, max_strain 0.08 meant at the paper's 0.4 mm, for the chapter's rods and
  // for the presets' beam bonds.
  for (const bool beams : {false, true}) {
    double fixed[2], scaled[2];
    int k = 0;
    for (const double r : {1e-3, 0.7e-3}) {
      ParameterSet base{{"workpiece_width", 5e-3}, {"max_strain", 0.08}, {"particle_radius", r}, {"max_strain_radius", 0.0}};
      if (!beams) base = chapters_rods(base);
      ParameterSet with = base;
      with["max_strain_radius"] = 0.4e-3;
      fixed[k] = scalar(output(run_charpy("quick", base)), "absorbed_energy");
      scaled[k] = scalar(output(run_charpy("quick", with)), "absorbed_energy");
      std::printf("%s, r = %.1f mm: %.2f J with max_strain fixed, %.2f J scaled to r = 0.4 mm\n", beams ? "beam" : "rod",
                  r * 1e3, fixed[k], scaled[k]);
      ++k;
    }
    // The setting must show the size effect it removes (measured 1.51 for rods, 1.24 for beams).
    EXPECT_GT(fixed[0] / fixed[1], beams ? 1.15 : 1.3) << (beams ? "beam" : "rod");
    // The scaling argument counts bonds across a crack, exact for fine lattices; a 5 mm bar of
    // 1 mm spheres is 5 layers wide, so the remainder is a quarter at most, and well below the
    // size effect without it (measured: rods 21.6 / 14.3 J fixed, 6.99 / 8.64 J scaled; beams
    // 2.18 / 1.76 J fixed, 0.94 / 0.94 J scaled).
    EXPECT_NEAR(scaled[0] / scaled[1], 1.0, 0.25) << (beams ? "beam" : "rod");
    EXPECT_LT(std::abs(std::log(scaled[0] / scaled[1])), 0.6 * std::log(fixed[0] / fixed[1])) << (beams ? "beam" : "rod");
  }
}

TEST(CharpyScenario, AScaledRuptureStrainBelowYieldIsRefusedNamingTheScaling) {
  const auto r = run_charpy("quick", {{"max_strain", 0.004}, {"max_strain_radius", 0.1e-3}});
  ASSERT_TRUE(!r.ok());
  const std::string& message = r.error().message;
  for (const char* name : {"max_strain", "max_strain_radius", "particle_radius", "yield_strain"}) {
    EXPECT_NE(message.find(name), std::string::npos) << name << " in: " << message;
  }
}

TEST(CharpyScenario, StrikerKeepsNearlyAllItsEnergyAndSlowsDown) {
  // 20 kg at 5.24 m/s carries 275 J: it absorbs a small part and leaves slower.
  const ScenarioOutput out = output(run_charpy("quick", {{"workpiece_width", 5e-3}, {"max_strain", 0.02}}));
  const double absorbed = scalar(out, "absorbed_energy");
  const double v1 = scalar(out, "final_striker_velocity");
  EXPECT_GT(absorbed, 0.1);
  EXPECT_LT(absorbed, 0.5 * 20 * 5.24 * 5.24);
  EXPECT_NEAR(0.5 * 20 * (5.24 * 5.24 - v1 * v1), absorbed, 1e-9 * absorbed + 1e-12);
  EXPECT_GT(scalar(out, "peak_force"), 0);
  EXPECT_GT(scalar(out, "broken_rods"), 0);
}

TEST(CharpyScenario, InflatedSpecimenAbsorbsEnergyAndClosesItsBooks) {
  // Table 14.3's second specimen: the random inflated packing, with its own rod modulus.
  const ScenarioOutput out = output(run_charpy("quick", {{"packing", std::string("inflated")}, {"rod_modulus", 11.2e10},
                                                         {"yield_strain", 0.00295}, {"max_strain", 0.09}}));
  EXPECT_GT(scalar(out, "absorbed_energy"), 0.1);
  EXPECT_NEAR(scalar(out, "absorbed_energy_book") / scalar(out, "absorbed_energy"), 1.0, 1e-6);
  EXPECT_LT(out.provenance.energy_balance_error, 0.01);
  std::printf("inflated quick: %lld particles, absorbed %.3f J\n", out.provenance.particles, scalar(out, "absorbed_energy"));
}

TEST(CharpyScenario, ParticlesTooLargeForTheNotchAreRefusedNamingBoth) {
  const auto r = run_charpy("quick", {{"particle_radius", 1.5e-3}});
  ASSERT_TRUE(!r.ok());
  const auto& e = r.error();
  EXPECT_EQ(e.kind, ScenarioError::Kind::kRefusedParameters);
  EXPECT_EQ(e.parameters, (std::vector<std::string>{"particle_radius", "notch_depth"}));
  EXPECT_EQ(e.message.rfind("particle_radius, notch_depth: particle_radius = 0.0015 is too large", 0), 0u) << e.message;
}

TEST(CharpyScenario, NotchDeeperThanHalfTheBarAndSpanWiderThanTheBarAreRefused) {
  const auto deep = run_charpy("quick", {{"notch_depth", 6e-3}});
  ASSERT_TRUE(!deep.ok());
  EXPECT_EQ(deep.error().parameters, (std::vector<std::string>{"notch_depth", "workpiece_height"}));
  const auto wide = run_charpy("quick", {{"span", 0.06}});
  ASSERT_TRUE(!wide.ok());
  EXPECT_EQ(wide.error().parameters, (std::vector<std::string>{"span", "workpiece_length"}));
}

}  // namespace
}  // namespace demcal::solver
