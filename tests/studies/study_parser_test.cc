#include "studies/study_parser.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>

#include "studies/test_catalog.h"

namespace demcal::studies {
namespace {

Result<Study> parse(const std::string& text) {
  static const Catalog catalog = testing::test_catalog();
  return parse_study(text, "s.json", catalog);
}

Study ok(const std::string& text) {
  Result<Study> r = parse(text);
  EXPECT_TRUE(r.ok()) << (r.ok() ? "" : r.error().message());
  return r.ok() ? std::move(r).value() : Study{};
}

std::string refusal(const std::string& text) {
  Result<Study> r = parse(text);
  EXPECT_FALSE(r.ok()) << "accepted: " << text;
  return r.ok() ? "" : r.error().message();
}

TEST(StudyParser, ReadsTheIssuesExample) {
  // Verbatim from issue 5: rod_modulus is fixed and swept; the sweep's values win.
  const Study s = ok(R"({
    "name": "charpy-max-strain",
    "scenario": "charpy",
    "parameters": { "particle_radius": 4e-4, "rod_modulus": 5.31e10, "yield_strain": 0.00285, "density": 2700 },
    "sweep": { "grid": { "max_strain": [0.07, 0.08, 0.09], "rod_modulus": { "from": 4e10, "to": 6e10, "steps": 3 } } }
  })");
  EXPECT_EQ(s.name, "charpy-max-strain");
  EXPECT_EQ(s.scenario, "charpy");
  EXPECT_FALSE(s.preset);
  EXPECT_EQ(std::get<double>(s.parameters.at("particle_radius")), 4e-4);
  ASSERT_EQ(s.sweep.size(), 1u);
  const auto& grid = std::get<GridBlock>(s.sweep[0]);
  ASSERT_EQ(grid.axes.size(), 2u);
  EXPECT_EQ(grid.axes[0].name, "max_strain");  // file order, not sorted
  EXPECT_EQ(grid.axes[1].name, "rod_modulus");
  EXPECT_EQ(grid.axes[1].values, (std::vector<ParamValue>{4e10, 5e10, 6e10}));
  EXPECT_EQ(s.point_count, 9u);
}

TEST(StudyParser, UnitStringsConvertToTheDeclaredUnit) {
  const Study s = ok(R"js({"name": "u", "scenario": "cutting", "parameters": {
      "depth_of_cut": "0.2 mm", "rake_angle": "8 deg", "rod_modulus": "53.1 GPa",
      "cutting_speed": "100 m/min", "taylor_quinney": "40 %", "heat_capacity": "0.9 kJ/(kg K)" }})js");
  EXPECT_EQ(std::get<double>(s.parameters.at("depth_of_cut")), 2e-4);
  EXPECT_EQ(std::get<double>(s.parameters.at("rake_angle")), 8.0);
  EXPECT_EQ(std::get<double>(s.parameters.at("rod_modulus")), 5.31e10);
  EXPECT_EQ(std::get<double>(s.parameters.at("cutting_speed")), 100.0 / 60.0);
  EXPECT_EQ(std::get<double>(s.parameters.at("taylor_quinney")), 0.4);
  EXPECT_EQ(std::get<double>(s.parameters.at("heat_capacity")), 900.0);
  EXPECT_EQ(s.point_count, 1u);  // no sweep: the one point of its parameters
}

TEST(StudyParser, LogGridIsGeometricWithExactEnds) {
  const Study s = ok(R"({"name": "g", "scenario": "charpy",
      "sweep": {"grid": {"rod_modulus": {"from": "1 GPa", "to": "100 GPa", "steps": 3, "scale": "log"}}}})");
  const auto& v = std::get<GridBlock>(s.sweep[0]).axes[0].values;
  ASSERT_EQ(v.size(), 3u);
  EXPECT_EQ(std::get<double>(v[0]), 1e9);
  EXPECT_NEAR(std::get<double>(v[1]), 1e10, 1e10 * 1e-14);
  EXPECT_EQ(std::get<double>(v[2]), 1e11);
}

