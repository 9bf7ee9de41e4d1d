#include "runner/process_pool.h"

#include <gtest/gtest.h>

#include <chrono>
#include <map>

#include "runner/test_scenarios.h"

namespace demcal::runner {
namespace {

using testing::probe_parameters;
using testing::probe_registry;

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
  for (int i = 1; i <= 6; ++i) jobs.push_back({i, "probe", probe_parameters(i), 0.0, 1});
  auto done = run_all(pool, jobs);
  ASSERT_EQ(done.size(), 6u);
  for (int i = 1; i <= 6; ++i) {
    const auto* out = std::get_if<solver::ScenarioOutput>(&done.at(i).result);
    ASSERT_NE(out, nullptr) << std::get<solver::ScenarioError>(done.at(i).result).message;
    EXPECT_EQ(out->scalars.at(0).value, 2.0 * i * i);
    EXPECT_EQ(out->series.at(0).values.at(1).at(2), 2.0 * i * i);
  }
}

TEST(ProcessPool, ASegfaultingPointFailsAloneAndTheOthersFinish) {
  ProcessPool pool(probe_registry(), 2);
  auto done = run_all(pool, {{1, "probe", probe_parameters(1), 0, 1},
                             {2, "probe", probe_parameters(2, /*mode=*/1), 0, 1},
                             {3, "probe", probe_parameters(3), 0, 1}});
  const auto& crashed = std::get<solver::ScenarioError>(done.at(2).result);
  EXPECT_EQ(crashed.message, "worker process killed by signal 11 (SIGSEGV)");
  EXPECT_TRUE(std::holds_alternative<solver::ScenarioOutput>(done.at(1).result));
  EXPECT_TRUE(std::holds_alternative<solver::ScenarioOutput>(done.at(3).result));
}

TEST(ProcessPool, AnExceptionBecomesThePointsError) {
  ProcessPool pool(probe_registry(), 1);
  auto done = run_all(pool, {{7, "probe", probe_parameters(1, /*mode=*/2), 0, 1}});
  EXPECT_EQ(std::get<solver::ScenarioError>(done.at(7).result).message,
            "scenario 'probe' threw: probe asked to throw");
}

TEST(ProcessPool, APointPastItsTimeoutIsStoppedAndReported) {
  ProcessPool pool(probe_registry(), 1);
  const auto t0 = std::chrono::steady_clock::now();
  auto done = run_all(pool, {{9, "probe", probe_parameters(1, /*mode=*/3, /*seconds=*/60), 0.3, 1}});
  const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_LT(elapsed, 5.0);
  EXPECT_NE(std::get<solver::ScenarioError>(done.at(9).result).message.find("timed out"), std::string::npos);
}

TEST(ProcessPool, ProgressOfALongPointIsReported) {
  ProcessPool pool(probe_registry(), 1);
  pool.start({4, "probe", probe_parameters(1, 3, 1.0), 0, 1});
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
  pool.start({1, "probe", probe_parameters(1, 3, 60), 0, 1});
  pool.start({2, "probe", probe_parameters(1, 3, 60), 0, 1});
  auto ids = pool.kill_all();
  std::sort(ids.begin(), ids.end());
  EXPECT_EQ(ids, (std::vector<std::int64_t>{1, 2}));
  EXPECT_EQ(pool.running(), 0);
}

}  // namespace
}  // namespace demcal::runner
