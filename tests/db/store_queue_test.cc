#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <iostream>
#include <set>
#include <thread>

#include "db/store.h"
#include "db_test_support.h"

namespace demcal::db {
namespace {

using testing::FakeClock;
using testing::open_store;
using testing::sample_points;
using testing::sample_provenance;
using testing::sample_study;
using testing::TempDir;

const WorkerId kWorkerA{"testhost-a", 1001};
const WorkerId kWorkerB{"testhost-b", 1002};

std::optional<PointRow> claim(Store& store, const WorkerId& worker, double lease_s = 60,
                              std::optional<std::int64_t> study = std::nullopt) {
  Result<std::optional<PointRow>> claimed = store.claim_next(worker, lease_s, study);
  EXPECT_TRUE(claimed.ok()) << claimed.error().message;
  return claimed.ok() ? *claimed : std::nullopt;
}

TEST(StoreQueue, ClaimTakesPointsInIndexOrderAndLeasesThem) {
  TempDir dir;
  FakeClock clock;
  Store store = open_store(dir.file("demcal.db"), &clock);
  ASSERT_TRUE(store.submit_study(sample_study(), sample_points(3)).ok());
  for (int i = 0; i < 3; ++i) {
    std::optional<PointRow> p = claim(store, kWorkerA, 30);
    ASSERT_TRUE(p);
    EXPECT_EQ(p->idx, i);
    EXPECT_EQ(p->state, PointState::running);
    EXPECT_EQ(p->worker, "testhost-a:1001");
    EXPECT_EQ(p->attempts, 1);
    EXPECT_DOUBLE_EQ(*p->lease_until, *clock.now + 30);
  }
  EXPECT_FALSE(claim(store, kWorkerA));
  EXPECT_EQ(store.counts()->running, 3);
}

TEST(StoreQueue, ClaimCanBeLimitedToOneStudy) {
  TempDir dir;
  Store store = open_store(dir.file("demcal.db"));
  const std::int64_t first = store.submit_study(sample_study("a"), sample_points(2))->study_id;
  const std::int64_t second = store.submit_study(sample_study("b"), sample_points(2))->study_id;
  std::optional<PointRow> p = claim(store, kWorkerA, 60, second);
  ASSERT_TRUE(p);
  EXPECT_EQ(p->study_id, second);
  EXPECT_EQ(store.counts(first)->queued, 2);
}

TEST(StoreQueue, NonPositiveLeaseIsRefused) {
  TempDir dir;
  Store store = open_store(dir.file("demcal.db"));
  Result<std::optional<PointRow>> claimed = store.claim_next(kWorkerA, 0);
  ASSERT_FALSE(claimed.ok());
  EXPECT_EQ(claimed.error().kind, DbErrorKind::invalid_argument);
}

TEST(StoreQueue, TwoThreadsWithTheirOwnConnectionsNeverClaimThePointTwice) {
  TempDir dir;
  const std::string path = dir.file("demcal.db");
  constexpr int kPoints = 500;
  {
    Store store = open_store(path);
    ASSERT_TRUE(store.submit_study(sample_study(), sample_points(kPoints)).ok());
  }
  std::vector<std::vector<std::int64_t>> claimed(2);
  std::atomic<int> errors{0};
  std::atomic<int> ready{0};
  std::atomic<int> first_claims{0};
  std::vector<std::thread> threads;
  for (int t = 0; t < 2; ++t) {
    threads.emplace_back([&, t] {
      Result<Store> store = Store::open(path);
      ++ready;
      if (!store.ok()) { ++errors; return; }
      while (ready.load() < 2) std::this_thread::yield();  // start together: real contention
      const WorkerId me{"testhost", 2000 + t};
      for (;;) {
        Result<std::optional<PointRow>> p = store->claim_next(me, 600);
        if (!p.ok()) { ++errors; return; }
        if (!p->has_value()) return;
        claimed[t].push_back((*p)->id);
        if (claimed[t].size() == 1) {
          // Each thread waits (holding no lock) until the other has its first point too, so
          // both take part whatever the scheduler does: SQLite's busy handler backs off in
          // sleeps of up to 100 ms, and under a sanitizer one thread could otherwise drain
          // the whole queue while the other sleeps (seen once: 0 / 500).
          ++first_claims;
          const auto give_up = std::chrono::steady_clock::now() + std::chrono::seconds(60);
          while (first_claims.load() < 2 && errors.load() == 0 && std::chrono::steady_clock::now() < give_up) {
            std::this_thread::yield();
          }
        }
        // The "work" between claim and complete leaves the lock free part of the time, as a
        // real point does; without it one thread can win every lock race.
        std::this_thread::sleep_for(std::chrono::microseconds(200));
        if (!store->complete((*p)->id, me, {{"x", 1.0, "m"}}, sample_provenance(), "").ok()) ++errors;
      }
    });
  }
  for (std::thread& t : threads) t.join();
  EXPECT_EQ(errors.load(), 0);
  std::multiset<std::int64_t> all(claimed[0].begin(), claimed[0].end());
  all.insert(claimed[1].begin(), claimed[1].end());
  EXPECT_EQ(all.size(), static_cast<std::size_t>(kPoints));
  EXPECT_EQ(std::set<std::int64_t>(all.begin(), all.end()).size(), static_cast<std::size_t>(kPoints));
  // Both took part (otherwise the test proved nothing about concurrency); guaranteed by the
  // wait after the first claim, so a failure here means a claim was lost or refused.
  EXPECT_GT(claimed[0].size(), 0u);
  EXPECT_GT(claimed[1].size(), 0u);
  std::cout << "claims per thread: " << claimed[0].size() << " / " << claimed[1].size() << "\n";
  Store store = open_store(path);
  EXPECT_EQ(store.counts()->done, kPoints);
  EXPECT_EQ(*store.integrity_check(), "ok");
}

TEST(StoreQueue, ExpiredLeaseGoesBackToTheQueue) {
  TempDir dir;
  FakeClock clock;
  Store store = open_store(dir.file("demcal.db"), &clock);
  ASSERT_TRUE(store.submit_study(sample_study(), sample_points(1)).ok());
  std::optional<PointRow> p = claim(store, kWorkerA, 30);
  ASSERT_TRUE(p);
  clock.advance(29);
  EXPECT_FALSE(claim(store, kWorkerB)) << "lease still valid";
  clock.advance(2);
  std::optional<PointRow> again = claim(store, kWorkerB);
  ASSERT_TRUE(again);
  EXPECT_EQ(again->id, p->id);
  EXPECT_EQ(again->worker, kWorkerB.to_string());
  EXPECT_EQ(again->attempts, 2);
  // The former holder has lost it: its results are refused.
  Status late = store.complete(p->id, kWorkerA, {{"x", 1, "m"}}, sample_provenance(), "");
  ASSERT_FALSE(late.ok());
  EXPECT_EQ(late.error().kind, DbErrorKind::lease_lost);
  EXPECT_NE(late.error().message.find("testhost-b:1002"), std::string::npos) << late.error().message;
}

TEST(StoreQueue, HeartbeatExtendsTheLease) {
  TempDir dir;
  FakeClock clock;
  Store store = open_store(dir.file("demcal.db"), &clock);
  ASSERT_TRUE(store.submit_study(sample_study(), sample_points(1)).ok());
  std::optional<PointRow> p = claim(store, kWorkerA, 30);
  ASSERT_TRUE(p);
  for (int i = 0; i < 5; ++i) {
    clock.advance(20);
    ASSERT_TRUE(store.heartbeat(p->id, kWorkerA, 30).ok());
    EXPECT_EQ(store.reclaim().value(), 0);
  }
  Result<PointRow> row = store.point(p->id);
  EXPECT_DOUBLE_EQ(*row->heartbeat_at, *clock.now);
  EXPECT_DOUBLE_EQ(*row->lease_until, *clock.now + 30);
  Status other = store.heartbeat(p->id, kWorkerB, 30);
  ASSERT_FALSE(other.ok());
  EXPECT_EQ(other.error().kind, DbErrorKind::lease_lost);
  clock.advance(31);
  EXPECT_EQ(store.reclaim().value(), 1);
  EXPECT_EQ(store.heartbeat(p->id, kWorkerA, 30).error().kind, DbErrorKind::lease_lost);
}

TEST(StoreQueue, LeaseOfADeadProcessOnThisHostIsTakenBackAtOnce) {
  TempDir dir;
  FakeClock clock;
  Store store = open_store(dir.file("demcal.db"), &clock);
  ASSERT_TRUE(store.submit_study(sample_study(), sample_points(1)).ok());
  const pid_t child = fork();
  if (child == 0) _exit(0);
  ASSERT_GT(child, 0);
  int status = 0;
  ASSERT_EQ(waitpid(child, &status, 0), child);  // reaped: the pid no longer exists
  WorkerId dead = WorkerId::current();
  dead.pid = child;
  std::optional<PointRow> p = claim(store, dead, 3600);
  ASSERT_TRUE(p);
  // A live process of this host and a process of another host keep their leases.
  std::optional<PointRow> taken = claim(store, WorkerId::current());
  ASSERT_TRUE(taken) << "the dead worker's point is claimable without waiting for its lease";
  EXPECT_EQ(taken->id, p->id);
  EXPECT_EQ(taken->attempts, 2);
}

TEST(StoreQueue, LeaseOfALiveProcessOrAnotherHostIsKept) {
  TempDir dir;
  FakeClock clock;
  Store store = open_store(dir.file("demcal.db"), &clock);
  ASSERT_TRUE(store.submit_study(sample_study(), sample_points(2)).ok());
  WorkerId live = WorkerId::current();
  live.pid = getppid();  // exists
  ASSERT_TRUE(claim(store, live, 3600));
  WorkerId remote{"some-other-host", 1};
  ASSERT_TRUE(claim(store, remote, 3600));
  EXPECT_EQ(store.reclaim().value(), 0);
  EXPECT_EQ(store.counts()->running, 2);
}

TEST(StoreQueue, CompleteStoresResultsAndProvenanceOnlyForTheLeaseHolder) {
  TempDir dir;
  FakeClock clock;
  Store store = open_store(dir.file("demcal.db"), &clock);
  ASSERT_TRUE(store.submit_study(sample_study(), sample_points(1)).ok());
  std::optional<PointRow> p = claim(store, kWorkerA);
  ASSERT_TRUE(p);
  const std::string series = store.series_path_for(p->study_id, p->id).value();
  Status wrong = store.complete(p->id, kWorkerB, {{"absorbed_energy", 1, "J"}}, sample_provenance(), series);
  ASSERT_FALSE(wrong.ok());
  EXPECT_EQ(wrong.error().kind, DbErrorKind::lease_lost);
  EXPECT_TRUE(store.show_point(p->id)->results.empty());
  clock.advance(5);
  Status ok = store.complete(p->id, kWorkerA, {{"absorbed_energy", 6.99, "J"}, {"peak_force", 12.5, "N"}},
                             sample_provenance(), series);
  ASSERT_TRUE(ok.ok()) << ok.error().message;
  Result<PointDetail> detail = store.show_point(p->id);
  ASSERT_TRUE(detail.ok());
  EXPECT_EQ(detail->point.state, PointState::done);
  EXPECT_DOUBLE_EQ(*detail->point.finished_at, *clock.now);
  EXPECT_EQ(detail->point.series_path, series);
  ASSERT_EQ(detail->results.size(), 2u);
  EXPECT_EQ(detail->results[0].name, "absorbed_energy");
  EXPECT_EQ(detail->results[0].value, 6.99);
  EXPECT_EQ(detail->results[0].unit, "J");
  ASSERT_TRUE(detail->provenance);
  EXPECT_EQ(detail->provenance->git_commit, "abc123");
  EXPECT_EQ(detail->provenance->steps, 20000);
  EXPECT_EQ(detail->provenance->stop_reason, "end time reached");
  // Done is final: a second complete is refused.
  EXPECT_EQ(store.complete(p->id, kWorkerA, {}, sample_provenance(), "").error().kind, DbErrorKind::lease_lost);
}

TEST(StoreQueue, SeriesPathIsStoredRelativeToTheDatabaseFolder) {
  TempDir dir;
  const std::string path = dir.file("demcal.db");
  std::int64_t id = 0;
  std::string series;
  {
    Store store = open_store(path);
    ASSERT_TRUE(store.submit_study(sample_study(), sample_points(1)).ok());
    std::optional<PointRow> p = claim(store, kWorkerA);
    series = store.series_path_for(p->study_id, p->id).value();
    EXPECT_EQ(series, dir.file("demcal.db.results/study-1/point-1.h5"));
    ASSERT_TRUE(store.complete(p->id, kWorkerA, {}, sample_provenance(), series).ok());
    id = p->id;
  }
  // Moving database and results folder together keeps the link.
  const std::string moved_dir = dir.file("moved");
  std::filesystem::create_directories(moved_dir);
  std::filesystem::rename(path, moved_dir + "/demcal.db");
  Store store = open_store(moved_dir + "/demcal.db");
  EXPECT_EQ(store.point(id)->series_path, moved_dir + "/demcal.db.results/study-1/point-1.h5");
}

TEST(StoreQueue, FailRecordsTheErrorAndRetryPutsFailedPointsBack) {
  TempDir dir;
  Store store = open_store(dir.file("demcal.db"));
  const std::int64_t study = store.submit_study(sample_study(), sample_points(2))->study_id;
  std::optional<PointRow> p = claim(store, kWorkerA);
  EXPECT_EQ(store.fail(p->id, kWorkerB, "nope").error().kind, DbErrorKind::lease_lost);
  ASSERT_TRUE(store.fail(p->id, kWorkerA, "diverged at step 120: kinetic energy is NaN").ok());
  Result<PointRow> failed = store.point(p->id);
  EXPECT_EQ(failed->state, PointState::failed);
  EXPECT_EQ(failed->error, "diverged at step 120: kinetic energy is NaN");
  EXPECT_EQ(store.counts(study)->failed, 1);
  EXPECT_EQ(store.retry_failed(study).value(), 1);
  Result<PointRow> requeued = store.point(p->id);
  EXPECT_EQ(requeued->state, PointState::queued);
  EXPECT_TRUE(requeued->error.empty());
  EXPECT_EQ(store.retry_failed(study).value(), 0);
  EXPECT_EQ(store.retry_failed(4242).error().kind, DbErrorKind::not_found);
}

TEST(StoreQueue, ReleaseGivesThePointBackWithoutCountingAnAttempt) {
  TempDir dir;
  Store store = open_store(dir.file("demcal.db"));
  ASSERT_TRUE(store.submit_study(sample_study(), sample_points(1)).ok());
  std::optional<PointRow> p = claim(store, kWorkerA);
  EXPECT_EQ(store.release(p->id, kWorkerB).error().kind, DbErrorKind::lease_lost);
  ASSERT_TRUE(store.release(p->id, kWorkerA).ok());
  std::optional<PointRow> again = claim(store, kWorkerB);
  ASSERT_TRUE(again);
  EXPECT_EQ(again->id, p->id);
  EXPECT_EQ(again->attempts, 1);
}

TEST(StoreQueue, CancelStopsQueuedAndRunningPointsAndRetryCanBringThemBack) {
  TempDir dir;
  Store store = open_store(dir.file("demcal.db"));
  const std::int64_t study = store.submit_study(sample_study(), sample_points(4))->study_id;
  std::optional<PointRow> done = claim(store, kWorkerA);
  ASSERT_TRUE(store.complete(done->id, kWorkerA, {}, sample_provenance(), "").ok());
  std::optional<PointRow> running = claim(store, kWorkerA);
  EXPECT_EQ(store.cancel(study).value(), 3);
  StateCounts counts = store.counts(study).value();
  EXPECT_EQ(counts.done, 1);
  EXPECT_EQ(counts.cancelled, 3);
  EXPECT_FALSE(claim(store, kWorkerB));
  // The worker of the cancelled running point finds out.
  EXPECT_EQ(store.heartbeat(running->id, kWorkerA, 60).error().kind, DbErrorKind::lease_lost);
  EXPECT_EQ(store.retry_failed(study).value(), 0);
  EXPECT_EQ(store.retry_failed(study, /*include_cancelled=*/true).value(), 3);
  EXPECT_EQ(store.counts(study)->queued, 3);
}

TEST(StoreQueue, MaxAttemptsFailsAPointWhoseWorkerKeepsVanishing) {
  TempDir dir;
  FakeClock clock;
  StoreOptions options;
  options.max_attempts = 2;
  Store store = open_store(dir.file("demcal.db"), &clock, options);
  ASSERT_TRUE(store.submit_study(sample_study(), sample_points(1)).ok());
  ASSERT_TRUE(claim(store, kWorkerA, 10));
  clock.advance(11);
  ASSERT_TRUE(claim(store, kWorkerB, 10));
  clock.advance(11);
  EXPECT_FALSE(claim(store, kWorkerA, 10));
  Result<std::vector<PointRow>> points = store.points_of(1);
  EXPECT_EQ((*points)[0].state, PointState::failed);
  EXPECT_NE((*points)[0].error.find("2 times"), std::string::npos) << (*points)[0].error;
}

TEST(StoreCache, DonePointWithTheSameHashInAnotherStudyIsReused) {
  TempDir dir;
  Store store = open_store(dir.file("demcal.db"));
  ASSERT_TRUE(store.submit_study(sample_study("first"), sample_points(1, "hash-")).ok());
  std::optional<PointRow> original = claim(store, kWorkerA);
  const std::string series = store.series_path_for(original->study_id, original->id).value();
  ASSERT_TRUE(store.complete(original->id, kWorkerA, {{"absorbed_energy", 7.25, "J"}}, sample_provenance(), series)
                  .ok());
  EXPECT_FALSE(store.find_cached("hash-unknown")->has_value());

  const std::int64_t second = store.submit_study(sample_study("second"), sample_points(1, "hash-"))->study_id;
  std::optional<PointRow> copy = claim(store, kWorkerB);
  ASSERT_TRUE(copy);
  Result<std::optional<PointRow>> hit = store.find_cached(copy->config_hash);
  ASSERT_TRUE(hit.ok() && hit->has_value());
  EXPECT_EQ((*hit)->id, original->id);
  ASSERT_TRUE(store.complete_from_cache(copy->id, kWorkerB, (*hit)->id).ok());
  Result<PointDetail> detail = store.show_point(copy->id);
  EXPECT_EQ(detail->point.state, PointState::done);
  EXPECT_EQ(detail->point.cached_from, original->id);
  EXPECT_EQ(detail->point.series_path, series);
  ASSERT_EQ(detail->results.size(), 1u);
  EXPECT_EQ(detail->results[0].value, 7.25);
  ASSERT_TRUE(detail->provenance);
  Result<std::vector<PointResults>> rows = store.study_results(second);
  ASSERT_EQ(rows->size(), 1u);
  EXPECT_EQ((*rows)[0].results.at("absorbed_energy").unit, "J");
  EXPECT_EQ(store.result_names(second).value(), std::vector<std::string>{"absorbed_energy"});

  // A copy of a copy points at the original.
  ASSERT_TRUE(store.submit_study(sample_study("third"), sample_points(1, "hash-")).ok());
  std::optional<PointRow> third = claim(store, kWorkerA);
  ASSERT_TRUE(store.complete_from_cache(third->id, kWorkerA, copy->id).ok());
  EXPECT_EQ(store.point(third->id)->cached_from, original->id);
}

TEST(StoreCache, SourceWithAnotherHashOrNotDoneIsRefused) {
  TempDir dir;
  Store store = open_store(dir.file("demcal.db"));
  ASSERT_TRUE(store.submit_study(sample_study(), sample_points(3)).ok());
  std::optional<PointRow> a = claim(store, kWorkerA);
  std::optional<PointRow> b = claim(store, kWorkerA);
  EXPECT_EQ(store.complete_from_cache(b->id, kWorkerA, a->id).error().kind, DbErrorKind::invalid_argument);
  ASSERT_TRUE(store.complete(a->id, kWorkerA, {}, sample_provenance(), "").ok());
  EXPECT_EQ(store.complete_from_cache(b->id, kWorkerA, a->id).error().kind, DbErrorKind::invalid_argument);
  EXPECT_EQ(store.point(b->id)->state, PointState::running);
}

TEST(StoreResults, StudyResultsGiveOneRowPerPointWithItsResults) {
  TempDir dir;
  Store store = open_store(dir.file("demcal.db"));
  const std::int64_t study = store.submit_study(sample_study(), sample_points(3))->study_id;
  std::optional<PointRow> p0 = claim(store, kWorkerA);
  std::optional<PointRow> p1 = claim(store, kWorkerA);
  ASSERT_TRUE(store.complete(p0->id, kWorkerA, {{"e", 1, "J"}, {"f", 2, "N"}}, sample_provenance(), "").ok());
  ASSERT_TRUE(store.fail(p1->id, kWorkerA, "boom").ok());
  Result<std::vector<PointResults>> rows = store.study_results(study);
  ASSERT_TRUE(rows.ok());
  ASSERT_EQ(rows->size(), 3u);
  EXPECT_EQ((*rows)[0].state, PointState::done);
  EXPECT_EQ((*rows)[0].results.size(), 2u);
  EXPECT_EQ((*rows)[0].results.at("f").value, 2);
  EXPECT_EQ((*rows)[0].parameters_json, sample_points(1)[0].parameters_json);
  EXPECT_EQ((*rows)[1].state, PointState::failed);
  EXPECT_EQ((*rows)[1].error, "boom");
  EXPECT_TRUE((*rows)[2].results.empty());
  EXPECT_EQ(store.study_results(77).error().kind, DbErrorKind::not_found);
}

TEST(StoreQueue, CheckpointPathIsHandedToTheNextHolderAndClearedOnCompletion) {
  TempDir dir;
  FakeClock clock;
  Store store = open_store(dir.file("demcal.db"), &clock);
  ASSERT_TRUE(store.submit_study(sample_study(), sample_points(1)).ok());
  std::optional<PointRow> p = claim(store, kWorkerA, 10);
  const std::string checkpoint = store.checkpoint_path_for(p->study_id, p->id).value();
  ASSERT_TRUE(store.set_checkpoint(p->id, kWorkerA, checkpoint).ok());
  EXPECT_EQ(store.set_checkpoint(p->id, kWorkerB, checkpoint).error().kind, DbErrorKind::lease_lost);
  clock.advance(11);
  std::optional<PointRow> resumed = claim(store, kWorkerB, 10);
  ASSERT_TRUE(resumed);
  EXPECT_EQ(resumed->checkpoint_path, checkpoint);
  ASSERT_TRUE(store.complete(resumed->id, kWorkerB, {}, sample_provenance(), "").ok());
  EXPECT_TRUE(store.point(p->id)->checkpoint_path.empty());
}

}  // namespace
}  // namespace demcal::db

