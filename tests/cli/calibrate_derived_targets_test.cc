// `demcal calibrate` with a derived target (issue 20): a quantity that is an expression of
// results of the target's own experiment and of a named one. Each evaluation runs the two
// experiments once, the stored simulated value is the expression of the two points' stored
// results, replicate values are combined by the documented rule, the calibration plot draws
// each target against its measurement's band, and a rerun costs nothing.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "cli/cli_test_support.h"
#include "cli/process_support.h"

namespace demcal {
namespace {

namespace fs = std::filesystem;
using testing::last_json_line;
using testing::read_text;
using testing::run_demcal;

// The quick tensile specimen (about a second per run): its modulus, and the ratio of the
// strength at a lower strain rate ("slow", a named experiment) to its own yield stress.
constexpr const char* kCalibration = R"({
  "name": "tensile-derived-target",
  "scenario": "tensile",
  "preset": "quick",
  "parameters": { "workpiece_length": "6 mm" },
  "calibrate": {
    "free": { "rod_modulus": { "min": "30 GPa", "max": "90 GPa", "start": "35 GPa" } },
    "experiments": { "slow": { "parameters": { "strain_rate": 50 } } },
    "targets": [ { "quantity": "youngs_modulus", "value": "40 GPa", "sigma": "1 GPa" },
                 { "quantity": "tensile_strength@slow / yield_stress", "value": [1.2, 1.3], "sigma": 0.05 } ],
    "algorithm": "LN_BOBYQA",
    "max_evaluations": 3
  }
})";

class CalibrateDerivedTargets : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("demcal_cal_derived_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    study_ = (dir_ / "calibration.json").string();
    db_ = (dir_ / "cal.db").string();
    std::ofstream(study_) << kCalibration;
  }
  void TearDown() override { fs::remove_all(dir_); }
  nlohmann::json query(const std::string& sql) {
    auto q = run_demcal("query \"" + sql + "\" --format json --db " + db_);
    return nlohmann::json::parse(q.output, nullptr, false);
  }
  double result(int point, const std::string& name) {
    const auto rows = query("SELECT value FROM results WHERE point_id = " + std::to_string(point) + " AND name = '" +
                            name + "'");
    return rows.is_array() && rows.size() == 1 ? rows[0].at("value").get<double>() : std::nan("");
  }
  double parameter(int point, const std::string& name) {
    const auto rows = query("SELECT parameters FROM points WHERE id = " + std::to_string(point));
    if (!rows.is_array() || rows.size() != 1) return std::nan("");
    return nlohmann::json::parse(rows[0].at("parameters").get<std::string>()).at(name).get<double>();
  }
  fs::path dir_;
  std::string study_, db_;
};

