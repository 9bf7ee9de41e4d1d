// `demcal calibrate` with calibrate.starts = 2 on the real store (issue 7): each evaluation
// row records its start, both starts' experiments run in the same batch, a rerun with
// unchanged settings costs no simulation, and a calibration killed mid-way and resumed ends
// at the same best as an uninterrupted one without running a finished simulation again.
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

// Young's modulus of a short quick tensile specimen against rod_modulus (about a second per
// evaluation): two starts of at most 4 evaluations each.
constexpr const char* kCalibration = R"({
  "name": "tensile-modulus-two-starts",
  "scenario": "tensile",
  "preset": "quick",
  "parameters": { "workpiece_length": "6 mm" },
  "calibrate": {
    "free": { "rod_modulus": { "min": "30 GPa", "max": "90 GPa", "start": "35 GPa" } },
    "targets": [ { "quantity": "youngs_modulus", "value": "40 GPa", "sigma": "0.02 GPa" } ],
    "algorithm": "LN_BOBYQA",
    "max_evaluations": 4,
    "starts": 2,
    "seed": 1
  }
})";

class CalibrateMultiStart : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("demcal_cal_multi_" + std::to_string(::getpid()) + "_" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    study_ = (dir_ / "calibration.json").string();
    std::ofstream(study_) << kCalibration;
  }
  void TearDown() override { fs::remove_all(dir_); }
  nlohmann::json query(const std::string& db, const std::string& sql) {
    auto q = run_demcal("query \"" + sql + "\" --format json --db " + db);
    return nlohmann::json::parse(q.output, nullptr, false);
  }
  int query_int(const std::string& db, const std::string& sql) {
    auto rows = query(db, sql);
    if (!rows.is_array() || rows.empty()) return -1;
    return rows[0].begin()->get<int>();
  }
  fs::path dir_;
  std::string study_;
};

TEST_F(CalibrateMultiStart, TwoStartsStoreTheirStartWithEachEvaluationAndARerunCostsNoSimulation) {
  const std::string db = (dir_ / "cal.db").string();
  auto first = run_demcal("calibrate " + study_ + " --jobs 2 --format json --db " + db);
  ASSERT_EQ(first.exit_status, 0) << first.output;
  const auto a = last_json_line(first.output);
  ASSERT_EQ(a.at("starts").size(), 2u) << first.output;
  int per_start_total = 0;
  for (const auto& s : a.at("starts")) {
    EXPECT_LE(s.at("evaluations").get<int>(), 4) << "max_evaluations is per start";
    per_start_total += s.at("evaluations").get<int>();
  }
  EXPECT_EQ(per_start_total, a.at("evaluations").get<int>());
  EXPECT_GT(a.at("evaluations").get<int>(), 4) << "both starts ran";
  EXPECT_GT(a.at("simulations").get<int>(), 0);
  EXPECT_EQ(a.at("starts")[0].at("initial").at("rod_modulus"), 35e9) << "start 0 is the declared start";
  // The overall best is the better of the two starts' bests.
  const double o0 = a.at("starts")[0].at("objective"), o1 = a.at("starts")[1].at("objective");
  EXPECT_EQ(a.at("objective").get<double>(), std::min(o0, o1));

  const std::string by_start =
      "SELECT start, count(*) AS n FROM calibration_evaluations WHERE calibration_id = 1 GROUP BY start ORDER BY start";
  const auto rows = query(db, by_start);
  ASSERT_TRUE(rows.is_array() && rows.size() == 2u) << rows.dump();
  EXPECT_EQ(rows[0].at("start"), 0);
  EXPECT_EQ(rows[1].at("start"), 1);
  EXPECT_EQ(rows[0].at("n"), a.at("starts")[0].at("evaluations"));
  EXPECT_EQ(rows[1].at("n"), a.at("starts")[1].at("evaluations"));
  // Iterations 0 and 1 are the first round: start 0's first x, then start 1's.
  EXPECT_EQ(query_int(db, "SELECT start FROM calibration_evaluations WHERE calibration_id = 1 AND iteration = 0"), 0);
  EXPECT_EQ(query_int(db, "SELECT start FROM calibration_evaluations WHERE calibration_id = 1 AND iteration = 1"), 1);

  auto history = run_demcal("calibration 1 --format json --db " + db);
  ASSERT_EQ(history.exit_status, 0) << history.output;
  const auto h = nlohmann::json::parse(history.output).at("evaluations");
  ASSERT_EQ(h.size(), a.at("evaluations").get<std::size_t>());
  EXPECT_EQ(h[1].at("start"), 1) << history.output;
  // One numbering for people: evaluation 1 is the first, as in the progress lines and the
  // plot; the json also names the database's 0-based iteration.
  EXPECT_EQ(h[0].at("evaluation"), 1) << history.output;
  EXPECT_EQ(h[0].at("iteration"), 0) << history.output;

  auto rerun = run_demcal("calibrate --rerun 1 --jobs 2 --format json --db " + db);
  ASSERT_EQ(rerun.exit_status, 0) << rerun.output;
  const auto b = last_json_line(rerun.output);
  EXPECT_EQ(b.at("simulations"), 0) << "a rerun with unchanged settings must come from the cache";
  EXPECT_EQ(b.at("evaluations"), a.at("evaluations"));
  EXPECT_EQ(b.at("best"), a.at("best")) << "bit-identical best parameters";
  EXPECT_EQ(b.at("starts"), a.at("starts"));
}

