#include "runner/process_pool.h"

#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <map>
#include <set>

#include <unistd.h>

#include "db/series_file.h"
#include "runner/test_scenarios.h"

namespace demcal::runner {
namespace {

using testing::probe_parameters;
using testing::probe_registry;

PointJob job_of(std::int64_t id, solver::ParameterSet parameters, double timeout_s = 0.0) {
  PointJob job;
  job.point_id = id;
  job.scenario = "probe";
  job.parameters = std::move(parameters);
  job.timeout_s = timeout_s;
  return job;
}

std::map<std::int64_t, PointCompletion> run_all(ProcessPool& pool, std::vector<PointJob> jobs) {
  std::map<std::int64_t, PointCompletion> done;
  std::size_t next = 0;
  const std::size_t total = jobs.size();
  while (done.size() < total) {
    while (next < jobs.size() && pool.running() < pool.capacity()) pool.start(jobs[next++]);
    for (auto& c : pool.poll(1.0, nullptr)) done.emplace(c.point_id, std::move(c));
  }
  return done;
}

TEST(ProcessPool, RunsPointsInChildrenAndReturnsTheirResults) {
  ProcessPool pool(probe_registry(), 2);
  std::vector<PointJob> jobs;
  for (int i = 1; i <= 6; ++i) jobs.push_back(job_of(i, probe_parameters(i), 0.0));
  auto done = run_all(pool, jobs);
  ASSERT_EQ(done.size(), 6u);
  for (int i = 1; i <= 6; ++i) {
    const solver::ScenarioResult& result = done.at(i).result;
    ASSERT_TRUE(result.ok()) << result.error().message;
    EXPECT_EQ(result.value().scalars.at(0).value, 2.0 * i * i);
    EXPECT_EQ(result.value().series.at(0).values.at(1).at(2), 2.0 * i * i);
  }
}

TEST(ProcessPool, ASegfaultingPointFailsAloneAndTheOthersFinish) {
  ProcessPool pool(probe_registry(), 2);
  auto done = run_all(pool, {job_of(1, probe_parameters(1), 0),
                             job_of(2, probe_parameters(2, /*mode=*/1), 0),
                             job_of(3, probe_parameters(3), 0)});
  const auto& crashed = done.at(2).result.error();
  EXPECT_EQ(crashed.message, "worker process killed by signal 11 (SIGSEGV)");
  EXPECT_TRUE(done.at(1).result.ok());
  EXPECT_TRUE(done.at(3).result.ok());
}

TEST(ProcessPool, AnExceptionBecomesThePointsError) {
  ProcessPool pool(probe_registry(), 1);
  auto done = run_all(pool, {job_of(7, probe_parameters(1, /*mode=*/2), 0)});
  EXPECT_EQ(done.at(7).result.error().message,
            "scenario 'probe' threw: probe asked to throw");
}

TEST(ProcessPool, APointPastItsTimeoutIsStoppedAndReported) {
  ProcessPool pool(probe_registry(), 1);
  const auto t0 = std::chrono::steady_clock::now();
  auto done = run_all(pool, {job_of(9, probe_parameters(1, /*mode=*/3, /*seconds=*/60), 0.3)});
  const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_LT(elapsed, 5.0);
  EXPECT_NE(done.at(9).result.error().message.find("timed out"), std::string::npos);
}

TEST(ProcessPool, ProgressOfALongPointIsReported) {
  ProcessPool pool(probe_registry(), 1);
  pool.start(job_of(4, probe_parameters(1, 3, 1.0), 0));
  std::vector<PointProgress> progress;
  std::vector<PointCompletion> done;
  while (done.empty()) {
    for (auto& c : pool.poll(0.2, &progress)) done.push_back(std::move(c));
  }
  ASSERT_FALSE(progress.empty());
  EXPECT_EQ(progress.back().point_id, 4);
  EXPECT_DOUBLE_EQ(progress.back().end_time, 1.0);
  EXPECT_GT(progress.back().simulated_time, 0.0);
}

TEST(ProcessPool, KillAllStopsRunningPointsAndNamesThem) {
  ProcessPool pool(probe_registry(), 2);
  pool.start(job_of(1, probe_parameters(1, 3, 60), 0));
  pool.start(job_of(2, probe_parameters(1, 3, 60), 0));
  auto ids = pool.kill_all();
  std::sort(ids.begin(), ids.end());
  EXPECT_EQ(ids, (std::vector<std::int64_t>{1, 2}));
  EXPECT_EQ(pool.running(), 0);
}


TEST(ProcessPool, WorkersAreLongLivedAndRunManyPoints) {
  ProcessPool pool(probe_registry(), 2);
  std::vector<PointJob> jobs;
  for (int i = 1; i <= 20; ++i) jobs.push_back(job_of(i, probe_parameters(i, /*mode=*/5), 0));
  auto done = run_all(pool, jobs);
  std::set<double> pids;
  for (const auto& [id, c] : done) pids.insert(c.result.value().scalars.at(0).value);
  // Two workers ran the twenty points (not one child per point), and neither is this process.
  EXPECT_LE(pids.size(), 2u);
  EXPECT_EQ(pids.count(static_cast<double>(::getpid())), 0u);
}

TEST(ProcessPool, AWorkerThatCrashesIsReplacedAndTheNextPointsRun) {
  ProcessPool pool(probe_registry(), 1);
  auto before = run_all(pool, {job_of(1, probe_parameters(1, 5), 0)});
  auto crashed = run_all(pool, {job_of(2, probe_parameters(2, /*mode=*/1), 0)});
  EXPECT_EQ(crashed.at(2).result.error().message,
            "worker process killed by signal 11 (SIGSEGV)");
  auto after = run_all(pool, {job_of(3, probe_parameters(3, 5), 0), job_of(4, probe_parameters(4), 0)});
  const double pid_before = before.at(1).result.value().scalars.at(0).value;
  const double pid_after = after.at(3).result.value().scalars.at(0).value;
  EXPECT_NE(pid_before, pid_after);  // a fresh worker
  EXPECT_EQ(after.at(4).result.value().scalars.at(0).value, 2.0 * 4 * 4);
}

TEST(ProcessPool, AWorkerWritesTheSeriesFileUnderATemporaryName) {
  const std::string final_path = (std::filesystem::temp_directory_path() /
                                  ("demcal_pool_series_" + std::to_string(::getpid()) + ".h5"))
                                     .string();
  ProcessPool pool(probe_registry(), 1);
  PointJob job = job_of(5, probe_parameters(3));
  job.series_path = final_path;
  auto done = run_all(pool, {job});
  const auto& c = done.at(5);
  const auto& out = c.result.value();
  EXPECT_TRUE(out.series.empty());  // in the file, not in the message
  ASSERT_FALSE(c.series_file.empty());
  EXPECT_NE(c.series_file, final_path);
  EXPECT_FALSE(std::filesystem::exists(final_path));  // renaming is the runner's
  auto series = db::read_series(c.series_file, "curve");
  ASSERT_TRUE(series) << series.error().message;
  EXPECT_EQ(series->columns.at(1).values.at(2), 2.0 * 3 * 3);
  std::filesystem::remove(c.series_file);
}

}  // namespace
}  // namespace demcal::runner
