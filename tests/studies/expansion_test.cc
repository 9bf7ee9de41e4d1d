#include "studies/expansion.h"

#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "studies/study_parser.h"
#include "studies/test_catalog.h"

namespace demcal::studies {
namespace {

Study study(const std::string& text) {
  static const Catalog catalog = testing::test_catalog();
  Result<Study> r = parse_study(text, "e.json", catalog);
  EXPECT_TRUE(r.ok()) << (r.ok() ? "" : r.error().message());
  return r.ok() ? std::move(r).value() : Study{};
}

double num(const Point& p, const std::string& name) { return std::get<double>(p.parameters.at(name)); }

TEST(Expansion, GridIsTheCartesianProductWithTheLastAxisFastest) {
  const Study s = study(R"({"name": "g", "scenario": "cutting", "preset": "quick", "parameters": {"friction": 0.2},
      "sweep": {"grid": {"depth_of_cut": ["0.1 mm", "0.2 mm"], "rake_angle": [0, 8, 16]}}})");
  const std::vector<Point> points = expand(s);
  ASSERT_EQ(points.size(), 6u);
  ASSERT_EQ(count_points(s), 6u);
  const double expected[6][2] = {{1e-4, 0}, {1e-4, 8}, {1e-4, 16}, {2e-4, 0}, {2e-4, 8}, {2e-4, 16}};
  for (std::size_t i = 0; i < 6; ++i) {
    EXPECT_EQ(points[i].index, i);
    EXPECT_EQ(points[i].scenario, "cutting");
    EXPECT_EQ(points[i].preset.value_or(""), "quick");
    EXPECT_EQ(num(points[i], "depth_of_cut"), expected[i][0]);
    EXPECT_EQ(num(points[i], "rake_angle"), expected[i][1]);
    EXPECT_EQ(num(points[i], "friction"), 0.2);  // fixed values travel with every point
    EXPECT_EQ(points[i].parameters.size(), 3u);   // only what the study sets: no defaults
  }
}

TEST(Expansion, SweptValueOverridesTheFixedOne) {
  const Study s = study(R"({"name": "o", "scenario": "charpy", "parameters": {"rod_modulus": 5.31e10},
      "sweep": {"grid": {"rod_modulus": [4e10, 6e10]}}})");
  const auto points = expand(s);
  ASSERT_EQ(points.size(), 2u);
  EXPECT_EQ(num(points[0], "rod_modulus"), 4e10);
  EXPECT_EQ(num(points[1], "rod_modulus"), 6e10);
}

TEST(Expansion, ZipTakesListsTogether) {
  const Study s = study(R"({"name": "z", "scenario": "charpy",
      "sweep": {"zip": {"packing": ["fcc", "inflated"], "rod_modulus": ["53.1 GPa", "112 GPa"]}}})");
  const auto points = expand(s);
  ASSERT_EQ(points.size(), 2u);
  EXPECT_EQ(std::get<std::string>(points[1].parameters.at("packing")), "inflated");
  EXPECT_EQ(num(points[1], "rod_modulus"), 1.12e11);
}

TEST(Expansion, LhsPointsStayInsideTheirRangesAndStratify) {
  const Study s = study(R"({"name": "l", "scenario": "cutting", "sweep": {"lhs": {"samples": 50, "seed": 4,
      "ranges": {"rod_modulus": {"low": "10 GPa", "high": "1000 GPa", "scale": "log"}, "rake_angle": [0, 10]}}}})");
  const auto points = expand(s);
  ASSERT_EQ(points.size(), 50u);
  std::set<int> decades_cells, rake_cells;
  for (const Point& p : points) {
    const double e = num(p, "rod_modulus");
    const double r = num(p, "rake_angle");
    ASSERT_GE(e, 1e10);
    ASSERT_LE(e, 1e12);
    ASSERT_GE(r, 0.0);
    ASSERT_LE(r, 10.0);
    // log scale: the strata are equal in log10(E) between 10 and 12
    decades_cells.insert(static_cast<int>((std::log10(e) - 10.0) / 2.0 * 50.0));
    rake_cells.insert(static_cast<int>(r / 10.0 * 50.0));
  }
  EXPECT_EQ(decades_cells.size(), 50u);
  EXPECT_EQ(rake_cells.size(), 50u);
  EXPECT_EQ(expand(s)[17].parameters, points[17].parameters);  // deterministic
}

