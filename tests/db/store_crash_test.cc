#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <random>

#include "db/series_file.h"
#include "db/store.h"
#include "db_test_support.h"

namespace demcal::db {
namespace {

using testing::TempDir;

constexpr int kPoints = 200;
constexpr int kScalars = 10;

// What point idx must produce; any torn write would show as a missing or wrong value.
double expected_value(std::int64_t idx, int r) { return 1000.0 * static_cast<double>(idx) + r + 0.25; }

// A worker loop as the runner's would be: claim, write the series file, complete.
[[noreturn]] void drain(const std::string& path) {
  Result<Store> store = Store::open(path);
  if (!store.ok()) _exit(2);
  const WorkerId me = WorkerId::current();
  SeriesWriteOptions no_flush{false, false, {}};  // a process crash needs no flush (the kernel keeps the pages)
  for (;;) {
    Result<std::optional<PointRow>> p = store->claim_next(me, 600);
    if (!p.ok()) _exit(3);
    if (!p->has_value()) _exit(0);
    const PointRow& row = **p;
    Result<std::string> series_path = store->series_path_for(row.study_id, row.id);
    if (!series_path.ok()) _exit(4);
    Series s{"trace", {{"time", "s", {0, 1, 2}}, {"value", "J", {static_cast<double>(row.idx), 1, 2}}}};
    if (!write_series_file(*series_path, {s}, no_flush).ok()) _exit(5);
    std::vector<ResultValue> results;
    for (int r = 0; r < kScalars; ++r) results.push_back({"r" + std::to_string(r), expected_value(row.idx, r), "J"});
    if (!store->complete(row.id, me, results, testing::sample_provenance(), *series_path).ok()) _exit(6);
  }
}

// SIGKILL of a worker at random moments, several times, then a clean drain: every point is
// done once with all its results, its series file is readable, and the database is intact.
TEST(StoreCrash, SigkillAtRandomMomentsLosesNoFinishedResultAndResumesTheRest) {
  TempDir dir;
  const std::string path = dir.file("demcal.db");
  {
    Store store = testing::open_store(path);
    ASSERT_TRUE(store.submit_study(testing::sample_study(), testing::sample_points(kPoints)).ok());
  }
  std::mt19937 rng(12345);
  std::uniform_int_distribution<int> delay_us(5000, 40000);
  int killed = 0;
  for (int round = 0; round < 6; ++round) {
    const pid_t child = fork();
    ASSERT_GE(child, 0);
    if (child == 0) drain(path);
    usleep(static_cast<useconds_t>(delay_us(rng)));
    kill(child, SIGKILL);
    int status = 0;
    ASSERT_EQ(waitpid(child, &status, 0), child);
    if (WIFSIGNALED(status)) ++killed;
    else ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << "worker failed: " << status;
  }
  EXPECT_GT(killed, 0) << "no round was actually interrupted";
  {
    // The final, uninterrupted worker; the dead workers' claims come back at once (same host).
    const pid_t child = fork();
    ASSERT_GE(child, 0);
    if (child == 0) drain(path);
    int status = 0;
    ASSERT_EQ(waitpid(child, &status, 0), child);
    ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << "final worker failed: " << status;
  }
  Store store = testing::open_store(path);
  EXPECT_EQ(*store.integrity_check(), "ok");
  EXPECT_EQ(store.counts()->done, kPoints);
  Result<std::vector<PointRow>> points = store.points_of(1);
  ASSERT_TRUE(points.ok());
  for (const PointRow& p : *points) {
    Result<PointDetail> d = store.show_point(p.id);
    ASSERT_TRUE(d.ok());
    ASSERT_EQ(d->results.size(), static_cast<std::size_t>(kScalars)) << "point " << p.id;
    for (const ResultValue& r : d->results) {
      EXPECT_EQ(r.value, expected_value(p.idx, std::stoi(r.name.substr(1)))) << "point " << p.id << " " << r.name;
    }
    ASSERT_TRUE(d->provenance.has_value()) << "point " << p.id;
    Result<Series> s = read_series(p.series_path, "trace");
    ASSERT_TRUE(s.ok()) << s.error().message;
    EXPECT_EQ(s->columns[1].values[0], static_cast<double>(p.idx));
  }
  Result<std::int64_t> stale = remove_stale_series_temporaries(store.results_dir());
  ASSERT_TRUE(stale.ok());
  std::cout << "killed " << killed << " workers; removed " << *stale << " stale temporary series files\n";
}

}  // namespace
}  // namespace demcal::db