TEST_F(CalibrateMultiStart, KilledMidwayAndResumedItEndsAtTheSameBestWithoutRerunningFinishedSimulations) {
  const std::string reference_db = (dir_ / "reference.db").string();
  auto reference_run = run_demcal("calibrate " + study_ + " --jobs 2 --format json --db " + reference_db);
  ASSERT_EQ(reference_run.exit_status, 0) << reference_run.output;
  const auto reference = last_json_line(reference_run.output);

  const std::string db = (dir_ / "killed.db").string();
  const std::string log = (dir_ / "killed.log").string();
  const pid_t pid = testing::start_demcal({"calibrate", study_, "--jobs", "2", "--db", db}, log);
  ASSERT_GT(pid, 0);
  ASSERT_TRUE(testing::eventually(
      [&] { return fs::exists(db) && query_int(db, "SELECT count(*) FROM calibration_evaluations") >= 2; }, 300))
      << testing::read_text(log);
  ::kill(pid, SIGKILL);
  ASSERT_EQ(testing::wait_demcal(pid, 30), 128 + SIGKILL);
  ASSERT_LT(query_int(db, "SELECT count(*) FROM calibration_evaluations"), reference.at("evaluations").get<int>())
      << "it finished before the kill";
  const int simulated_before = query_int(db, "SELECT count(*) FROM points WHERE state = 'done' AND cached_from IS NULL");

  auto resumed_run = run_demcal("calibrate --resume 1 --jobs 2 --format json --db " + db);
  ASSERT_EQ(resumed_run.exit_status, 0) << resumed_run.output;
  const auto resumed = last_json_line(resumed_run.output);
  EXPECT_EQ(resumed.at("best"), reference.at("best")) << "bit-identical best parameters";
  EXPECT_EQ(resumed.at("objective"), reference.at("objective"));
  EXPECT_EQ(resumed.at("evaluations"), reference.at("evaluations"));
  EXPECT_EQ(resumed.at("starts"), reference.at("starts"));
  EXPECT_EQ(resumed.at("simulations").get<int>(), reference.at("simulations").get<int>() - simulated_before)
      << resumed_run.output;
  EXPECT_EQ(query_int(db, "SELECT count(*) FROM points WHERE state = 'done' AND cached_from IS NULL"),
            reference.at("simulations").get<int>())
      << "a finished simulation ran twice";
  // The stored rows are those of the reference, start for start.
  const std::string rows = "SELECT iteration, start, objective FROM calibration_evaluations ORDER BY iteration";
  EXPECT_EQ(query(db, rows), query(reference_db, rows));
}

}  // namespace
}  // namespace demcal