TEST(StudyParser, LinearGridStepsAreTheDecimalsAUserWouldWrite) {
  // 0.1 to 0.4 mm in 7 steps: 0.1, 0.15, ..., 0.4 mm as the doubles of those decimals, not
  // 0.30000000000000003 mm (one ulp off the 0.3 mm of a hand-written point and its cache entry).
  const Study s = ok(R"({"name": "g", "scenario": "cutting",
      "sweep": {"grid": {"depth_of_cut": {"from": "0.1 mm", "to": "0.4 mm", "steps": 7}}}})");
  const auto& v = std::get<GridBlock>(s.sweep[0]).axes[0].values;
  const std::vector<double> expected{0.1e-3, 0.15e-3, 0.2e-3, 0.25e-3, 0.3e-3, 0.35e-3, 0.4e-3};
  ASSERT_EQ(v.size(), expected.size());
  for (std::size_t i = 0; i < v.size(); ++i) EXPECT_EQ(std::get<double>(v[i]), expected[i]) << i;
}

TEST(StudyParser, ChoiceParametersTakeTheirNames) {
  const Study s = ok(R"({"name": "c", "scenario": "charpy", "sweep": {"grid": {"packing": ["fcc", "inflated"]}}})");
  EXPECT_EQ(std::get<GridBlock>(s.sweep[0]).axes[0].values,
            (std::vector<ParamValue>{std::string("fcc"), std::string("inflated")}));
}

TEST(StudyParser, ListOfBlocksIsTheirProduct) {
  const Study s = ok(R"({"name": "p", "scenario": "cutting", "sweep": [
      {"zip": {"depth_of_cut": ["0.1 mm", "0.2 mm"], "rake_angle": [0, 8]}},
      {"lhs": {"samples": 5, "seed": 3, "ranges": {"max_strain": [0.05, 0.1]}}},
      {"sobol": {"samples": 4, "ranges": {"taylor_quinney": [0.3, 0.9]}}} ]})");
  EXPECT_EQ(s.sweep.size(), 3u);
  EXPECT_EQ(s.point_count, 2u * 5u * 4u);
}

TEST(StudyParser, OneAtATimeTakesItsBaseFromParameters) {
  const Study s = ok(R"({"name": "o", "scenario": "cutting", "parameters": {"rake_angle": 8},
      "sweep": {"one_at_a_time": {"base": {"max_strain": 0.08},
        "vary": {"max_strain": {"step": 0.01, "steps": 2}, "rake_angle": {"offsets": ["-4 deg", "4 deg"]}}}}})");
  const auto& o = std::get<OneAtATimeBlock>(s.sweep[0]);
  EXPECT_EQ(std::get<double>(o.base.at("rake_angle")), 8.0);
  EXPECT_EQ(std::get<double>(o.base.at("max_strain")), 0.08);
  ASSERT_EQ(o.vary.size(), 2u);
  EXPECT_EQ(o.vary[0].values.size(), 4u);  // base - 2 step, base - step, base + step, base + 2 step
  EXPECT_DOUBLE_EQ(std::get<double>(o.vary[0].values[0]), 0.06);
  EXPECT_DOUBLE_EQ(std::get<double>(o.vary[0].values[3]), 0.10);
  EXPECT_EQ(o.vary[1].values, (std::vector<ParamValue>{4.0, 12.0}));
  EXPECT_EQ(s.point_count, 1u + 4u + 2u);
}

TEST(StudyParser, RepeatCountsUpFromTheStudysSeed) {
  const Study s = ok(R"({"name": "r", "scenario": "charpy", "parameters": {"seed": 10}, "repeat": 3,
      "sweep": {"grid": {"max_strain": [0.07, 0.08]}}})");
  EXPECT_EQ(s.repeat_seeds, (std::vector<std::int64_t>{10, 11, 12}));
  EXPECT_EQ(s.point_count, 6u);
  const Study t = ok(R"({"name": "r", "scenario": "charpy", "repeat": {"seeds": [5, 9]}})");
  EXPECT_EQ(t.repeat_seeds, (std::vector<std::int64_t>{5, 9}));
  EXPECT_EQ(t.point_count, 2u);
}

TEST(StudyParser, LimitsMayRaiseThePointLimit) {
  const std::string grid = R"("sweep": {"grid": {"max_strain": {"from": 0.01, "to": 0.4, "steps": 400},
      "rod_modulus": {"from": 1e9, "to": 1e11, "steps": 300}}})";
  EXPECT_EQ(refusal(R"({"name": "l", "scenario": "charpy", )" + grid + "}"),
            "s.json: sweep: expands to 120000 points, more than the limit 100000 (raise limits.max_points to allow it)");
  const Study s = ok(R"({"name": "l", "scenario": "charpy", "limits": {"max_points": 200000}, )" + grid + "}");
  EXPECT_EQ(s.point_count, 120000u);
}

