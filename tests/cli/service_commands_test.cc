// The batch service as a user drives it: submit, run, status, results, show, export, query,
// retry, cancel, on the built binary and a real scenario (tensile's quick preset).
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "cli/cli_test_support.h"

namespace demcal {
namespace {

namespace fs = std::filesystem;
using testing::run_demcal;

std::string read_bytes(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

class ServiceCommands : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("demcal_cli_" + std::to_string(::getpid()) + "_" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    db_ = (dir_ / "studies.db").string();
  }
  void TearDown() override { fs::remove_all(dir_); }

  std::string write(const std::string& name, const std::string& text) {
    const auto path = dir_ / name;
    std::ofstream(path) << text;
    return path.string();
  }
  testing::CommandOutput demcal(const std::string& args) { return run_demcal(args + " --db " + db_); }

  fs::path dir_;
  std::string db_;
};

// Two tensile points on a specimen smaller than the quick preset: a second or two each.
constexpr const char* kTensileStudy = R"({
  "name": "tensile-two",
  "scenario": "tensile",
  "preset": "quick",
  "parameters": { "workpiece_length": "6 mm" },
  "sweep": { "grid": { "rod_modulus": ["40 GPa", "60 GPa"] } }
})";

TEST_F(ServiceCommands, SubmitRunResultsShowAndExportAStudy) {
  const auto study_file = write("tensile.json", kTensileStudy);
  auto submit = demcal("submit " + study_file + " --format json");
  ASSERT_EQ(submit.exit_status, 0) << submit.output;
  const auto receipt = nlohmann::json::parse(submit.output);
  EXPECT_EQ(receipt.at("points"), 2);
  const int study = receipt.at("study");

  auto run = demcal("run --jobs 2 --format json");
  ASSERT_EQ(run.exit_status, 0) << run.output;
  const auto summary = nlohmann::json::parse(run.output.substr(run.output.rfind('{')));
  EXPECT_EQ(summary.at("done"), 2);
  EXPECT_EQ(summary.at("failed"), 0);

  auto status = demcal("status " + std::to_string(study) + " --format json");
  ASSERT_EQ(status.exit_status, 0) << status.output;
  EXPECT_EQ(nlohmann::json::parse(status.output).at("done"), 2);

  auto results = demcal("results " + std::to_string(study) + " --format json");
  ASSERT_EQ(results.exit_status, 0) << results.output;
  const auto rows = nlohmann::json::parse(results.output);
  ASSERT_EQ(rows.size(), 2u);
  const double e40 = rows[0].at("youngs_modulus"), e60 = rows[1].at("youngs_modulus");
  EXPECT_EQ(rows[0].at("rod_modulus"), 4e10);
  // The specimen's modulus scales with the rods' (the lattice's E = 0.7405 E_rod).
  EXPECT_NEAR(e60 / e40, 1.5, 0.03);

  const int point = rows[0].at("point");
  auto show = demcal("show " + std::to_string(point) + " --format json");
  ASSERT_EQ(show.exit_status, 0) << show.output;
  const auto detail = nlohmann::json::parse(show.output);
  EXPECT_GT(detail.at("provenance").at("particles"), 100);
  ASSERT_FALSE(detail.at("series").empty());
  const std::string series = detail.at("series")[0];

  auto csv = demcal("export " + std::to_string(point) + " --series " + series + " --format csv");
  ASSERT_EQ(csv.exit_status, 0) << csv.output;
  EXPECT_GT(std::count(csv.output.begin(), csv.output.end(), '\n'), 10) << csv.output.substr(0, 300);

  auto text = demcal("results " + std::to_string(study));
  EXPECT_NE(text.output.find("youngs_modulus"), std::string::npos) << text.output;

  // Identical work is done once: the same study again comes from the cache.
  ASSERT_EQ(demcal("submit " + study_file).exit_status, 0);
  auto again = demcal("run --format json");
  const auto cached = nlohmann::json::parse(again.output.substr(again.output.rfind('{')));
  EXPECT_EQ(cached.at("cached"), 2) << again.output;
  EXPECT_EQ(cached.at("done"), 0);
}

