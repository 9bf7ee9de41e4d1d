// `demcal calibrate` with calibrate.cheap_fidelity (issue 20, aggressive space mapping) on the
// real store: the quick tensile specimen at its 0.4 mm spheres is the expensive model, the
// same specimen at 0.7 mm spheres the cheap one. The two need different parameters for the
// same yield stress (the coarse optimum's yield_strain is about 12 % above the expensive
// one's), so a calibration on the cheap model alone is many sigmas off; the mapping meets
// both targets within 1 sigma with a few expensive runs, fewer than BOBYQA on the expensive
// model alone needs. Every run is a stored point: a rerun costs no simulation and gives the
// same best bit for bit, and a calibration killed mid-way and resumed ends at the same best.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "cli/cli_test_support.h"
#include "cli/process_support.h"

namespace demcal {
namespace {

namespace fs = std::filesystem;
using testing::last_json_line;
using testing::read_text;
using testing::run_demcal;

// Young's modulus and yield stress of a short quick tensile specimen against rod_modulus and
// yield_strain: 0.2 s per expensive run, 0.02 s per cheap run.
constexpr const char* kMultiFidelity = R"({
  "name": "tensile-two-fidelities",
  "scenario": "tensile",
  "preset": "quick",
  "parameters": { "workpiece_length": "6 mm" },
  "calibrate": {
    "free": { "rod_modulus": { "min": "30 GPa", "max": "90 GPa", "start": "45 GPa" },
              "yield_strain": { "min": 0.002, "max": 0.005, "start": 0.0035 } },
    "targets": [ { "quantity": "youngs_modulus", "value": "40 GPa", "sigma": "0.2 GPa" },
                 { "quantity": "yield_stress", "value": "250 MPa", "sigma": "2.5 MPa" } ],
    "algorithm": "LN_BOBYQA",
    "max_evaluations": 60,
    "x_tolerance": 1e-3,
    "cheap_fidelity": { "parameters": { "particle_radius": "0.7 mm" } },
    "max_expensive_evaluations": 10
  }
})";

// The same calibration on the expensive model alone (the study above without its cheap
// fidelity), stopped once the objective is below 1 (both targets within 1 sigma).
std::string one_fidelity_study() {
  auto study = nlohmann::json::parse(kMultiFidelity);
  study["name"] = "tensile-one-fidelity";
  study["calibrate"].erase("cheap_fidelity");
  study["calibrate"].erase("max_expensive_evaluations");
  study["calibrate"]["stop_value"] = 1;
  return study.dump();
}

class CalibrateMultiFidelity : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("demcal_cal_mf_" + std::to_string(::getpid()) + "_" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    study_ = write("multi-fidelity.json", kMultiFidelity);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string write(const std::string& name, const std::string& text) {
    const std::string path = (dir_ / name).string();
    std::ofstream(path) << text;
    return path;
  }
  int query_int(const std::string& db, const std::string& sql) {
    auto q = run_demcal("query \"" + sql + "\" --format json --db " + db);
    auto rows = nlohmann::json::parse(q.output, nullptr, false);
    if (!rows.is_array() || rows.empty()) return -1;
    return rows[0].begin()->get<int>();
  }
  fs::path dir_;
  std::string study_;
};