TEST_F(CalibrateDerivedTargets, EachEvaluationRunsBothExperimentsOnceAndStoresTheExpressionOfTheirResults) {
  auto first = run_demcal("calibrate " + study_ + " --jobs 2 --format json --db " + db_);
  ASSERT_EQ(first.exit_status, 0) << first.output;
  const auto a = last_json_line(first.output);
  const int evaluations = a.at("evaluations").get<int>();
  EXPECT_EQ(a.at("simulations").get<int>(), 2 * evaluations) << "two experiments per evaluation, none shared";

  // The replicates' combination (study.h): equal sigmas give the plain mean; sigma^2 is
  // 0.05^2 / 2 + S^2 with S^2 = 0.005.
  const auto& ratio = a.at("targets").at(1);
  EXPECT_EQ(ratio.at("quantity"), "tensile_strength@slow / yield_stress");
  EXPECT_EQ(ratio.at("unit"), "");
  EXPECT_DOUBLE_EQ(ratio.at("measured").get<double>(), 1.25);
  EXPECT_DOUBLE_EQ(ratio.at("sigma").get<double>(), std::sqrt(0.05 * 0.05 / 2 + 0.005));
  EXPECT_EQ(ratio.at("replicates"), 2);

  auto history = run_demcal("calibration 1 --format json --db " + db_);
  ASSERT_EQ(history.exit_status, 0) << history.output;
  const auto summary = nlohmann::json::parse(history.output);
  const auto h = summary.at("evaluations");
  // calibration ID's analysis of the best point: the targets with their sigmas, and the
  // parameter's uncertainty, here the modulus target's 1 GPa over the lattice's E / E_rod.
  EXPECT_EQ(summary.at("best"), a.at("best"));
  EXPECT_EQ(summary.at("targets").size(), 2u);
  ASSERT_TRUE(summary.at("uncertainty").at("available").get<bool>()) << history.output;
  const double sigma = summary.at("uncertainty").at("sigma").at("rod_modulus").get<double>();
  EXPECT_GT(sigma, 1e9);
  EXPECT_LT(sigma, 1.6e9);
  EXPECT_EQ(a.at("uncertainty"), summary.at("uncertainty")) << "calibrate and calibration ID agree";
  ASSERT_EQ(h.size(), static_cast<std::size_t>(evaluations));
  for (const auto& e : h) {
    // The evaluation's two points: its own experiment (the preset's strain rate) and "slow".
    std::istringstream ids(e.at("points").get<std::string>());
    int own = 0, slow = 0;
    ids >> own >> slow;
    ASSERT_GT(own, 0) << e.dump();
    ASSERT_GT(slow, 0) << e.dump();
    if (parameter(own, "strain_rate") == 50) std::swap(own, slow);
    EXPECT_EQ(parameter(slow, "strain_rate"), 50);
    EXPECT_NE(parameter(own, "strain_rate"), 50);
    EXPECT_EQ(parameter(own, "rod_modulus"), e.at("rod_modulus").get<double>());
    EXPECT_EQ(parameter(slow, "rod_modulus"), e.at("rod_modulus").get<double>());
    EXPECT_EQ(e.at("simulated_youngs_modulus").get<double>(), result(own, "youngs_modulus"));
    EXPECT_EQ(e.at("simulated_tensile_strength@slow / yield_stress").get<double>(),
              result(slow, "tensile_strength") / result(own, "yield_stress"));
  }

  // The calibration plot draws each target against its measurement and sigma band.
  const std::string svg = (dir_ / "calibration.svg").string();
  auto plot = run_demcal("plot 1 -o " + svg + " --db " + db_);
  ASSERT_EQ(plot.exit_status, 0) << plot.output;
  const std::string drawn = read_text(svg);
  EXPECT_NE(drawn.find("tensile_strength@slow / yield_stress"), std::string::npos);
  EXPECT_NE(drawn.find("youngs_modulus [GPa]"), std::string::npos) << "the target in engineering units";
  EXPECT_NE(drawn.find("measured + sigma"), std::string::npos);

  // The report draws the best point's parameters with their uncertainty, the same sigma that
  // calibration ID prints (both from calibration_analysis).
  const std::string html_path = (dir_ / "report.html").string();
  auto report = run_demcal("report 1 -o " + html_path + " --db " + db_);
  ASSERT_EQ(report.exit_status, 0) << report.output;
  const std::string page = read_text(html_path);
  ASSERT_NE(page.find("<h3>Parameter uncertainty</h3>"), std::string::npos);
  const std::size_t legend = page.find("rod_modulus = ", page.find("<h3>Parameter uncertainty</h3>"));
  ASSERT_NE(legend, std::string::npos);
  const std::size_t pm = page.find("+- ", legend);
  ASSERT_NE(pm, std::string::npos);
  const double drawn_sigma_gpa = std::stod(page.substr(pm + 3, 20));
  auto shown = run_demcal("calibration 1 --format json --db " + db_);
  ASSERT_EQ(shown.exit_status, 0) << shown.output;
  const auto uncertainty = nlohmann::json::parse(shown.output).at("uncertainty");
  ASSERT_TRUE(uncertainty.at("available").get<bool>()) << uncertainty.dump();
  const double sigma_gpa = uncertainty.at("sigma").at("rod_modulus").get<double>() / 1e9;
  EXPECT_NEAR(drawn_sigma_gpa, sigma_gpa, 1e-5 * sigma_gpa) << page.substr(legend, 80);

  auto rerun = run_demcal("calibrate --rerun 1 --jobs 2 --format json --db " + db_);
  ASSERT_EQ(rerun.exit_status, 0) << rerun.output;
  const auto b = last_json_line(rerun.output);
  EXPECT_EQ(b.at("simulations"), 0) << "both experiments of every evaluation come from the cache";
  EXPECT_EQ(b.at("best"), a.at("best"));
}

}  // namespace
}  // namespace demcal