TEST_F(ServiceCommands, ARefusedStudyExitsTwoAndLeavesTheDatabaseByteIdentical) {
  ASSERT_EQ(demcal("submit " + write("ok.json", kTensileStudy)).exit_status, 0);
  const std::string before = read_bytes(db_);
  int refused = 0;
  for (const auto& entry : fs::directory_iterator(fs::path(DEMCAL_TEST_DATA_DIR) / "studies" / "malformed")) {
    if (entry.path().extension() != ".json") continue;
    auto r = demcal("submit " + entry.path().string());
    EXPECT_EQ(r.exit_status, 2) << entry.path() << "\n" << r.output;
    // One message that names the file.
    EXPECT_NE(r.output.find(entry.path().string()), std::string::npos) << r.output;
    ++refused;
  }
  EXPECT_GT(refused, 20);
  EXPECT_EQ(read_bytes(db_), before) << "a refused submit changed the database";
}

TEST_F(ServiceCommands, APointThatWouldBeRefusedWhenItRunsIsRefusedAtSubmit) {
  // Each study of tests/data/studies/refused-at-submit parses, but one of its points would be
  // refused by its scenario before the first step (Scenario::check): submit refuses the whole
  // study with that point's index, its values and the rule, and writes nothing.
  ASSERT_EQ(demcal("submit " + write("ok.json", kTensileStudy)).exit_status, 0);
  const std::string before = read_bytes(db_);
  int refused = 0;
  for (const auto& entry : fs::directory_iterator(fs::path(DEMCAL_TEST_DATA_DIR) / "studies" / "refused-at-submit")) {
    if (entry.path().extension() != ".json") continue;
    std::ifstream in(fs::path(entry.path()).replace_extension(".expected"));
    std::string expected;
    std::getline(in, expected);
    expected = expected.substr(expected.find(": ") + 2);  // the file's name is given in full below
    auto r = demcal("submit " + entry.path().string());
    EXPECT_EQ(r.exit_status, 2) << entry.path() << "\n" << r.output;
    EXPECT_NE(r.output.find(entry.path().string() + ": " + expected), std::string::npos) << r.output;
    ++refused;
  }
  EXPECT_GE(refused, 5);
  EXPECT_EQ(read_bytes(db_), before) << "a refused submit changed the database";
}

TEST_F(ServiceCommands, ARadiusSweepOfTheQuickCuttingSliceIsAcceptedAtEveryRadius) {
  // The slice's periodic width follows the radius (at least the cells the contact cut-off
  // needs), so a Latin hypercube over 60-100 um is accepted whole, as every point runs.
  auto r = demcal("submit " + write("radius.json", R"({"name": "radius", "scenario": "cutting", "preset": "quick",
    "sweep": {"lhs": {"samples": 8, "seed": 1, "ranges": {"particle_radius": ["60 um", "100 um"]}}}})") +
                  " --dry-run --format json");
  ASSERT_EQ(r.exit_status, 0) << r.output;
  EXPECT_EQ(nlohmann::json::parse(r.output).at("points").size(), 8u);
}