TEST(Expansion, SobolMapsTheUnitSequenceIntoTheRanges) {
  const Study s = study(R"({"name": "s", "scenario": "charpy", "sweep": {"sobol": {"samples": 4,
      "ranges": {"max_strain": [0.04, 0.12], "hardening_ratio": [0, 0.1]}}}})");
  const auto points = expand(s);
  ASSERT_EQ(points.size(), 4u);
  // Unit points (0,0), (.5,.5), (.75,.25), (.25,.75).
  EXPECT_DOUBLE_EQ(num(points[0], "max_strain"), 0.04);
  EXPECT_DOUBLE_EQ(num(points[1], "max_strain"), 0.08);
  EXPECT_DOUBLE_EQ(num(points[2], "max_strain"), 0.10);
  EXPECT_DOUBLE_EQ(num(points[2], "hardening_ratio"), 0.025);
  EXPECT_DOUBLE_EQ(num(points[3], "hardening_ratio"), 0.075);
}

TEST(Expansion, IntegerRangesAreRounded) {
  const Study s = study(R"({"name": "i", "scenario": "charpy", "sweep": {"lhs": {"samples": 20, "seed": 1,
      "ranges": {"seed": [1, 1000]}}}})");
  for (const Point& p : expand(s)) EXPECT_EQ(num(p, "seed"), std::round(num(p, "seed")));
}

TEST(Expansion, OneAtATimeIsBaseThenEachParameterAlone) {
  const Study s = study(R"({"name": "o", "scenario": "cutting", "parameters": {"rake_angle": 8, "max_strain": 0.1},
      "sweep": {"one_at_a_time": {"vary": {"max_strain": {"step": 0.02, "steps": 1},
                                           "rake_angle": {"values": [0, 16]}}}}})");
  const auto points = expand(s);
  ASSERT_EQ(points.size(), 5u);
  const double expected[5][2] = {{0.1, 8}, {0.08, 8}, {0.12, 8}, {0.1, 0}, {0.1, 16}};
  for (std::size_t i = 0; i < 5; ++i) {
    EXPECT_DOUBLE_EQ(num(points[i], "max_strain"), expected[i][0]) << i;
    EXPECT_EQ(num(points[i], "rake_angle"), expected[i][1]) << i;
  }
}

TEST(Expansion, BlocksCombineFirstSlowestAndRepeatIsInnermost) {
  const Study s = study(R"({"name": "b", "scenario": "charpy", "repeat": {"seeds": [1, 2]},
      "sweep": [{"grid": {"max_strain": [0.07, 0.09]}}, {"zip": {"rod_modulus": [4e10, 6e10]}}]})");
  const auto points = expand(s);
  ASSERT_EQ(points.size(), 8u);
  EXPECT_EQ(count_points(s), 8u);
  const double expected[8][3] = {{0.07, 4e10, 1}, {0.07, 4e10, 2}, {0.07, 6e10, 1}, {0.07, 6e10, 2},
                                 {0.09, 4e10, 1}, {0.09, 4e10, 2}, {0.09, 6e10, 1}, {0.09, 6e10, 2}};
  for (std::size_t i = 0; i < 8; ++i) {
    EXPECT_EQ(num(points[i], "max_strain"), expected[i][0]);
    EXPECT_EQ(num(points[i], "rod_modulus"), expected[i][1]);
    EXPECT_EQ(num(points[i], "seed"), expected[i][2]);
  }
}

TEST(Expansion, SamePointReachedByTwoStudiesHasTheSameHash) {
  const Study a = study(R"({"name": "a", "scenario": "charpy", "preset": "quick",
      "parameters": {"particle_radius": "0.4 mm"}, "sweep": {"grid": {"max_strain": [0.07, 0.08]}}})");
  const Study b = study(R"({"name": "b", "scenario": "charpy", "preset": "quick",
      "sweep": {"zip": {"max_strain": [0.08, 0.09], "particle_radius": [4e-4, 4e-4]}}})");
  const auto pa = expand(a);
  const auto pb = expand(b);
  EXPECT_EQ(config_hash(pa[1], "v1"), config_hash(pb[0], "v1"));
  EXPECT_NE(config_hash(pa[0], "v1"), config_hash(pb[0], "v1"));
}

