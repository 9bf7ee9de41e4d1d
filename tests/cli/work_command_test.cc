// `demcal work` (issue 5): serves new submissions until stopped. A study submitted while it
// runs is picked up and finished; a second one too; SIGINT and SIGTERM stop it cleanly (exit
// 0, its summary printed, no point left running, the database intact).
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
using testing::run_demcal;

constexpr const char* kStudy = R"({
  "name": "tensile-work", "scenario": "tensile", "preset": "quick",
  "parameters": { "workpiece_length": "6 mm" },
  "sweep": { "grid": { "rod_modulus": ["40 GPa", "60 GPa"] } }
})";

class WorkCommand : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("demcal_work_" + std::to_string(::getpid()) + "_" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    db_ = (dir_ / "service.db").string();
  }
  void TearDown() override { fs::remove_all(dir_); }
  nlohmann::json status() {
    auto s = run_demcal("status --format json --db " + db_);
    return nlohmann::json::parse(s.output, nullptr, false);
  }
  // Points in `state` over all studies (status without a study lists one object per study).
  int count(const char* state) {
    auto s = status();
    if (!s.is_array()) return -1;
    int n = 0;
    for (const auto& study : s) n += study.at(state).get<int>();
    return n;
  }
  std::string submit(const std::string& name, const std::string& modulus) {
    std::string text = kStudy;
    text.replace(text.find("tensile-work"), 12, name);
    text.replace(text.find("40 GPa"), 6, modulus);
    const auto path = dir_ / (name + ".json");
    std::ofstream(path) << text;
    return run_demcal("submit " + path.string() + " --db " + db_).output;
  }

  fs::path dir_;
  std::string db_;
};

void stop_with(int signal_number, WorkCommand& test, const std::string& db, const fs::path& dir) {
  (void)test;
  const std::string log = (dir / ("work-" + std::to_string(signal_number) + ".log")).string();
  const pid_t pid = testing::start_demcal({"work", "--jobs", "1", "--db", db}, log);
  ASSERT_GT(pid, 0);
  // Idle with an empty queue: it keeps waiting (does not exit like `run`).
  std::this_thread::sleep_for(std::chrono::milliseconds(1500));
  ASSERT_EQ(testing::wait_demcal(pid, 0.01), -1) << "work exited with nothing to do: " << testing::read_text(log);
  ::kill(pid, signal_number);
  const int exit_status = testing::wait_demcal(pid, 30);
  EXPECT_EQ(exit_status, 0) << testing::read_text(log);
  EXPECT_NE(testing::read_text(log).find("done "), std::string::npos) << testing::read_text(log);
}

TEST_F(WorkCommand, ServesSubmissionsMadeWhileItRunsUntilStopped) {
  const std::string log = (dir_ / "work.log").string();
  const pid_t pid = testing::start_demcal({"work", "--jobs", "1", "--db", db_}, log);
  ASSERT_GT(pid, 0);
  // It creates the database if there is none and waits for work.
  ASSERT_TRUE(testing::eventually([&] { return fs::exists(db_); }, 20)) << testing::read_text(log);
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  ASSERT_EQ(testing::wait_demcal(pid, 0.01), -1) << "work exited: " << testing::read_text(log);

  ASSERT_NE(submit("first", "40 GPa").find("queued"), std::string::npos);
  EXPECT_TRUE(testing::eventually([&] { return count("done") == 2; }, 120)) << status() << testing::read_text(log);
  // Still serving: a second study submitted later is picked up too.
  ASSERT_EQ(testing::wait_demcal(pid, 0.01), -1) << "work exited after the first study: " << testing::read_text(log);
  ASSERT_NE(submit("second", "50 GPa").find("queued"), std::string::npos);
  EXPECT_TRUE(testing::eventually([&] { return count("done") == 4; }, 120)) << status() << testing::read_text(log);

  // Ctrl-C: a clean stop, the summary counts what it did, nothing left running.
  ::kill(pid, SIGINT);
  EXPECT_EQ(testing::wait_demcal(pid, 30), 0) << testing::read_text(log);
  const std::string out = testing::read_text(log);
  // The second study's 60 GPa point is the first's: it came from the cache.
  EXPECT_NE(out.find("done 3, failed 0, cached 1"), std::string::npos) << out;
  EXPECT_EQ(count("running"), 0);
  EXPECT_EQ(count("queued"), 0);
  auto integrity = run_demcal("query \"PRAGMA integrity_check\" --format json --db " + db_);
  EXPECT_NE(integrity.output.find("ok"), std::string::npos) << integrity.output;
}

TEST_F(WorkCommand, StopsCleanlyOnSigterm) { stop_with(SIGTERM, *this, db_, dir_); }

TEST_F(WorkCommand, StopsCleanlyOnSigint) { stop_with(SIGINT, *this, db_, dir_); }

TEST_F(WorkCommand, SigtermWhileAPointRunsLetsItFinishAndStores) {
  ASSERT_NE(submit("one", "40 GPa").find("queued"), std::string::npos);
  const std::string log = (dir_ / "work.log").string();
  const pid_t pid = testing::start_demcal({"work", "--jobs", "1", "--db", db_}, log);
  ASSERT_TRUE(testing::eventually([&] { return count("running") >= 1 || count("done") >= 1; }, 60));
  ::kill(pid, SIGTERM);
  EXPECT_EQ(testing::wait_demcal(pid, 120), 0) << testing::read_text(log);
  // The running point finished and was stored, or was put back: never left 'running'.
  EXPECT_EQ(count("running"), 0) << status();
  EXPECT_GE(count("done"), 1) << status() << testing::read_text(log);
}

}  // namespace
}  // namespace demcal
