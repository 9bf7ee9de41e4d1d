// The runner's one place where a point's values change hands between studies/, solver/ and db/.
#include "runner/point_translation.h"

#include <gtest/gtest.h>

#include "solver/scenarios/scenario_registry.h"
#include "studies/point.h"

namespace demcal::runner {
namespace {

TEST(PointTranslation, ParametersCrossBetweenStudyAndSolverValuesUnchanged) {
  const studies::ParamMap study{{"particle_radius", 4e-5}, {"packing", std::string("fcc")}};
  const solver::ParameterSet solver_set = to_solver_parameters(study);
  EXPECT_EQ(std::get<double>(solver_set.at("particle_radius")), 4e-5);
  EXPECT_EQ(std::get<std::string>(solver_set.at("packing")), "fcc");
  EXPECT_EQ(to_study_parameters(solver_set), study);
}

TEST(PointTranslation, StoredParametersAreTheCanonicalJsonOfEveryResolvedValueAndItsHash) {
  const solver::ScenarioEntry* entry = solver::ScenarioRegistry::builtin().find("cutting");
  ASSERT_NE(entry, nullptr);
  studies::Point point;
  point.scenario = "cutting";
  point.preset = "quick";
  point.parameters = {{"rake_angle", 10.0}};
  const auto scenario = entry->factory();
  auto resolved = resolve_point(*scenario, point);
  ASSERT_TRUE(resolved.ok());
  const auto& set = resolved.value();
  EXPECT_EQ(set.size(), scenario->parameters().size()) << "every declared parameter resolved";
  EXPECT_EQ(std::get<double>(set.at("rake_angle")), 10.0);

  const StoredParameters stored = stored_parameters(*entry, "cutting", set);
  const studies::ParamMap full = to_study_parameters(set);
  EXPECT_EQ(stored.parameters_json, studies::canonical_json(full));
  EXPECT_EQ(stored.config_hash, studies::config_hash(studies::canonical_config("cutting", std::nullopt, full),
                                                     cache_version(*entry)));
  // Read back from the row, the stored form gives the same values.
  solver::ParameterSet back;
  std::string error;
  ASSERT_TRUE(parse_parameters_json(stored.parameters_json, &back, &error)) << error;
  EXPECT_EQ(back, set);
}

TEST(PointTranslation, AnOutOfRangeValueIsTheScenariosRefusal) {
  const auto scenario = solver::ScenarioRegistry::builtin().find("cutting")->factory();
  studies::Point point;
  point.scenario = "cutting";
  point.parameters = {{"particle_radius", -1.0}};
  auto resolved = resolve_point(*scenario, point);
  ASSERT_TRUE(!resolved.ok());
  EXPECT_NE(resolved.error().message.find("particle_radius"), std::string::npos);
}

TEST(PointTranslation, ARunsOutputBecomesTheStoresRows) {
  const std::vector<db::ResultValue> results = to_db_results({{"cutting_force", 12.5, "N/m"}});
  ASSERT_EQ(results.size(), 1u);
  EXPECT_EQ(results[0].name, "cutting_force");
  EXPECT_EQ(results[0].value, 12.5);
  EXPECT_EQ(results[0].unit, "N/m");

  solver::SeriesResult series{"forces", {"time", "force_x"}, {"s"}, {{0.0, 1.0}, {2.0, 3.0}}};
  const std::vector<db::Series> stored = to_db_series({series});
  ASSERT_EQ(stored.size(), 1u);
  ASSERT_EQ(stored[0].columns.size(), 2u);
  EXPECT_EQ(stored[0].columns[0].unit, "s");
  EXPECT_EQ(stored[0].columns[1].unit, "") << "a column without a unit is stored without one";
  EXPECT_EQ(stored[0].columns[1].values, (std::vector<double>{2.0, 3.0}));

  solver::ScenarioProvenance p;
  p.particles = 532;
  p.wall_time = 0;  // the scenario did not measure: the runner's measure is kept
  const db::Provenance d = to_db_provenance(p, "{}", 1.5, "node-7");
  EXPECT_EQ(d.particle_count, 532);
  EXPECT_EQ(d.wall_time_s, 1.5);
  EXPECT_EQ(d.host, "node-7");
  EXPECT_EQ(d.solver_settings_json, "{}");
}

}  // namespace
}  // namespace demcal::runner
