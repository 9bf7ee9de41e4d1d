// Numbers as `results`, `show`, `calibrations` and `calibration` print them: 6 significant
// digits in the aligned text a person reads, every digit in --format csv|json, which scripts
// read back. The store is filled directly (no simulation), with values of 17 digits as the
// solver produces them.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <nlohmann/json.hpp>

#include "cli/cli_test_support.h"
#include "db/store.h"

namespace demcal {
namespace {

namespace fs = std::filesystem;
using testing::run_demcal;

constexpr double kForce = 34.255909613505544;     // a result
constexpr double kStrain = 0.082345234567891234;  // a parameter
constexpr double kObjective = 1.2345678901234567e-3;

class TableNumbers : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("demcal_table_numbers_" + std::to_string(::getpid()) + "_" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    db_ = (dir_ / "studies.db").string();
    auto store = db::Store::open(db_);
    ASSERT_TRUE(store.ok()) << store.error().message;
    db::StudyRow study;
    study.name = "digits";
    study.scenario = "cutting";
    study.file_name = "digits.json";
    study.submitted_text = "{}";
    study.canonical_json = "{}";
    study.kind = db::StudyKind::sweep;
    std::vector<db::NewPoint> points(2);
    for (int i = 0; i < 2; ++i) {
      points[i].idx = i;
      points[i].parameters_json = nlohmann::json{{"max_strain", kStrain * (i + 1)}, {"seed", 123456789}}.dump();
      points[i].config_hash = "digits" + std::to_string(i);
    }
    auto receipt = store->submit_study(study, points);
    ASSERT_TRUE(receipt.ok()) << receipt.error().message;
    const db::WorkerId me = db::WorkerId::current();
    auto claimed = store->claim_next(me, 60.0);
    ASSERT_TRUE(claimed.ok() && claimed->has_value());
    point_ = (**claimed).id;
    db::Provenance provenance;
    provenance.demcal_version = "test";
    provenance.dt = 1.2345678901234567e-8;
    provenance.wall_time_s = 2.718281828459045;
    ASSERT_TRUE(store->complete(point_, me, {{"mean_cutting_force", kForce, "N/m"}, {"broken_rods", 328.0, ""}}, provenance, "").ok());

    db::CalibrationRow calibration;
    calibration.study_id = receipt->study_id;
    calibration.algorithm = "LN_BOBYQA";
    auto calibration_id = store->create_calibration(calibration);
    ASSERT_TRUE(calibration_id.ok()) << calibration_id.error().message;
    const std::string best = nlohmann::json{{"max_strain", kStrain}}.dump();
    ASSERT_TRUE(store
                    ->add_evaluation({*calibration_id,
                                      0,
                                      0,
                                      best,
                                      kObjective,
                                      R"([{"quantity":"absorbed_energy","simulated":6.9912345678901234}])",
                                      {point_},
                                      0})
                    .ok());
    ASSERT_TRUE(store->finish_calibration(*calibration_id, db::CalibrationState::done, best, kObjective, "ftol").ok());
  }
  void TearDown() override { fs::remove_all(dir_); }

  testing::CommandOutput demcal(const std::string& args) { return run_demcal(args + " --db " + db_); }

