// Verification 8: a bad parameter is refused before the run, naming the parameter and the rule.
#include "solver/simulation_options.h"

#include <gtest/gtest.h>

#include "solver/packing_fcc.h"
#include "solver/simulation.h"

namespace demcal::solver {
namespace {

Particles small_block() {
  Particles p;
  add_fcc_block(p, {.radius = 0.4e-3, .size_x = 2e-3, .size_y = 2e-3, .size_z = 2e-3});
  return p;
}

ParameterError refused(Particles p, const SimulationOptions& o) {
  auto created = Simulation::create(std::move(p), o);
  EXPECT_FALSE(created.ok());
  return created ? ParameterError{} : std::move(created).error();
}

TEST(SimulationOptions, DefaultsAreValid) { EXPECT_FALSE(validate(SimulationOptions{}).has_value()); }

TEST(SimulationOptions, MaxStrainBelowYieldStrainIsRefusedNamingBoth) {
  SimulationOptions o;
  o.rods.max_strain = 0.002;
  const ParameterError e = refused(small_block(), o);
  EXPECT_EQ(e.message(), "max_strain, yield_strain: max_strain = 0.002 must exceed yield_strain = 0.00285");
}

TEST(SimulationOptions, SphereRotationNoneRefusesBeamBondsAndRollingResistance) {
  SimulationOptions o;
  o.sphere_rotation = false;
  o.rods.bond_model = BondModel::kBeam;
  auto e = validate(o);
  ASSERT_TRUE(e.has_value());
  EXPECT_EQ(e->names, (std::vector<std::string>{"sphere_rotation", "bond_model"}));
  o.rods.bond_model = BondModel::kRod;
  o.contact.sphere_rolling_friction = 0.1;
  e = validate(o);
  ASSERT_TRUE(e.has_value());
  EXPECT_EQ(e->names, (std::vector<std::string>{"sphere_rotation", "sphere_rolling_friction"}));
  o.contact.sphere_rolling_friction = 0;
  EXPECT_FALSE(validate(o).has_value());
}

TEST(SimulationOptions, ZeroDensityIsRefused) {
  SimulationOptions o;
  o.material.density = 0;
  EXPECT_EQ(refused(small_block(), o).message(), "density: density = 0: must be positive");
}

TEST(SimulationOptions, NegativeRadiusIsRefusedWithTheParticle) {
  Particles p = small_block();
  p.radius[3] = -1e-4;
  EXPECT_EQ(refused(std::move(p), SimulationOptions{}).message(),
            "radius: radius = -0.0001 of particle 3: must be positive");
}

TEST(SimulationOptions, HandSetTimeStepAboveStableLimitIsRefused) {
  SimulationOptions o;
  o.time_step = 1e-3;
  const ParameterError e = refused(small_block(), o);
  ASSERT_EQ(e.names.size(), 1u);
  EXPECT_EQ(e.names[0], "time_step");
  EXPECT_NE(e.rule.find("time_step = 0.001: above the stable limit"), std::string::npos) << e.rule;
}

TEST(SimulationOptions, EachRuleNamesItsParameter) {
  struct Case {
    const char* name;
    void (*spoil)(SimulationOptions&);
  };
  const Case cases[] = {
      {"rod_modulus", [](SimulationOptions& o) { o.rods.rod_modulus = -1; }},
      {"yield_strain", [](SimulationOptions& o) { o.rods.yield_strain = 0; }},
      {"hardening_ratio", [](SimulationOptions& o) { o.rods.hardening_ratio = 1; }},
      {"rod_damping", [](SimulationOptions& o) { o.rods.rod_damping = -0.1; }},
      {"restitution", [](SimulationOptions& o) { o.contact.restitution = 0; }},
      {"poisson_ratio", [](SimulationOptions& o) { o.contact.poisson_ratio = 0.5; }},
      {"friction", [](SimulationOptions& o) { o.contact.friction = -1; }},
      {"taylor_quinney", [](SimulationOptions& o) { o.heat.taylor_quinney = 1.5; }},
      {"packing_fraction", [](SimulationOptions& o) { o.packing_fraction = 1.2; }},
      {"conductivity", [](SimulationOptions& o) { o.material.conductivity = std::nan(""); }},
      {"threads", [](SimulationOptions& o) { o.threads = 0; }},
      {"balance_interval", [](SimulationOptions& o) { o.balance_interval = 0; }},
  };
  for (const Case& c : cases) {
    SimulationOptions o;
    c.spoil(o);
    const auto e = validate(o);
    ASSERT_TRUE(e.has_value()) << c.name;
    ASSERT_FALSE(e->names.empty());
    EXPECT_EQ(e->names[0], c.name);
    EXPECT_EQ(e->rule.rfind(c.name, 0), 0u) << e->rule;
  }
}

}  // namespace
}  // namespace demcal::solver
