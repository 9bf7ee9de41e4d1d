#include <gtest/gtest.h>

#include <cmath>
#include <regex>
#include <string>

#include "cli/cli_test_support.h"

namespace demcal {
namespace {

using testing::run_demcal;

TEST(CliDemo, RunsTheBuiltInProblemAndClosesItsEnergyBook) {
  const auto r = run_demcal("demo --steps 3000");
  ASSERT_EQ(r.exit_status, 0) << r.output;
  std::smatch m;
  ASSERT_TRUE(std::regex_search(r.output, m, std::regex(R"(energy balance error: (\S+))"))) << r.output;
  EXPECT_LT(std::abs(std::stod(m[1].str())), 1e-3) << r.output;
  EXPECT_NE(r.output.find("stop reason: max_steps"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("steps: 3000"), std::string::npos) << r.output;
  EXPECT_TRUE(std::regex_search(r.output, std::regex(R"(rods: [1-9]\d*)"))) << r.output;
}

TEST(CliDemo, RefusesAZeroStepCountAsAUsageError) {
  const auto r = run_demcal("demo --steps 0");
  EXPECT_EQ(r.exit_status, 2) << r.output;
}

}  // namespace
}  // namespace demcal
