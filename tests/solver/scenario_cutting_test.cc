// The cutting scenarios: the steady-state cutting force grows with the depth of cut (Figs.
// 14.17 and 14.19, and Table 14.2's measurements), the rig refuses unbuildable tools and depths
// naming their parameters, and the elastic tool's tip is pulled into the workpiece by the
// cutting moment (section 14.3.2.7: b_e F_c > w_e F_p).
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "solver/scenarios/scenario_registry.h"

namespace demcal::solver {
namespace {

ScenarioResult run(const std::string& name, const ParameterSet& given) {
  auto scenario = ScenarioRegistry::builtin().find(name)->factory();
  auto resolved = resolve_parameters(*scenario, "quick", given);
  if (!resolved) return resolved.error();
  return scenario->run(resolved.value(), RunContext{});
}

double scalar(const ScenarioResult& r, const std::string& name) {
  if (!r.ok()) {
    ADD_FAILURE() << r.error().message;
    return 0;
  }
  for (const ScalarResult& s : r.value().scalars) {
    if (s.name == name) return s.value;
  }
  ADD_FAILURE() << "no scalar " << name;
  return 0;
}

TEST(CuttingScenario, CuttingForceGrowsWithDepthOfCut) {
  double previous = 0;
  for (double h : {0.2e-3, 0.3e-3, 0.4e-3}) {
    const auto r = run("cutting", {{"depth_of_cut", h}});
    const double fc = scalar(r, "cutting_force");
    std::printf("h = %.1f mm: cutting force %.0f N/m, passive %.0f N/m, chip compression %.2f, chip piece share %.2f\n",
                h * 1e3, fc, scalar(r, "passive_force"), scalar(r, "chip_compression"),
                scalar(r, "chip_largest_piece_share"));
    EXPECT_GT(fc, previous) << h;
    EXPECT_LT(r.value().provenance.energy_balance_error, 0.01);
    previous = fc;
    // The passive force split by face loses nothing, and the rake face's friction stays
    // within Coulomb's bound (the preset's friction 0.3).
    const double fp = scalar(r, "passive_force");
    EXPECT_NEAR(scalar(r, "rake_face_passive_force") + scalar(r, "edge_flank_passive_force"), fp, 1e-9 * std::abs(fc));
    EXPECT_GT(scalar(r, "rake_face_normal_force"), 0);
    EXPECT_LE(std::abs(scalar(r, "rake_face_friction_ratio")), 0.3 + 1e-12);
  }
}

TEST(CuttingScenario, ARandomPackingGivesForcesPerMetreOfItsBoxsWidth) {
  // The random packing has no lattice layers to count: its spheres stand for the box's
  // width (before: a division by a zero lattice constant, and NaN forces).
  const auto r = run("cutting", {{"packing", std::string("inflated")}});
  EXPECT_TRUE(std::isfinite(scalar(r, "cutting_force")));
  EXPECT_GT(scalar(r, "cutting_force"), 0);
  EXPECT_TRUE(std::isfinite(scalar(r, "passive_force")));
}

TEST(CuttingScenario, TheSliceFollowsTheRadiusSoALargerSphereRuns) {
  // 100 um spheres on the quick slice (0.34 mm wide, under the 2 lattice cells of 0.28 mm that
  // the contact cut-off needs): the period grows to 2 cells instead of refusing the point.
  const auto r = run("cutting", {{"particle_radius", 100e-6}});
  EXPECT_GT(scalar(r, "cutting_force"), 0);
}

TEST(CuttingScenario, AFrictionlessRakeFaceCarriesItsNormalPressureOnly) {
  // Without friction the rake face's load is its pressure along its normal (cos a, 0, sin a):
  // its share of the passive force is -sin(a) times that pressure, a = the 8 degree rake.
  const auto r = run("cutting", {{"friction", 0.0}, {"depth_of_cut", 0.3e-3}});
  EXPECT_EQ(scalar(r, "rake_face_friction_force"), 0.0);
  EXPECT_NEAR(scalar(r, "rake_face_passive_force") / scalar(r, "rake_face_normal_force"),
              -std::sin(8.0 * std::numbers::pi / 180), 1e-9);
}

TEST(CuttingScenario, PlasticWorkHeatsTheChipMoreThanTheDeepMaterial) {
  const auto r = run("cutting", {});
  EXPECT_GT(scalar(r, "max_temperature_rise"), 0);
  EXPECT_GT(scalar(r, "temperature_rise_40um"), scalar(r, "temperature_rise_1000um"));
}

TEST(CuttingScenario, UnbuildableToolsAndDepthsAreRefusedNamingTheParameters) {
  const auto deep = run("cutting", {{"depth_of_cut", 2e-3}});
  ASSERT_TRUE(!deep.ok());
  EXPECT_EQ(deep.error().parameters, (std::vector<std::string>{"depth_of_cut", "workpiece_height"}));
  const auto flat = run("cutting", {{"rake_angle", 90.0}});
  ASSERT_TRUE(!flat.ok());
  EXPECT_EQ(flat.error().parameters, std::vector<std::string>{"rake_angle"});
  const auto blunt = run("cutting", {{"rake_angle", 60.0}, {"clearance_angle", 30.0}});
  ASSERT_TRUE(!blunt.ok());
  EXPECT_EQ(blunt.error().parameters, (std::vector<std::string>{"rake_angle", "clearance_angle"}));
  // One lattice cell (0.17 mm of 0.06 mm spheres) would be a period shorter than twice the
  // contact cut-off (a sphere would meet its own image): the period takes the 2 cells it needs.
  EXPECT_FALSE(!(run("cutting", {{"workpiece_width", 0.17e-3}, {"end_time", 1e-7}})).ok());
  // With free sides the same slice is buildable.
  EXPECT_FALSE(!(run("cutting", {{"workpiece_width", 0.17e-3}, {"periodic_sides", 0.0}, {"end_time", 1e-7}})).ok());
}

// The depth of cut against tool travel, read off the scenario's depth_of_cut series at the
// first sample at or beyond `travel`.
double depth_at(const ScenarioResult& r, double travel) {
  if (!r.ok()) return 0;
  for (const SeriesResult& s : r.value().series) {
    if (s.name != "depth_of_cut") continue;
    for (std::size_t k = 0; k < s.values[0].size(); ++k) {
      if (s.values[0][k] >= travel) return s.values[1][k];
    }
  }
  ADD_FAILURE() << "no depth_of_cut sample at " << travel;
  return 0;
}

TEST(CuttingElasticToolScenario, DepthOfCutGrowsWithFeedAsInFig1423) {
  // Section 14.3.2.7's set-up (rod_modulus 5.9e10, initial depth 0.4 mm, 4 mm workpiece): the
  // cutting moment pulls the tip in, and the deeper cut pulls harder, so the depth keeps
  // growing with feed (cutting_elastic_tool.h gives the gain of that feedback).
  const auto r = run("cutting_elastic_tool", {});
  EXPECT_LT(r.value().provenance.energy_balance_error, 0.01);
  const double d1 = depth_at(r, 1e-3), d2 = depth_at(r, 2e-3), d25 = depth_at(r, 2.5e-3);
  std::printf("depth of cut at 1 / 2 / 2.5 mm of travel: %.4f / %.4f / %.4f mm, tip drop %.4f mm\n", d1 * 1e3,
              d2 * 1e3, d25 * 1e3, scalar(r, "tool_tip_drop") * 1e3);
  EXPECT_GT(d1, 0.4e-3);
  EXPECT_GT(d2 - d1, 0.02e-3);
  EXPECT_GT(d25, d2);
  EXPECT_GT(scalar(r, "cutting_force"), 0);
  // A support 100 times stiffer (10 times the frequency) lets the tip drop far less.
  const auto stiff = run("cutting_elastic_tool", {{"support_frequency", 1.2e4}});
  EXPECT_LT(scalar(stiff, "tool_tip_drop"), 0.1 * scalar(r, "tool_tip_drop"));
}

}  // namespace
}  // namespace demcal::solver
