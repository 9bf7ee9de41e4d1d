// Calibration resume and submit's refusal (issue 6). A calibration killed with SIGKILL
// mid-way and resumed with `demcal calibrate --resume ID` ends at the same best as an
// uninterrupted one, evaluation for evaluation; the evaluations finished before the kill
// replay from the cache (no finished simulation runs twice). `demcal submit` refuses a
// calibration study, names `demcal calibrate`, and leaves the database byte-identical.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "cli/cli_test_support.h"
#include "cli/process_support.h"

namespace demcal {
namespace {

namespace fs = std::filesystem;
using testing::last_json_line;
using testing::run_demcal;

// Young's modulus of a short quick tensile specimen against rod_modulus: a second or so per
// evaluation, so a calibration of 8 evaluations can be killed in the middle.
constexpr const char* kCalibration = R"({
  "name": "tensile-modulus",
  "scenario": "tensile",
  "preset": "quick",
  "parameters": { "workpiece_length": "6 mm" },
  "calibrate": {
    "free": { "rod_modulus": { "min": "30 GPa", "max": "90 GPa", "start": "35 GPa" } },
    "targets": [ { "quantity": "youngs_modulus", "value": "40 GPa", "sigma": "0.02 GPa" } ],
    "algorithm": "LN_BOBYQA",
    "max_evaluations": 8,
    "seed": 1
  }
})";

class CalibrateResume : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("demcal_cal_resume_" + std::to_string(::getpid()) + "_" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    study_ = (dir_ / "calibration.json").string();
    std::ofstream(study_) << kCalibration;
  }
  void TearDown() override { fs::remove_all(dir_); }
  int query_int(const std::string& db, const std::string& sql) {
    auto q = run_demcal("query \"" + sql + "\" --format json --db " + db);
    auto rows = nlohmann::json::parse(q.output, nullptr, false);
    if (!rows.is_array() || rows.empty()) return -1;
    return rows[0].begin()->get<int>();
  }
  fs::path dir_;
  std::string study_;
};

TEST_F(CalibrateResume, KilledMidwayAndResumedItEndsAtTheSameBestWithoutRerunningFinishedEvaluations) {
  // The reference: uninterrupted.
  const std::string reference_db = (dir_ / "reference.db").string();
  auto reference_run = run_demcal("calibrate " + study_ + " --jobs 1 --format json --db " + reference_db);
  ASSERT_EQ(reference_run.exit_status, 0) << reference_run.output;
  const auto reference = last_json_line(reference_run.output);
  ASSERT_GE(reference.at("evaluations").get<int>(), 4) << "too short to be killed in the middle";

  // The same calibration, killed with SIGKILL once two evaluations are stored.
  const std::string db = (dir_ / "killed.db").string();
  const std::string log = (dir_ / "killed.log").string();
  const pid_t pid = testing::start_demcal({"calibrate", study_, "--jobs", "1", "--db", db}, log);
  ASSERT_GT(pid, 0);
  ASSERT_TRUE(testing::eventually(
      [&] { return fs::exists(db) && query_int(db, "SELECT count(*) FROM calibration_evaluations") >= 2; }, 300))
      << testing::read_text(log);
  ::kill(pid, SIGKILL);
  ASSERT_EQ(testing::wait_demcal(pid, 30), 128 + SIGKILL);
  const int evaluations_before = query_int(db, "SELECT count(*) FROM calibration_evaluations");
  ASSERT_LT(evaluations_before, reference.at("evaluations").get<int>()) << "it finished before the kill";
  const int simulated_before = query_int(db, "SELECT count(*) FROM points WHERE state = 'done' AND cached_from IS NULL");
  EXPECT_EQ(query_int(db, "SELECT count(*) FROM calibrations WHERE state = 'running'"), 1);

  auto resumed_run = run_demcal("calibrate --resume 1 --jobs 1 --format json --db " + db);
  ASSERT_EQ(resumed_run.exit_status, 0) << resumed_run.output;
  const auto resumed = last_json_line(resumed_run.output);
  EXPECT_EQ(resumed.at("calibration"), 1);
  EXPECT_EQ(resumed.at("best"), reference.at("best")) << "bit-identical best parameters";
  EXPECT_EQ(resumed.at("objective"), reference.at("objective"));
  EXPECT_EQ(resumed.at("evaluations"), reference.at("evaluations"));
  EXPECT_EQ(resumed.at("stop"), reference.at("stop"));
  // Only what had not finished ran: the finished simulations came from the cache.
  EXPECT_EQ(resumed.at("simulations").get<int>(), reference.at("simulations").get<int>() - simulated_before)
      << resumed_run.output;
  EXPECT_EQ(query_int(db, "SELECT count(*) FROM points WHERE state = 'done' AND cached_from IS NULL"),
            reference.at("simulations").get<int>())
      << "a finished simulation ran twice";
  EXPECT_EQ(query_int(db, "SELECT count(*) FROM calibrations WHERE state = 'done'"), 1);
}