TEST(Expansion, NoSweepIsOnePointAndCalibrationIsNone) {
  const Study one = study(R"({"name": "one", "scenario": "charpy", "parameters": {"max_strain": 0.08}})");
  ASSERT_EQ(expand(one).size(), 1u);
  EXPECT_EQ(num(expand(one)[0], "max_strain"), 0.08);
  const Study cal = study(R"({"name": "c", "scenario": "charpy", "calibrate": {
      "free": {"max_strain": {"min": 0.03, "max": 0.2}},
      "targets": [{"quantity": "absorbed_energy", "value": 6.99, "sigma": 0.07}], "algorithm": "LN_BOBYQA"}})");
  EXPECT_TRUE(expand(cal).empty());
  EXPECT_EQ(count_points(cal), 0u);
}

TEST(CalibrationExperiments, DerivedTargetsReadEachResultFromTheExperimentTheyName) {
  // F_p/F_c at the thin depth and F_c(thick)/F_c(thin): two experiments, not four; the first
  // target's own experiment (depth 0.15 mm by its parameters) is the named "thin" one.
  const Study s = study(R"({"name": "c", "scenario": "cutting", "preset": "quick",
    "calibrate": {"free": {"friction": {"min": 0.1, "max": 1.0}},
      "experiments": {"thin": {"parameters": {"depth_of_cut": "0.15 mm"}},
                      "thick": {"parameters": {"depth_of_cut": "0.3 mm"}}},
      "targets": [{"quantity": "passive_force / cutting_force", "value": 0.66, "sigma": 0.05,
                   "parameters": {"depth_of_cut": "0.15 mm"}},
                  {"quantity": "cutting_force@thick / cutting_force@thin", "value": 1.66, "sigma": 0.12}],
      "algorithm": "LN_BOBYQA"}})");
  const auto experiments = calibration_experiments(s, {0.5});
  ASSERT_EQ(experiments.size(), 2u);
  EXPECT_EQ(num(experiments[0].point, "depth_of_cut"), 1.5e-4);
  EXPECT_EQ(num(experiments[1].point, "depth_of_cut"), 3e-4);
  EXPECT_EQ(num(experiments[1].point, "friction"), 0.5);
  EXPECT_EQ(experiments[0].targets, (std::vector<std::size_t>{0, 1}));
  EXPECT_EQ(experiments[1].targets, (std::vector<std::size_t>{1}));
  EXPECT_EQ(experiments[0].reads, (std::vector<TargetRead>{{0, 0}, {0, 1}, {1, 1}}));
  EXPECT_EQ(experiments[1].reads, (std::vector<TargetRead>{{1, 0}}));
}

TEST(CalibrationExperiments, TargetsOfOneConfigurationShareARun) {
  const Study s = study(R"({"name": "c", "scenario": "charpy", "preset": "quick", "parameters": {"density": 2700},
    "calibrate": {"free": {"max_strain": {"min": 0.03, "max": 0.2}, "rod_modulus": {"min": 1e10, "max": 2e11}},
      "targets": [
        {"quantity": "absorbed_energy", "value": 6.99, "sigma": 0.07},
        {"scenario": "cutting", "quantity": "cutting_force", "value": 2.25e5, "sigma": 2.5e4,
         "parameters": {"depth_of_cut": "0.2 mm"}},
        {"quantity": "peak_force", "value": 1e4, "weight": 1e-8},
        {"scenario": "cutting", "quantity": "cutting_force", "value": 3.0e5, "sigma": 3e4,
         "parameters": {"depth_of_cut": "0.3 mm"}}],
      "algorithm": "LN_BOBYQA"}})");
  const auto experiments = calibration_experiments(s, {0.08, 5.31e10});
  ASSERT_EQ(experiments.size(), 3u);
  EXPECT_EQ(experiments[0].point.scenario, "charpy");
  EXPECT_EQ(experiments[0].targets, (std::vector<std::size_t>{0, 2}));
  EXPECT_EQ(experiments[1].targets, (std::vector<std::size_t>{1}));
  EXPECT_EQ(experiments[2].targets, (std::vector<std::size_t>{3}));
  const Point& cut = experiments[1].point;
  EXPECT_EQ(cut.scenario, "cutting");
  EXPECT_EQ(cut.preset.value_or(""), "quick");
  EXPECT_EQ(cut.index, 1u);
  EXPECT_EQ(num(cut, "depth_of_cut"), 2e-4);
  EXPECT_EQ(num(cut, "density"), 2700.0);
  EXPECT_EQ(num(cut, "max_strain"), 0.08);
  EXPECT_EQ(num(cut, "rod_modulus"), 5.31e10);
  EXPECT_EQ(num(experiments[2].point, "depth_of_cut"), 3e-4);
}

}  // namespace
}  // namespace demcal::studies