TEST_F(CalibrateMultiFidelity, MeetsTheTargetsWithFewerExpensiveRunsThanBobyqaOnTheExpensiveModelAlone) {
  const std::string db = (dir_ / "calibrations.db").string();
  auto mapped_run = run_demcal("calibrate " + study_ + " --jobs 1 --format json --db " + db);
  ASSERT_EQ(mapped_run.exit_status, 0) << mapped_run.output;
  const auto mapped = last_json_line(mapped_run.output);
  EXPECT_EQ(mapped.at("stop"), "TARGETS_WITHIN_1_SIGMA") << mapped_run.output;
  for (const auto& t : mapped.at("targets")) {
    EXPECT_LE(std::abs(t.at("simulated").get<double>() - t.at("measured").get<double>()), t.at("sigma").get<double>())
        << t.dump();
  }
  const int expensive = mapped.at("fidelities").at("expensive").at("evaluations").get<int>();
  EXPECT_LE(expensive, 4) << mapped_run.output;
  EXPECT_GT(mapped.at("fidelities").at("cheap").at("evaluations").get<int>(), expensive);
  // The progress lines say which phase runs.
  EXPECT_NE(mapped_run.output.find("[cheap, coarse]"), std::string::npos) << mapped_run.output;
  EXPECT_NE(mapped_run.output.find("[cheap, extraction]"), std::string::npos);
  EXPECT_NE(mapped_run.output.find("[expensive 1 of 10]"), std::string::npos);
  // The two fidelities' optima really differ: the cheap model's yield_strain is > 5 % off.
  const double coarse = mapped.at("space_mapping").at("coarse_optimum").at("yield_strain").get<double>();
  const double best = mapped.at("best").at("yield_strain").get<double>();
  EXPECT_GT(std::abs(coarse - best) / best, 0.05) << "coarse " << coarse << ", best " << best;
  EXPECT_TRUE(mapped.at("uncertainty").at("available").get<bool>()) << mapped.at("uncertainty").dump();

  // Plain BOBYQA on the expensive model alone, from the same start, to within 1 sigma.
  const std::string plain_study = write("one-fidelity.json", one_fidelity_study());
  auto plain_run = run_demcal("calibrate " + plain_study + " --jobs 1 --format json --db " + db);
  ASSERT_EQ(plain_run.exit_status, 0) << plain_run.output;
  const auto plain = last_json_line(plain_run.output);
  EXPECT_EQ(plain.at("stop"), "STOPVAL_REACHED");
  EXPECT_GE(plain.at("evaluations").get<int>(), 3 * expensive)
      << "space mapping: " << expensive << " expensive runs; BOBYQA: " << plain.at("evaluations");

  // calibration ID shows each evaluation's fidelity and role and the counts of both.
  auto history_run = run_demcal("calibration 1 --format json --db " + db);
  ASSERT_EQ(history_run.exit_status, 0) << history_run.output;
  const auto history = nlohmann::json::parse(history_run.output);
  int expensive_rows = 0;
  for (const auto& row : history.at("evaluations")) {
    const std::string fidelity = row.at("fidelity"), role = row.at("role");
    EXPECT_EQ(fidelity == "expensive", role == "expensive") << row.dump();
    expensive_rows += fidelity == "expensive";
  }
  EXPECT_EQ(expensive_rows, expensive);
  EXPECT_EQ(history.at("fidelities").at("expensive").at("evaluations"), expensive);
  EXPECT_EQ(history.at("best"), mapped.at("best"));
  auto table = run_demcal("calibration 1 --db " + db);
  EXPECT_NE(table.output.find("evaluations: " + std::to_string(expensive) + " expensive; "), std::string::npos)
      << table.output;
  auto csv = run_demcal("calibration 1 --format csv --db " + db);
  EXPECT_EQ(csv.output.rfind("evaluation,iteration,start,fidelity,role,objective,", 0), 0u) << csv.output;

  // The plot draws each fidelity's runs as their own legend entry; the one-fidelity
  // calibration's plot has no such split.
  const std::string svg = (dir_ / "mapped.svg").string();
  auto plot = run_demcal("plot 1 -o " + svg + " --db " + db);
  ASSERT_EQ(plot.exit_status, 0) << plot.output;
  const std::string drawn = read_text(svg);
  for (const char* legend : {"objective, cheap model", "objective, expensive model", "yield_strain, expensive model",
                             "simulated, cheap model", "simulated, expensive model"}) {
    EXPECT_NE(drawn.find(legend), std::string::npos) << legend;
  }
  const std::string plain_svg = (dir_ / "plain.svg").string();
  ASSERT_EQ(run_demcal("plot 2 -o " + plain_svg + " --db " + db).exit_status, 0);
  const std::string plain_drawn = read_text(plain_svg);
  EXPECT_EQ(plain_drawn.find("cheap model"), std::string::npos);
}

TEST_F(CalibrateMultiFidelity, RerunCostsNoSimulationAndGivesTheSameBestBitForBit) {
  const std::string db = (dir_ / "rerun.db").string();
  auto first_run = run_demcal("calibrate " + study_ + " --jobs 1 --format json --db " + db);
  ASSERT_EQ(first_run.exit_status, 0) << first_run.output;
  const auto first = last_json_line(first_run.output);
  auto again_run = run_demcal("calibrate --rerun 1 --jobs 1 --format json --db " + db);
  ASSERT_EQ(again_run.exit_status, 0) << again_run.output;
  const auto again = last_json_line(again_run.output);
  EXPECT_EQ(again.at("simulations"), 0) << again_run.output;
  EXPECT_EQ(again.at("best"), first.at("best"));
  EXPECT_EQ(again.at("objective"), first.at("objective"));
  EXPECT_EQ(again.at("evaluations"), first.at("evaluations"));
  EXPECT_EQ(again.at("space_mapping"), first.at("space_mapping"));
}

