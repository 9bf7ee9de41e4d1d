#include "runner/job_runner.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include "db/series_file.h"
#include "runner/inline_executor.h"
#include "runner/process_pool.h"
#include "runner/study_submission.h"
#include "runner/test_scenarios.h"

namespace demcal::runner {
namespace {

namespace fs = std::filesystem;
using testing::probe_registry;

class JobRunnerTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("demcal_job_runner_" + std::to_string(::getpid()) + "_" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    auto store = db::Store::open((dir_ / "test.db").string());
    ASSERT_TRUE(store) << store.error().message;
    store_.emplace(std::move(store).value());
  }
  void TearDown() override {
    store_.reset();
    fs::remove_all(dir_);
  }

  // Writes a study file and submits it through the same path as `demcal submit`.
  std::int64_t submit(const std::string& json) {
    const auto path = dir_ / ("study" + std::to_string(++files_) + ".json");
    std::ofstream(path) << json;
    auto prepared = prepare_study(path.string(), probe_registry());
    if (auto* e = std::get_if<InputError>(&prepared)) {
      ADD_FAILURE() << e->message;
      return 0;
    }
    auto receipt = store_study(*store_, std::get<PreparedStudy>(prepared));
    if (auto* e = std::get_if<InputError>(&receipt)) {
      ADD_FAILURE() << e->message;
      return 0;
    }
    return std::get<SubmitReceiptView>(receipt).study_id;
  }

  RunSummary run(Executor& executor, RunOptions options = {}) {
    options.idle_poll_s = 0.01;
    options.progress_interval_s = 1e9;
    std::ostringstream progress;
    return run_queue(*store_, executor, probe_registry(), options, progress);
  }

  fs::path dir_;
  int files_ = 0;
  std::optional<db::Store> store_;
};

constexpr const char* kGrid = R"({"name": "probe-grid", "scenario": "probe",
  "sweep": {"grid": {"x": [1, 2, 3, 4]}}})";

TEST_F(JobRunnerTest, DrainsTheQueueAndStoresScalarsAndSeries) {
  const auto study = submit(kGrid);
  InlineExecutor inline_executor(probe_registry());
  const RunSummary s = run(inline_executor);
  EXPECT_EQ(s.done, 4);
  EXPECT_EQ(s.failed, 0);
  auto rows = store_->study_results(study);
  ASSERT_TRUE(rows);
  ASSERT_EQ(rows->size(), 4u);
  for (std::size_t i = 0; i < 4; ++i) {
    const double x = static_cast<double>(i + 1);
    EXPECT_EQ((*rows)[i].state, db::PointState::done);
    EXPECT_EQ((*rows)[i].results.at("y").value, 2 * x * x);
    auto point = store_->point((*rows)[i].point_id);
    ASSERT_TRUE(point);
    auto series = db::read_series(point->series_path, "curve");
    ASSERT_TRUE(series) << series.error().message;
    EXPECT_EQ(series->columns.at(1).values.at(2), 2 * x * x);
    EXPECT_EQ(series->columns.at(1).unit, "m^2");
  }
}

TEST_F(JobRunnerTest, AFailingPointIsRecordedAndTheStudyGoesOn) {
  const auto study = submit(R"({"name": "probe-fail", "scenario": "probe",
    "sweep": {"zip": {"x": [1, 2, 3], "mode": [0, 4, 0]}}})");
  InlineExecutor inline_executor(probe_registry());
  const RunSummary s = run(inline_executor);
  EXPECT_EQ(s.done, 2);
  EXPECT_EQ(s.failed, 1);
  auto rows = store_->study_results(study);
  ASSERT_TRUE(rows);
  EXPECT_EQ((*rows)[1].state, db::PointState::failed);
  EXPECT_EQ((*rows)[1].error, "x: refused by the probe");
}

TEST_F(JobRunnerTest, TheSameConfigurationInAnotherStudyComesFromTheCache) {
  submit(kGrid);
  InlineExecutor inline_executor(probe_registry());
  EXPECT_EQ(run(inline_executor).done, 4);
  const auto second = submit(R"({"name": "again", "scenario": "probe", "sweep": {"grid": {"x": [2, 3, 5]}}})");
  const RunSummary s = run(inline_executor);
  EXPECT_EQ(s.cached, 2);
  EXPECT_EQ(s.done, 1);
  auto rows = store_->study_results(second);
  ASSERT_TRUE(rows);
  EXPECT_TRUE((*rows)[0].cached_from.has_value());
  EXPECT_EQ((*rows)[0].results.at("y").value, 8.0);
  RunOptions no_cache;
  no_cache.use_cache = false;
  const auto third = submit(R"({"name": "forced", "scenario": "probe", "parameters": {"x": 2}})");
  EXPECT_EQ(run(inline_executor, no_cache).done, 1);
  EXPECT_FALSE(store_->study_results(third)->at(0).cached_from.has_value());
}