namespace demcal::db {
namespace {

// Three processes (not threads) on one database file, as separate `demcal run`s would be.
TEST(StoreQueue, ThreeProcessesClaimEveryPointExactlyOnce) {
  TempDir dir;
  const std::string path = dir.file("demcal.db");
  constexpr int kPoints = 300;
  {
    Store store = open_store(path);
    ASSERT_TRUE(store.submit_study(sample_study(), sample_points(kPoints)).ok());
  }
  std::vector<pid_t> children;
  for (int c = 0; c < 3; ++c) {
    const pid_t child = fork();
    ASSERT_GE(child, 0);
    if (child == 0) {
      // Child: its own connection; exit status 0 only if every call succeeded.
      Result<Store> store = Store::open(path);
      if (!store.ok()) _exit(2);
      const WorkerId me = WorkerId::current();
      for (;;) {
        Result<std::optional<PointRow>> p = store->claim_next(me, 600);
        if (!p.ok()) _exit(3);
        if (!p->has_value()) break;
        usleep(200);
        if (!store->complete((*p)->id, me, {{"claimed_by", static_cast<double>(me.pid), ""}}, sample_provenance(),
                             "")
                 .ok()) {
          _exit(4);
        }
      }
      _exit(0);
    }
    children.push_back(child);
  }
  for (pid_t child : children) {
    int status = 0;
    ASSERT_EQ(waitpid(child, &status, 0), child);
    EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << "child status " << status;
  }
  Store store = open_store(path);
  Result<std::vector<PointResults>> rows = store.study_results(1);
  ASSERT_TRUE(rows.ok());
  std::set<double> workers;
  for (const PointResults& r : *rows) {
    EXPECT_EQ(r.state, PointState::done);
    // One attempt each: no point was claimed a second time.
    workers.insert(r.results.at("claimed_by").value);
  }
  for (const PointRow& p : store.points_of(1).value()) EXPECT_EQ(p.attempts, 1) << p.id;
  EXPECT_EQ(rows->size(), static_cast<std::size_t>(kPoints));
  EXPECT_GE(workers.size(), 2u);
  EXPECT_EQ(*store.integrity_check(), "ok");
}

}  // namespace
}  // namespace demcal::db