TEST_F(CalibrateMultiFidelity, KilledMidwayAndResumedItEndsAtTheSameBest) {
  const std::string reference_db = (dir_ / "reference.db").string();
  auto reference_run = run_demcal("calibrate " + study_ + " --jobs 1 --format json --db " + reference_db);
  ASSERT_EQ(reference_run.exit_status, 0) << reference_run.output;
  const auto reference = last_json_line(reference_run.output);

  // Killed with SIGKILL once the first expensive run is stored: inside the space mapping.
  const std::string db = (dir_ / "killed.db").string();
  const std::string log = (dir_ / "killed.log").string();
  const pid_t pid = testing::start_demcal({"calibrate", study_, "--jobs", "1", "--db", db}, log);
  ASSERT_GT(pid, 0);
  ASSERT_TRUE(testing::eventually(
      [&] {
        return fs::exists(db) &&
               query_int(db, "SELECT count(*) FROM calibration_evaluations WHERE fidelity = 'expensive'") >= 1;
      },
      300))
      << testing::read_text(log);
  ::kill(pid, SIGKILL);
  ASSERT_EQ(testing::wait_demcal(pid, 30), 128 + SIGKILL);
  ASSERT_LT(query_int(db, "SELECT count(*) FROM calibration_evaluations"), reference.at("evaluations").get<int>())
      << "it finished before the kill";
  EXPECT_EQ(query_int(db, "SELECT count(*) FROM calibrations WHERE state = 'running'"), 1);

  auto resumed_run = run_demcal("calibrate --resume 1 --jobs 1 --format json --db " + db);
  ASSERT_EQ(resumed_run.exit_status, 0) << resumed_run.output;
  const auto resumed = last_json_line(resumed_run.output);
  EXPECT_EQ(resumed.at("best"), reference.at("best")) << "bit-identical best parameters";
  EXPECT_EQ(resumed.at("objective"), reference.at("objective"));
  EXPECT_EQ(resumed.at("evaluations"), reference.at("evaluations"));
  EXPECT_EQ(resumed.at("stop"), reference.at("stop"));
  EXPECT_EQ(query_int(db, "SELECT count(*) FROM points WHERE state = 'done' AND cached_from IS NULL"),
            reference.at("simulations").get<int>())
      << "a finished simulation ran twice";
}

TEST_F(CalibrateMultiFidelity, BadMultiFidelityInputIsRefusedBeforeAnythingIsStoredNamingThePath) {
  const std::string db = (dir_ / "refused.db").string();
  std::string bad = kMultiFidelity;
  const std::string radius = "\"particle_radius\": \"0.7 mm\"";
  bad.replace(bad.find(radius), radius.size(), "\"yield_strain\": 0.003");
  const std::string path = write("bad.json", bad);
  auto refused = run_demcal("calibrate " + path + " --db " + db);
  EXPECT_EQ(refused.exit_status, 2) << refused.output;
  EXPECT_NE(refused.output.find(path + ": calibrate.cheap_fidelity.parameters.yield_strain: yield_strain is free in "
                                       "calibrate.free; the cheap fidelity cannot fix it"),
            std::string::npos)
      << refused.output;
  EXPECT_EQ(query_int(db, "SELECT count(*) FROM studies"), 0) << "a refused study was stored";
  EXPECT_EQ(query_int(db, "SELECT count(*) FROM calibrations"), 0);
  // A cheap radius that does not fit the specimen is found at the box's corners, before a run.
  std::string coarse = kMultiFidelity;
  coarse.replace(coarse.find("0.7 mm"), 6, "0.9 mm");
  const std::string coarse_path = write("coarse.json", coarse);
  auto box = run_demcal("calibrate " + coarse_path + " --dry-run");
  EXPECT_EQ(box.exit_status, 2) << box.output;
  EXPECT_NE(box.output.find(coarse_path + ": calibrate.free: the start on the cheap fidelity"), std::string::npos)
      << box.output;
  auto valid = run_demcal("calibrate " + study_ + " --dry-run");
  EXPECT_EQ(valid.exit_status, 0) << valid.output;
  EXPECT_NE(valid.output.find("cheap: tensile (preset quick) {\"particle_radius\":7e-04"), std::string::npos)
      << valid.output;
}

}  // namespace
}  // namespace demcal