TEST(StudyParser, HugeProductsAreRefusedWithoutOverflow) {
  // 1000^7 = 1e21 points: more than a 64-bit count holds.
  std::string axes;
  for (const char* name : {"max_strain", "yield_strain", "hardening_ratio", "friction", "taylor_quinney",
                           "rod_damping", "time_step_safety"}) {
    if (!axes.empty()) axes += ",";
    axes += std::string("\"") + name + R"(": {"from": 0.02, "to": 0.04, "steps": 1000})";
  }
  // (limits.max_points at its ceiling, kMaxPointsCeiling: the highest a study may set.)
  const std::string msg = refusal(R"({"name": "h", "scenario": "charpy", "limits": {"max_points": 1000000},
      "sweep": {"grid": {)" + axes + "}}}");
  EXPECT_EQ(msg, "s.json: sweep: expands to more than 18446744073709551615 points, more than the limit "
                 "1000000 (raise limits.max_points to allow it)");
}

TEST(StudyParser, CalibrateBlockIsReadWithDefaults) {
  const Study s = ok(R"({"name": "c", "scenario": "charpy", "preset": "quick", "parameters": {"particle_radius": 8e-4},
    "calibrate": {
      "free": {"max_strain": {"min": 0.03, "max": 0.2, "start": 0.08},
               "rod_modulus": {"min": "10 GPa", "max": "1000 GPa", "scale": "log"}},
      "targets": [{"quantity": "absorbed_energy", "value": 6.99, "sigma": 0.07},
                  {"scenario": "cutting", "quantity": "cutting_force", "value": "225 N/mm", "weight": 2,
                   "parameters": {"depth_of_cut": "0.2 mm"}}],
      "algorithm": "G_MLSL_LDS", "local_algorithm": "LN_SBPLX", "max_time": "2 h", "seed": 7 }})");
  ASSERT_TRUE(s.calibrate);
  const Calibration& c = *s.calibrate;
  ASSERT_EQ(c.free.size(), 2u);
  EXPECT_EQ(c.free[0].name, "max_strain");
  EXPECT_EQ(c.free[1].scale, Scale::Log);
  EXPECT_NEAR(c.free[1].start, 1e11, 1e-3);  // geometric middle of the log range
  ASSERT_EQ(c.targets.size(), 2u);
  EXPECT_DOUBLE_EQ(c.targets[0].residual_weight(), 1.0 / (0.07 * 0.07));
  EXPECT_EQ(c.targets[0].scenario, "charpy");
  EXPECT_EQ(c.targets[1].scenario, "cutting");
  EXPECT_EQ(c.targets[1].value, 225000.0);  // N/mm to the declared N/m
  EXPECT_EQ(c.targets[1].unit, "N/m");
  EXPECT_EQ(c.targets[1].preset.value_or(""), "quick");  // the study's preset
  EXPECT_EQ(c.targets[1].residual_weight(), 2.0);
  EXPECT_EQ(c.algorithm, "G_MLSL_LDS");
  EXPECT_EQ(c.local_algorithm.value_or(""), "LN_SBPLX");
  EXPECT_EQ(c.max_evaluations, 100);
  EXPECT_EQ(c.max_time.value_or(0), 7200.0);
  EXPECT_EQ(c.seed, 7u);
  EXPECT_EQ(s.point_count, 0u);
}

