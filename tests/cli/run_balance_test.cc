// `demcal run --balance` (issue 19): a point's threads deal their rows by the work model (the
// default) or by their measured busy times; anything else is a usage error naming the choices.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "cli/cli_test_support.h"

namespace demcal {
namespace {

namespace fs = std::filesystem;
using testing::run_demcal;

TEST(RunBalance, AMeasuredBalanceRunsAPointOnTwoThreadsToTheEnd) {
  const fs::path dir = fs::temp_directory_path() / ("demcal_balance_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string db = (dir / "balance.db").string(), study = (dir / "one.json").string();
  std::ofstream(study) << R"({ "name": "one", "scenario": "tensile", "preset": "quick",
    "parameters": { "workpiece_length": "6 mm" } })";
  ASSERT_EQ(run_demcal("submit " + study + " --db " + db).exit_status, 0);
  const auto r = run_demcal("run --jobs 1 --threads 2 --balance measured --format json --db " + db);
  EXPECT_EQ(r.exit_status, 0) << r.output;
  EXPECT_NE(r.output.find("\"done\":1"), std::string::npos) << r.output;
  fs::remove_all(dir);
}

TEST(RunBalance, AnUnknownBalanceIsAUsageErrorNamingTheChoices) {
  const auto r = run_demcal("run --balance fastest --db /nonexistent/x.db");
  EXPECT_NE(r.exit_status, 0) << r.output;
  EXPECT_NE(r.output.find("--balance"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("measured"), std::string::npos) << r.output;
}

}  // namespace
}  // namespace demcal