  fs::path dir_;
  std::string db_;
  std::int64_t point_ = 0;
};

// Neither the 17 digits nor any run of digits beyond the sixth may reach the text.
void expect_only_shown_digits(const std::string& text) {
  EXPECT_EQ(text.find("34.25590961"), std::string::npos) << text;
  EXPECT_EQ(text.find("0.08234523"), std::string::npos) << text;
  EXPECT_EQ(text.find("0.00123456789"), std::string::npos) << text;
}

TEST_F(TableNumbers, ResultsTableShowsSixSignificantDigits) {
  auto r = demcal("results 1");
  ASSERT_EQ(r.exit_status, 0) << r.output;
  EXPECT_NE(r.output.find("34.2559"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("0.0823452"), std::string::npos) << r.output;  // the varying parameter
  expect_only_shown_digits(r.output);
}

TEST_F(TableNumbers, ResultsCsvAndJsonKeepEveryDigit) {
  auto csv = demcal("results 1 --format csv");
  ASSERT_EQ(csv.exit_status, 0) << csv.output;
  EXPECT_NE(csv.output.find("34.255909613505544"), std::string::npos) << csv.output;
  EXPECT_NE(csv.output.find(",123456789,"), std::string::npos) << "an integer stays whole: " << csv.output;
  auto json = demcal("results 1 --format json");
  ASSERT_EQ(json.exit_status, 0) << json.output;
  const auto rows = nlohmann::json::parse(json.output);
  EXPECT_EQ(rows.at(0).at("mean_cutting_force").get<double>(), kForce);
  EXPECT_EQ(rows.at(0).at("max_strain").get<double>(), kStrain);
  // Issue 21: units in the csv header and beside the json values; whole numbers as integers.
  EXPECT_NE(csv.output.find("mean_cutting_force [N/m]"), std::string::npos) << csv.output;
  EXPECT_EQ(rows.at(0).at("units").at("mean_cutting_force"), "N/m") << json.output;
  EXPECT_TRUE(rows.at(0).at("broken_rods").is_number_integer()) << "a stored 328.0 is written 328: " << json.output;
  EXPECT_EQ(rows.at(0).at("broken_rods"), 328);
}

TEST_F(TableNumbers, ShowPrintsSixSignificantDigitsAndJsonEveryDigit) {
  auto text = demcal("show " + std::to_string(point_));
  ASSERT_EQ(text.exit_status, 0) << text.output;
  EXPECT_NE(text.output.find("mean_cutting_force = 34.2559 N/m"), std::string::npos) << text.output;
  EXPECT_NE(text.output.find("max_strain = 0.0823452\n"), std::string::npos) << text.output;
  EXPECT_NE(text.output.find("seed = 123456789\n"), std::string::npos) << text.output;
  EXPECT_NE(text.output.find("dt = 1.23457e-08 s"), std::string::npos) << text.output;
  expect_only_shown_digits(text.output);
  auto json = demcal("show " + std::to_string(point_) + " --format json");
  ASSERT_EQ(json.exit_status, 0) << json.output;
  const auto detail = nlohmann::json::parse(json.output);
  EXPECT_EQ(detail.at("results").at("mean_cutting_force").at("value").get<double>(), kForce);
}

TEST_F(TableNumbers, CalibrationTablesShowSixSignificantDigits) {
  auto list = demcal("calibrations");
  ASSERT_EQ(list.exit_status, 0) << list.output;
  EXPECT_NE(list.output.find("0.00123457"), std::string::npos) << list.output;
  EXPECT_NE(list.output.find("max_strain=0.0823452"), std::string::npos) << list.output;
  expect_only_shown_digits(list.output);
  auto history = demcal("calibration 1");
  ASSERT_EQ(history.exit_status, 0) << history.output;
  EXPECT_NE(history.output.find("6.99123"), std::string::npos) << history.output;
  EXPECT_EQ(history.output.find("6.991234"), std::string::npos) << history.output;
  expect_only_shown_digits(history.output);
}

TEST_F(TableNumbers, CalibrationCsvAndJsonKeepEveryDigit) {
  auto history = demcal("calibration 1 --format csv");
  ASSERT_EQ(history.exit_status, 0) << history.output;
  EXPECT_NE(history.output.find("0.0012345678901234567"), std::string::npos) << history.output;
  auto list = demcal("calibrations --format json");
  ASSERT_EQ(list.exit_status, 0) << list.output;
  const auto rows = nlohmann::json::parse(list.output);
  EXPECT_EQ(rows.at(0).at("best_objective").get<double>(), kObjective);
  EXPECT_EQ(nlohmann::json::parse(rows.at(0).at("best").get<std::string>()).at("max_strain").get<double>(), kStrain);
}

}  // namespace
}  // namespace demcal