// Issue 20: Table 14.2's width of cut is unknown, so its forces enter a calibration as ratios
// (F_p/F_c, one depth's F_c over another's), and its replicate rows as one target each.
TEST(StudyParser, DerivedTargetsReadResultsOfTheirOwnAndOfNamedExperiments) {
  const Study s = ok(R"({"name": "c", "scenario": "cutting", "preset": "quick",
    "calibrate": {
      "free": {"friction": {"min": 0.1, "max": 1.0}},
      "experiments": {"thin": {"parameters": {"depth_of_cut": "0.15 mm"}},
                      "thick": {"parameters": {"depth_of_cut": "0.3 mm"}}},
      "targets": [{"quantity": "passive_force@thin / cutting_force@thin", "value": [0.683, 0.644, 0.661],
                   "sigma": [0.086, 0.081, 0.119]},
                  {"quantity": "cutting_force@thick / cutting_force@thin", "value": 1.66, "sigma": 0.12},
                  {"quantity": "cutting_force@thick - cutting_force@thin", "value": "380 N/mm", "sigma": "60 N/mm"}],
      "algorithm": "LN_BOBYQA"}})");
  const Calibration& c = *s.calibrate;
  ASSERT_EQ(c.experiments.size(), 2u);
  EXPECT_EQ(c.experiments[0].name, "thin");  // file order
  EXPECT_EQ(c.experiments[0].scenario, "cutting");
  EXPECT_EQ(c.experiments[0].preset.value_or(""), "quick");
  ASSERT_EQ(c.targets.size(), 3u);
  EXPECT_EQ(c.targets[0].unit, "");
  EXPECT_EQ(c.targets[0].ref_units, (std::vector<std::string>{"N/m", "N/m"}));
  EXPECT_EQ(c.targets[2].unit, "N/m");
  EXPECT_EQ(c.targets[2].value, 380000.0);  // a difference of forces keeps their unit, and converts
  // Replicates: inverse-variance mean, sigma^2 = 1/sum(1/sigma_i^2) + S^2 (study.h).
  const double w[3] = {1 / (0.086 * 0.086), 1 / (0.081 * 0.081), 1 / (0.119 * 0.119)};
  const double mean = (0.683 * w[0] + 0.644 * w[1] + 0.661 * w[2]) / (w[0] + w[1] + w[2]);
  const double plain = (0.683 + 0.644 + 0.661) / 3;
  const double s2 = ((0.683 - plain) * (0.683 - plain) + (0.644 - plain) * (0.644 - plain) +
                     (0.661 - plain) * (0.661 - plain)) / 2;
  EXPECT_DOUBLE_EQ(c.targets[0].value, mean);
  EXPECT_DOUBLE_EQ(*c.targets[0].sigma, std::sqrt(1 / (w[0] + w[1] + w[2]) + s2));
  ASSERT_EQ(c.targets[0].replicates.size(), 3u);
  EXPECT_EQ(c.targets[0].replicates[1].value, 0.644);
}

TEST(StudyParser, ReplicatesWithoutSigmasTakeTheirScatterAsSigma) {
  const Study s = ok(R"({"name": "c", "scenario": "cutting", "calibrate": {
      "free": {"friction": {"min": 0.1, "max": 1.0}},
      "targets": [{"quantity": "chip_compression", "value": [2.72, 2.6, 2.4]}], "algorithm": "LN_BOBYQA"}})");
  const Target& t = s.calibrate->targets[0];
  EXPECT_DOUBLE_EQ(t.value, (2.72 + 2.6 + 2.4) / 3);
  const double m = t.value;
  EXPECT_DOUBLE_EQ(*t.sigma, std::sqrt(((2.72 - m) * (2.72 - m) + (2.6 - m) * (2.6 - m) + (2.4 - m) * (2.4 - m)) / 2));
}