TEST_F(JobRunnerTest, ChildProcessesIsolateASegfaultingPoint) {
  const auto study = submit(R"({"name": "probe-crash", "scenario": "probe",
    "sweep": {"zip": {"x": [1, 2, 3, 4], "mode": [0, 1, 0, 0]}}})");
  ProcessPool pool(probe_registry(), 2);
  const RunSummary s = run(pool);
  EXPECT_EQ(s.done, 3);
  EXPECT_EQ(s.failed, 1);
  auto rows = store_->study_results(study);
  ASSERT_TRUE(rows);
  EXPECT_EQ((*rows)[1].error, "worker process killed by signal 11 (SIGSEGV)");
  EXPECT_EQ((*rows)[3].results.at("y").value, 32.0);
}

TEST_F(JobRunnerTest, APointPastTheTimeoutFailsWithTheReason) {
  const auto study = submit(R"({"name": "slow", "scenario": "probe",
    "parameters": {"mode": 3, "seconds": 60}})");
  ProcessPool pool(probe_registry(), 1);
  RunOptions options;
  options.timeout_s = 0.2;
  EXPECT_EQ(run(pool, options).failed, 1);
  EXPECT_NE(store_->study_results(study)->at(0).error.find("timed out"), std::string::npos);
}

TEST_F(JobRunnerTest, AStopRequestBeforeClaimingLeavesEveryPointQueued) {
  const auto study = submit(kGrid);
  InlineExecutor inline_executor(probe_registry());
  std::atomic<int> stop{1};
  RunOptions options;
  options.stop_requests = &stop;
  const RunSummary s = run(inline_executor, options);
  EXPECT_TRUE(s.interrupted);
  EXPECT_EQ(s.done, 0);
  EXPECT_EQ(store_->counts(study)->queued, 4);
}

TEST_F(JobRunnerTest, ASecondStopRequestPutsRunningPointsBackInTheQueue) {
  const auto study = submit(R"({"name": "slow2", "scenario": "probe",
    "sweep": {"zip": {"x": [1, 2], "mode": [3, 3], "seconds": [60, 60]}}})");
  ProcessPool pool(probe_registry(), 2);
  std::atomic<int> stop{0};
  RunOptions options;
  options.stop_requests = &stop;
  std::thread stopper([&] {
    // Give the runner time to claim and start both points, then ask twice.
    std::this_thread::sleep_for(std::chrono::milliseconds(500));
    stop.store(2);
  });
  const RunSummary s = run(pool, options);
  stopper.join();
  EXPECT_TRUE(s.interrupted);
  auto counts = store_->counts(study);
  EXPECT_EQ(counts->queued, 2);
  EXPECT_EQ(counts->running, 0);
  // Held in a local: a range-for over *temporary would read a destroyed Result.
  const auto points = store_->points_of(study);
  ASSERT_TRUE(points);
  for (const auto& p : *points) EXPECT_EQ(p.attempts, 0) << "a graceful release gives the attempt back";
}


TEST_F(JobRunnerTest, ProgressShowsCountsThroughputEtaAndALongPointsSimulatedTime) {
  // Two quick points, then one that runs 1.5 s (simulated time against its end time).
  submit(R"({"name": "probe-progress", "scenario": "probe",
    "sweep": {"zip": {"x": [1, 2, 3], "mode": [0, 0, 3], "seconds": [0, 0, 1.5]}}})");
  ProcessPool pool(probe_registry(), 1);
  RunOptions options;
  options.idle_poll_s = 0.01;
  options.progress_interval_s = 0.2;
  std::ostringstream plain;
  EXPECT_EQ(run_queue(*store_, pool, probe_registry(), options, plain).done, 3);
  const std::string text = plain.str();
  EXPECT_NE(text.find("progress: 2/3 done, 0 failed, 1 running, "), std::string::npos) << text;
  EXPECT_NE(text.find(" points/s, ETA "), std::string::npos) << text;
  EXPECT_NE(text.find("| point 3: t = "), std::string::npos) << text;
  EXPECT_NE(text.find(" of 1.5 s"), std::string::npos) << text;
  EXPECT_EQ(text.find('\r'), std::string::npos) << "plain lines when not a terminal";

  // On a terminal: one redrawn bar.
  submit(R"({"name": "probe-bar", "scenario": "probe", "sweep": {"zip": {"x": [7, 8], "mode": [3, 0], "seconds": [1.0, 0]}}})");
  options.progress_bar = true;
  std::ostringstream bar;
  EXPECT_EQ(run_queue(*store_, pool, probe_registry(), options, bar).done, 2);
  EXPECT_NE(bar.str().find("\r["), std::string::npos) << bar.str();
  EXPECT_NE(bar.str().find("] 5/5 done"), std::string::npos) << bar.str();
}

}  // namespace
}  // namespace demcal::runner
