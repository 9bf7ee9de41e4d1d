#include <gtest/gtest.h>

#include <atomic>
#include <thread>

#include "db/store.h"
#include "db_test_support.h"

namespace demcal::db {
namespace {

using testing::TempDir;

// With SQLite's own busy wait cut to 1 ms, every lock conflict goes through the store's
// retry with backoff: eight connections submitting and draining at once must never see
// "database is locked".
TEST(StoreContention, EightConnectionsSubmitAndDrainWithoutALockedError) {
  TempDir dir;
  const std::string path = dir.file("demcal.db");
  { testing::open_store(path); }
  constexpr int kThreads = 8;
  constexpr int kStudiesEach = 5;
  constexpr int kPointsPerStudy = 20;
  std::atomic<int> failures{0};
  std::atomic<int> ready{0};
  std::mutex message_mutex;
  std::string first_message;
  auto record = [&](const DbError& e) {
    ++failures;
    std::lock_guard<std::mutex> lock(message_mutex);
    if (first_message.empty()) first_message = e.message;
  };
  std::vector<std::thread> threads;
  for (int t = 0; t < kThreads; ++t) {
    threads.emplace_back([&, t] {
      StoreOptions options;
      options.busy_timeout_ms = 1;
      Result<Store> store = Store::open(path, options);
      if (!store.ok()) return record(store.error());
      ++ready;
      while (ready.load() < kThreads) std::this_thread::yield();
      const WorkerId me{"testhost", 3000 + t};
      for (int s = 0; s < kStudiesEach; ++s) {
        Result<SubmitReceipt> r = store->submit_study(testing::sample_study("s" + std::to_string(t)),
                                                     testing::sample_points(kPointsPerStudy));
        if (!r.ok()) return record(r.error());
        for (int i = 0; i < kPointsPerStudy / 2; ++i) {
          Result<std::optional<PointRow>> p = store->claim_next(me, 600);
          if (!p.ok()) return record(p.error());
          if (!p->has_value()) break;
          if (Status c = store->complete((*p)->id, me, {{"x", 1, "m"}}, testing::sample_provenance(), ""); !c.ok()) {
            return record(c.error());
          }
        }
        if (Result<StateCounts> c = store->counts(); !c.ok()) return record(c.error());
      }
    });
  }
  for (std::thread& t : threads) t.join();
  EXPECT_EQ(failures.load(), 0) << first_message;
  Store store = testing::open_store(path);
  StateCounts counts = store.counts().value();
  EXPECT_EQ(counts.total(), kThreads * kStudiesEach * kPointsPerStudy);
  EXPECT_EQ(counts.done, kThreads * kStudiesEach * kPointsPerStudy / 2);
  EXPECT_EQ(store.list_studies()->size(), static_cast<std::size_t>(kThreads * kStudiesEach));
  EXPECT_EQ(*store.integrity_check(), "ok");
}

}  // namespace
}  // namespace demcal::db
