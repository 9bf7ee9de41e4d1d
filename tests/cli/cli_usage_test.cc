// What the command line says when it is used the way newcomers use it: no command, a query
// of a database that is not there, a study's plot without its axes.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>

#include "cli/cli_test_support.h"

namespace demcal {
namespace {

namespace fs = std::filesystem;
using testing::run_demcal;

// CLI11's idiom for a bare program is the help with exit 0 (what --help gives), not its
// "A subcommand is required" with a usage error.
TEST(CliUsage, BareDemcalPrintsTheHelpAndSucceeds) {
  auto bare = run_demcal("");
  EXPECT_EQ(bare.exit_status, 0) << bare.output;
  EXPECT_EQ(bare.output.find("A subcommand is required"), std::string::npos) << bare.output;
  EXPECT_NE(bare.output.find("Subcommands:"), std::string::npos) << bare.output;
  EXPECT_NE(bare.output.find("submit"), std::string::npos) << bare.output;
  EXPECT_EQ(bare.output, run_demcal("--help").output);
}

TEST(CliUsage, UnknownCommandIsStillAUsageError) {
  auto r = run_demcal("sumbit x.json");
  EXPECT_EQ(r.exit_status, 2) << r.output;
}

TEST(CliUsage, QueryOfAMissingDatabaseGivesTheMessageOtherCommandsGive) {
  const std::string db =
      (fs::temp_directory_path() / ("demcal_no_such_" + std::to_string(::getpid()) + ".db")).string();
  auto query = run_demcal("query \"SELECT 1\" --db " + db);
  auto status = run_demcal("status --db " + db);
  EXPECT_EQ(query.exit_status, 2) << query.output;
  EXPECT_EQ(query.output.find("unable to open"), std::string::npos) << query.output;
  EXPECT_NE(query.output.find("no database at '" + db + "'"), std::string::npos) << query.output;
  EXPECT_EQ(query.output, status.output);
  EXPECT_FALSE(fs::exists(db)) << "the query must not create it";
}

// `plot ID` alone is a calibration's plot; with only a study of that id, the user left out
// the axes (it said "no calibration 1").
TEST(CliUsage, PlotOfAStudyWithoutAxesAsksForXAndY) {
  const fs::path dir = fs::temp_directory_path() / ("demcal_plot_usage_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string db = (dir / "studies.db").string();
  const std::string study = std::string(DEMCAL_SOURCE_DIR) + "/studies/examples/charpy-max-strain-quick.json";
  ASSERT_EQ(run_demcal("submit " + study + " --db " + db).exit_status, 0);
  auto plot = run_demcal("plot 1 --db " + db + " -o " + (dir / "p.svg").string());
  EXPECT_EQ(plot.exit_status, 2) << plot.output;
  EXPECT_EQ(plot.output.find("no calibration"), std::string::npos) << plot.output;
  EXPECT_NE(plot.output.find("1 is a study, not a calibration: a study plot needs --x PARAM and --y RESULT"),
            std::string::npos)
      << plot.output;
  auto neither = run_demcal("plot 9 --db " + db);
  EXPECT_NE(neither.output.find("no calibration 9"), std::string::npos) << neither.output;
  fs::remove_all(dir);
}

}  // namespace
}  // namespace demcal