TEST(StudyParser, DerivedTargetsAreRefusedWithTheRuleTheyBreak) {
  const std::string head = R"({"name": "c", "scenario": "cutting", "calibrate": {"free": {"friction": {"min": 0.1, "max": 1.0}},
      "experiments": {"thin": {"parameters": {"depth_of_cut": "0.15 mm"}}}, "algorithm": "LN_BOBYQA", "targets": [)";
  EXPECT_EQ(refusal(head + R"({"quantity": "cutting_force@thik", "value": 1, "sigma": 1}]}})"),
            "s.json: calibrate.targets[0].quantity: cutting_force@thik: no experiment 'thik' in calibrate.experiments "
            "(did you mean 'thin'?); it has: thin");
  EXPECT_EQ(refusal(head + R"({"quantity": "passive_force / cuting_force", "value": 1, "sigma": 1}]}})"),
            "s.json: calibrate.targets[0].quantity: scenario cutting does not produce 'cuting_force' (did you mean "
            "'cutting_force'?); it produces: cutting_force, passive_force, chip_thickness, chip_compression, max_temperature_rise");
  EXPECT_EQ(refusal(head + R"({"quantity": "cutting_force + max_temperature_rise", "value": 1, "sigma": 1}]}})"),
            "s.json: calibrate.targets[0].quantity: 'cutting_force + max_temperature_rise': a sum of unequal units: N/m + K");
  EXPECT_EQ(refusal(head + R"({"quantity": "cutting_force /", "value": 1, "sigma": 1}]}})"),
            "s.json: calibrate.targets[0].quantity: 'cutting_force /' at 16: expected a result name, a number or '(', got the end");
  EXPECT_EQ(refusal(head + R"({"quantity": "passive_force / cutting_force", "value": "0.6 N", "sigma": 1}]}})"),
            "s.json: calibrate.targets[0].value: '0.6 N' is a force, but passive_force / cutting_force is dimensionless");
  EXPECT_EQ(refusal(head + R"({"quantity": "2 * 3", "value": 6, "sigma": 1}]}})"),
            "s.json: calibrate.targets[0].quantity: '2 * 3' reads no result: a target compares a simulated quantity with a "
            "measurement");
  EXPECT_EQ(refusal(head + R"({"quantity": "chip_compression", "value": [2.6, 2.4], "sigma": [0.1]}]}})"),
            "s.json: calibrate.targets[0].sigma: 1 sigmas for 2 replicate values: give one per value, or one for all");
  EXPECT_EQ(refusal(head + R"({"quantity": "chip_compression", "value": [2.6]}]}})"),
            "s.json: calibrate.targets[0]: give sigma (the measurement's standard deviation, in 1) or weight: the "
            "replicates' scatter cannot stand in for it (there is one)");
  EXPECT_EQ(refusal(R"({"name": "c", "scenario": "cutting", "calibrate": {"free": {"friction": {"min": 0.1, "max": 1.0}},
      "experiments": {"thin": {"parameters": {"friction": 0.3}}}, "algorithm": "LN_BOBYQA",
      "targets": [{"quantity": "cutting_force@thin", "value": 1, "sigma": 1}]}})"),
            "s.json: calibrate.experiments.thin.parameters.friction: friction is free in calibrate.free; an experiment cannot "
            "fix it");
  EXPECT_EQ(refusal(R"({"name": "c", "scenario": "cutting", "calibrate": {"free": {"friction": {"min": 0.1, "max": 1.0}},
      "experiments": {"2mm": {}}, "algorithm": "LN_BOBYQA",
      "targets": [{"quantity": "cutting_force", "value": 1, "sigma": 1}]}})"),
            "s.json: calibrate.experiments.2mm: an experiment's name is a word of letters, digits and '_' (it is written "
            "result@2mm)");
}

TEST(StudyParser, NoiseReplicatesAreReadAndBoundedToSampleTheNoiseNotTheTrend) {
  const std::string head = R"({"name": "c", "scenario": "charpy", "calibrate": {
      "free": {"max_strain": {"min": 0.03, "max": 0.2}}, "algorithm": "LN_BOBYQA",
      "targets": [{"quantity": "absorbed_energy", "value": 6.99, "sigma": 0.07}], "noise": )";
  const Study s = ok(head + R"({"replicates": 4}}})");
  ASSERT_TRUE(s.calibrate->noise.has_value());
  EXPECT_EQ(s.calibrate->noise->replicates, 4);
  EXPECT_EQ(s.calibrate->noise->perturbation, 1e-9);
  EXPECT_EQ(refusal(head + R"({"replicates": 1}}})"), "s.json: calibrate.noise.replicates: 1 is below the minimum 2");
  EXPECT_EQ(refusal(head + R"({"replicates": 65}}})"), "s.json: calibrate.noise.replicates: 65 is above the maximum 64");
  EXPECT_EQ(refusal(head + R"({"replicates": 3, "perturbation": 0.01}}})"),
            "s.json: calibrate.noise.perturbation: 0.01 is above the maximum 0.001 (a share of each parameter's box: the "
            "replicates must sample the noise, not the trend)");
  EXPECT_EQ(refusal(head + R"({"perturbation": 1e-9}}})"), "s.json: calibrate.noise.replicates: missing required key");
}