TEST_F(CalibrateResume, SubmitRefusesACalibrationStudyAndPointsToCalibrate) {
  const std::string db = (dir_ / "studies.db").string();
  // A database with something in it, so that "untouched" means something.
  const std::string sweep = (dir_ / "sweep.json").string();
  std::ofstream(sweep) << R"({"name": "one", "scenario": "tensile", "preset": "quick",
                             "parameters": { "workpiece_length": "6 mm" }})";
  ASSERT_EQ(run_demcal("submit " + sweep + " --db " + db).exit_status, 0);
  // The last connection's close folded the WAL into the file: its bytes are the database.
  auto snapshot = [&] { return testing::read_text(db); };
  const std::string before = snapshot();
  auto refused = run_demcal("submit " + study_ + " --db " + db);
  EXPECT_EQ(refused.exit_status, 2) << refused.output;
  EXPECT_NE(refused.output.find(study_), std::string::npos) << refused.output;
  EXPECT_NE(refused.output.find("demcal calibrate"), std::string::npos) << refused.output;
  EXPECT_EQ(snapshot(), before) << "the database changed";
  EXPECT_EQ(query_int(db, "SELECT count(*) FROM studies"), 1);
}

TEST_F(CalibrateResume, ABoxWithACornerTheScenarioWouldRefuseIsRefusedBeforeTheFirstEvaluation) {
  // max_strain down to 0.002 with yield_strain 0.003: the optimizer could go where every run is
  // refused. calibrate says so before it stores or runs anything, naming the corner.
  const std::string db = (dir_ / "studies.db").string();
  const std::string sweep = (dir_ / "sweep.json").string();
  std::ofstream(sweep) << R"({"name": "one", "scenario": "tensile", "preset": "quick",
                             "parameters": { "workpiece_length": "6 mm" }})";
  ASSERT_EQ(run_demcal("submit " + sweep + " --db " + db).exit_status, 0);
  const std::string before = testing::read_text(db);
  const std::string bad = (dir_ / "bad.json").string();
  std::ofstream(bad) << R"({"name": "bad", "scenario": "tensile", "preset": "quick",
    "parameters": { "workpiece_length": "6 mm", "yield_strain": 0.003 },
    "calibrate": { "free": { "max_strain": { "min": 0.002, "max": 0.2, "start": 0.08 } },
                   "targets": [ { "quantity": "tensile_strength", "value": "300 MPa", "sigma": "3 MPa" } ],
                   "algorithm": "LN_BOBYQA", "max_evaluations": 8 }})";
  auto refused = run_demcal("calibrate " + bad + " --db " + db);
  EXPECT_EQ(refused.exit_status, 2) << refused.output;
  EXPECT_NE(refused.output.find(bad + ": calibrate.free: the corner of the box (max_strain = 0.002, yield_strain = 0.003)"),
            std::string::npos)
      << refused.output;
  EXPECT_NE(refused.output.find("must exceed yield_strain"), std::string::npos) << refused.output;
  EXPECT_EQ(testing::read_text(db), before) << "the database changed";
}

}  // namespace
}  // namespace demcal