TEST_F(ServiceCommands, UnknownParameterGetsTheNearestNameSuggested) {
  auto r = demcal("submit " + write("typo.json", R"({"name": "t", "scenario": "tensile",
    "parameters": {"rod_modulos": 5e10}})"));
  EXPECT_EQ(r.exit_status, 2);
  EXPECT_NE(r.output.find("rod_modulus"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("parameters.rod_modulos"), std::string::npos) << r.output;
}

TEST_F(ServiceCommands, DryRunPrintsTheExpansionAndWritesNothing) {
  auto r = demcal("submit " + write("t.json", kTensileStudy) + " --dry-run --format json");
  ASSERT_EQ(r.exit_status, 0) << r.output;
  EXPECT_EQ(nlohmann::json::parse(r.output).at("points").size(), 2u);
  EXPECT_FALSE(fs::exists(db_));
}

TEST_F(ServiceCommands, QueryIsReadOnly) {
  ASSERT_EQ(demcal("submit " + write("t.json", kTensileStudy)).exit_status, 0);
  auto count = demcal("query \"SELECT count(*) AS n FROM points\" --format json");
  ASSERT_EQ(count.exit_status, 0) << count.output;
  EXPECT_EQ(nlohmann::json::parse(count.output)[0].at("n"), 2);
  const std::string before = read_bytes(db_);
  for (const char* sql : {"DELETE FROM points", "DROP TABLE points", "ATTACH DATABASE 'x.db' AS x",
                          "PRAGMA writable_schema=ON", "VACUUM INTO 'copy.db'"}) {
    auto r = demcal(std::string("query \"") + sql + "\"");
    EXPECT_EQ(r.exit_status, 2) << sql << ": " << r.output;
  }
  EXPECT_EQ(read_bytes(db_), before);
  EXPECT_FALSE(fs::exists(dir_ / "copy.db"));
}

TEST_F(ServiceCommands, CancelAndRetryMoveThePoints) {
  auto submit = demcal("submit " + write("t.json", kTensileStudy) + " --format json");
  const int study = nlohmann::json::parse(submit.output).at("study");
  auto cancel = demcal("cancel " + std::to_string(study));
  EXPECT_EQ(cancel.exit_status, 0) << cancel.output;
  EXPECT_NE(cancel.output.find("2 point(s) cancelled"), std::string::npos) << cancel.output;
  auto retry = demcal("retry " + std::to_string(study) + " --cancelled");
  EXPECT_NE(retry.output.find("2 point(s) queued again"), std::string::npos) << retry.output;
}

TEST_F(ServiceCommands, CommandsWithoutADatabaseSayWhereTheyLooked) {
  auto r = demcal("status");
  EXPECT_EQ(r.exit_status, 2);
  EXPECT_NE(r.output.find("no database at '" + db_ + "'"), std::string::npos) << r.output;
}

TEST_F(ServiceCommands, ScenariosDescribeListsDeclaredParameters) {
  auto r = run_demcal("scenarios --describe tensile --format json");
  ASSERT_EQ(r.exit_status, 0) << r.output;
  const auto j = nlohmann::json::parse(r.output);
  bool has_rod_modulus = false;
  for (const auto& p : j.at("parameters")) has_rod_modulus |= p.at("name") == "rod_modulus";
  EXPECT_TRUE(has_rod_modulus);
  EXPECT_TRUE(j.at("presets").contains("quick"));
  EXPECT_EQ(run_demcal("scenarios --describe tensil").exit_status, 2);
}

TEST_F(ServiceCommands, ScenariosDescribeShowsWhatEachPresetSets) {
  // Not only the presets' names: their values, so that "quick" is not a surprise.
  auto r = run_demcal("scenarios --describe charpy");
  ASSERT_EQ(r.exit_status, 0) << r.output;
  EXPECT_NE(r.output.find("  paper: bond_model = beam, bonded_contact = 1, max_strain_radius = 0.0004, "
                          "particle_radius = 0.0004, time_step_safety = 0.25\n"),
            std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("  quick: bond_model = beam,"), std::string::npos) << r.output;
}

// Four tensile points of different rod moduli (no two share a cache entry).
constexpr const char* kFourPoints = R"({
  "name": "tensile-four",
  "scenario": "tensile",
  "preset": "quick",
  "parameters": { "workpiece_length": "6 mm" },
  "sweep": { "grid": { "rod_modulus": ["40 GPa", "50 GPa", "60 GPa", "70 GPa"] } }
})";

nlohmann::json last_json_object(const std::string& text) { return nlohmann::json::parse(text.substr(text.rfind('{'))); }

TEST_F(ServiceCommands, TwoRunnersOnOneDatabaseRunEveryPointExactlyOnce) {
  ASSERT_EQ(demcal("submit " + write("four.json", kFourPoints)).exit_status, 0);
  const std::string bin = DEMCAL_BINARY;
  const std::string a = (dir_ / "a.json").string(), b = (dir_ / "b.json").string();
  const std::string both = "(" + bin + " run --jobs 1 --format json --db " + db_ + " > " + a + " 2>/dev/null & " +
                           bin + " run --jobs 1 --format json --db " + db_ + " > " + b + " 2>/dev/null; wait)";
  ASSERT_EQ(std::system(both.c_str()), 0);
  const auto ra = last_json_object(read_bytes(a)), rb = last_json_object(read_bytes(b));
  EXPECT_EQ(ra.at("done").get<int>() + rb.at("done").get<int>(), 4) << ra << rb;
  EXPECT_EQ(ra.at("failed").get<int>() + rb.at("failed").get<int>(), 0);
  auto q = demcal("query \"SELECT count(*) AS done, max(attempts) AS attempts FROM points WHERE state = 'done'\" "
                  "--format json");
  const auto row = nlohmann::json::parse(q.output)[0];
  EXPECT_EQ(row.at("done"), 4);
  EXPECT_EQ(row.at("attempts"), 1) << "a point ran twice";
}

