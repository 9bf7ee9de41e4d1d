// `demcal run` never oversubscribes (issue 7): --jobs x --threads above the cores it may use is
// lowered, and says so. taskset gives the run one core whatever the machine has.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "cli/cli_test_support.h"

namespace demcal {
namespace {

using testing::run_demcal;

TEST(RunSplit, AnOversubscribingRequestIsLoweredToTheCoresAvailable) {
  if (std::system("command -v taskset > /dev/null 2>&1") != 0) GTEST_SKIP() << "no taskset";
  const testing::ScratchFolder dir("demcal_split");
  const std::string db = dir.file("split.db");
  ASSERT_EQ(run_demcal("submit " + dir.one_point_study() + " --db " + db).exit_status, 0);
  // run_demcal prefixes the binary; taskset needs to come first, so build the line by hand.
  const std::string line = "taskset -c 0 " + std::string(DEMCAL_BINARY) + " run --jobs 2 --threads 2 --format json --db " +
                           db + " 2>&1";
  FILE* pipe = popen(line.c_str(), "r");
  ASSERT_NE(pipe, nullptr);
  std::string output;
  char buffer[4096];
  std::size_t n = 0;
  while ((n = fread(buffer, 1, sizeof buffer, pipe)) > 0) output.append(buffer, n);
  EXPECT_EQ(pclose(pipe), 0) << output;
  EXPECT_NE(output.find("note: 2 job(s) x 2 thread(s) would oversubscribe the 1 core(s) available; running 1 x 1"),
            std::string::npos)
      << output;
  EXPECT_NE(output.find("\"done\":1"), std::string::npos) << output;
}

TEST(RunSplit, NegativeJobsAreAUsageError) {
  auto r = run_demcal("run --jobs -1 --db /nonexistent/x.db");
  EXPECT_EQ(r.exit_status, 2) << r.output;
  EXPECT_NE(r.output.find("--jobs and --threads must be positive"), std::string::npos) << r.output;
}

}  // namespace
}  // namespace demcal
