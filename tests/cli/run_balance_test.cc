// `demcal run --balance` (issue 19): a point's threads deal their rows by the work model (the
// default) or by their measured busy times; anything else is a usage error naming the choices.
#include <gtest/gtest.h>

#include "cli/cli_test_support.h"

namespace demcal {
namespace {

using testing::run_demcal;

TEST(RunBalance, AMeasuredBalanceRunsAPointOnTwoThreadsToTheEnd) {
  const testing::ScratchFolder dir("demcal_balance");
  const std::string db = dir.file("balance.db");
  ASSERT_EQ(run_demcal("submit " + dir.one_point_study() + " --db " + db).exit_status, 0);
  const auto r = run_demcal("run --jobs 1 --threads 2 --balance measured --format json --db " + db);
  EXPECT_EQ(r.exit_status, 0) << r.output;
  EXPECT_NE(r.output.find("\"done\":1"), std::string::npos) << r.output;
}

TEST(RunBalance, AnUnknownBalanceIsAUsageErrorNamingTheChoices) {
  const auto r = run_demcal("run --balance fastest --db /nonexistent/x.db");
  EXPECT_NE(r.exit_status, 0) << r.output;
  EXPECT_NE(r.output.find("--balance"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("measured"), std::string::npos) << r.output;
}

}  // namespace
}  // namespace demcal