TEST(StudyParser, NloptPrefixIsAccepted) {
  const Study s = ok(R"({"name": "c", "scenario": "charpy", "calibrate": {
      "free": {"max_strain": {"min": 0.03, "max": 0.2}},
      "targets": [{"quantity": "absorbed_energy", "value": 6.99, "sigma": 0.07}], "algorithm": "NLOPT_LN_COBYLA"}})");
  EXPECT_EQ(s.calibrate->algorithm, "LN_COBYLA");
}

TEST(StudyParser, EveryRefusalIsOneLineNamingFilePathAndRule) {
  EXPECT_EQ(refusal(R"({"name": "x", "scenario": "charpy", "sweep": {"grid": {"max_strain": [0.07, 0.08, 1.5]}}})"),
            "s.json: sweep.grid.max_strain[2]: 1.5 is above the maximum 0.5 of max_strain");
  EXPECT_EQ(refusal(R"({"name": "x", "scenario": "charpy", "parameters": {"particle_radius": "2 cm"}})"),
            "s.json: parameters.particle_radius: 0.02 m is above the maximum 0.01 m of particle_radius");
  EXPECT_EQ(refusal("{\n  \"name\": \"x\",\n  \"scenario\": \"charpy\",\n}"),
            "s.json:4:1: JSON syntax error while parsing object key - unexpected '}'; expected string literal");
}

// Issue 21: a number beyond a double said only "JSON number overflow parsing '1e999'",
// with neither the place nor the key.
TEST(StudyParser, NumberOverflowNamesLineColumnAndKey) {
  EXPECT_EQ(refusal("{\"name\": \"x\", \"scenario\": \"charpy\",\n  \"parameters\": {\"particle_radius\": 1e999}}"),
            "s.json:2:37: parameters.particle_radius: JSON number overflow parsing '1e999'");
  EXPECT_EQ(refusal("1e999"), "s.json:1:1: JSON number overflow parsing '1e999'");  // no key to name
}

TEST(StudyParser, SyntaxErrorNamesTheKeyWhoseValueIsBroken) {
  EXPECT_EQ(
      refusal("{\"name\": \"x\", \"scenario\": chrapy}"),
      "s.json:1:27: scenario: JSON syntax error while parsing value - invalid literal; last read: '\"scenario\": c'");
  // After a complete value the object, not its last key, is where reading stopped.
  EXPECT_EQ(
      refusal("{\"name\": \"x\", \"sweep\": {\"grid\": {\"max_strain\": [0.07] \"x\": 1}}}"),
      "s.json:1:57: sweep.grid: JSON syntax error while parsing object - unexpected string literal; expected '}'");
}

// The path of a failure 100 000 lists deep would be 300 kB on the one line of the message.
TEST(StudyParser, SyntaxErrorDeepInNestedListsKeepsThePathShort) {
  const std::string message = refusal(std::string(100000, '['));
  EXPECT_LT(message.size(), 400u) << message.substr(0, 400);
  EXPECT_EQ(message.rfind("s.json:1:100001: ...", 0), 0u) << message.substr(0, 400);
  EXPECT_NE(message.find("[0][0]: JSON syntax error while parsing value - unexpected end of input"), std::string::npos)
      << message.substr(0, 400);
}

TEST(LoadStudy, MissingFileIsAnErrorValue) {
  const Catalog catalog = testing::test_catalog();
  Result<Study> r = load_study("/nonexistent/dir/study.json", catalog);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().message(), "/nonexistent/dir/study.json: cannot open the file for reading");
}

// submit reads the file once and stores the very text it parsed (read_study_file + parse_study).
TEST(ReadStudyFile, GivesTheBytesOfTheFileOrTheSameRefusalAsLoadStudy) {
  const std::string path = ::testing::TempDir() + "demcal_read_study_file.json";
  const std::string text = "{\"name\": \"x\",\r\n \"scenario\": \"probe\"}\n";
  {
    std::ofstream out(path, std::ios::binary);
    out << text;
  }
  Result<std::string> read = read_study_file(path);
  ASSERT_TRUE(read.ok()) << read.error().message();
  EXPECT_EQ(*read, text);
  std::remove(path.c_str());
  Result<std::string> missing = read_study_file("/nonexistent/dir/study.json");
  ASSERT_FALSE(missing.ok());
  EXPECT_EQ(missing.error().message(), "/nonexistent/dir/study.json: cannot open the file for reading");
}

}  // namespace
}  // namespace demcal::studies