TEST_F(ServiceCommands, KillDashNineAtRandomMomentsLosesNothingAndResumesToTheSameResults) {
  // Eight points, so that a run cannot finish between the first kills even on an idle machine.
  const std::string study = write("eight.json", R"({
    "name": "tensile-eight", "scenario": "tensile", "preset": "quick",
    "parameters": { "workpiece_length": "6 mm" },
    "sweep": { "grid": { "rod_modulus": ["40 GPa", "45 GPa", "50 GPa", "55 GPa", "60 GPa", "65 GPa", "70 GPa", "75 GPa"] } }
  })");
  // The reference: an uninterrupted run in another database.
  const std::string reference_db = (dir_ / "reference.db").string();
  ASSERT_EQ(run_demcal("submit " + study + " --db " + reference_db).exit_status, 0);
  ASSERT_EQ(run_demcal("run --jobs 2 --db " + reference_db).exit_status, 0);
  const auto reference = nlohmann::json::parse(run_demcal("results 1 --format json --db " + reference_db).output);

  ASSERT_EQ(demcal("submit " + study).exit_status, 0);
  const std::string bin = DEMCAL_BINARY;
  int kills = 0;
  for (int attempt = 0; attempt < 12; ++attempt) {
    auto status = nlohmann::json::parse(demcal("status 1 --format json").output);
    if (status.at("done") == 8) break;
    // Kills 0.1 to 0.4 s after the start, a different moment each time (start-up, claiming,
    // running, storing), in a fixed sequence so the test repeats.
    const double delay = 0.1 + 0.1 * (attempt % 4);
    const std::string cmd = bin + " run --jobs 2 --db " + db_ + " > /dev/null 2>&1 & pid=$!; sleep " +
                            std::to_string(delay) + "; kill -9 $pid 2>/dev/null && echo killed; wait $pid 2>/dev/null; true";
    FILE* pipe = popen(cmd.c_str(), "r");
    char buf[64] = {0};
    const bool killed = fgets(buf, sizeof buf, pipe) != nullptr;
    pclose(pipe);
    kills += killed ? 1 : 0;
  }
  EXPECT_GE(kills, 2) << "the runs finished before any kill: the test lost its point";
  auto resume = demcal("run --jobs 2 --format json");
  ASSERT_EQ(resume.exit_status, 0) << resume.output;
  const auto results = nlohmann::json::parse(demcal("results 1 --format json").output);
  ASSERT_EQ(results.size(), 8u);
  for (std::size_t i = 0; i < 8; ++i) {
    EXPECT_EQ(results[i].at("state"), "done");
    // Bit for bit the numbers of the uninterrupted run.
    EXPECT_EQ(results[i].at("youngs_modulus"), reference[i].at("youngs_modulus"));
    EXPECT_EQ(results[i].at("tensile_strength"), reference[i].at("tensile_strength"));
  }
  auto integrity = demcal("query \"PRAGMA integrity_check\" --format json");
  EXPECT_NE(integrity.output.find("ok"), std::string::npos) << integrity.output;
}


TEST_F(ServiceCommands, ResultsListTheErrorOfFailedPoints) {
  // end_time 1e-6 s leaves no sample in the elastic window: the scenario refuses the point.
  ASSERT_EQ(demcal("submit " + write("fails.json", R"({"name": "fails", "scenario": "tensile", "preset": "quick",
    "parameters": { "workpiece_length": "6 mm" }, "sweep": { "zip": { "end_time": [0, 1e-6] } }})")).exit_status, 0);
  EXPECT_EQ(demcal("run --jobs 2").exit_status, 1);
  auto table = demcal("results 1");
  EXPECT_NE(table.output.find(" error"), std::string::npos) << table.output;
  EXPECT_NE(table.output.find("only 0 samples fell in the elastic window"), std::string::npos) << table.output;
  const auto rows = nlohmann::json::parse(demcal("results 1 --format json").output);
  EXPECT_EQ(rows[1].at("state"), "failed");
  EXPECT_NE(rows[1].at("error").get<std::string>().find("elastic window"), std::string::npos) << rows;
}

}  // namespace
}  // namespace demcal
