#include <gtest/gtest.h>

#include <regex>

#include "cli/cli_test_support.h"

namespace demcal {
namespace {

using testing::run_demcal;

TEST(CliVersion, PrintsVersionAndCommit) {
  const auto r = run_demcal("--version");
  EXPECT_EQ(r.exit_status, 0) << r.output;
  EXPECT_TRUE(std::regex_search(r.output, std::regex(R"(^demcal \d+\.\d+\.\d+ \(commit [0-9a-f]{12}(-dirty)?|unknown\))")))
      << r.output;
}

TEST(CliVersion, UnknownCommandIsAUsageErrorWithStatus2) {
  const auto r = run_demcal("no-such-command");
  EXPECT_EQ(r.exit_status, 2) << r.output;
}

TEST(CliVersion, HelpListsTheCommandsAndExitsZero) {
  const auto r = run_demcal("--help");
  EXPECT_EQ(r.exit_status, 0) << r.output;
  EXPECT_NE(r.output.find("Usage"), std::string::npos) << r.output;
}

}  // namespace
}  // namespace demcal
