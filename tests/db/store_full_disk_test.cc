#include <gtest/gtest.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>

#include "db/series_file.h"
#include "db/store.h"
#include "db_test_support.h"

namespace demcal::db {
namespace {

using testing::TempDir;

constexpr int kPointsPerStudy = 100;

// The disk "fills up" for a child process: RLIMIT_FSIZE caps every file it writes (EFBIG,
// as ENOSPC would), which needs no root and no mount. The child submits studies until the
// store refuses, writes a series file that cannot fit, and reports how many studies got in.
TEST(StoreFullDisk, WritesFailAsErrorValuesAndTheDatabaseStaysIntactAndUsable) {
  TempDir dir;
  const std::string path = dir.file("demcal.db");
  { testing::open_store(path); }
  int fds[2];
  ASSERT_EQ(pipe(fds), 0);
  const pid_t child = fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    close(fds[0]);
    Result<Store> store = Store::open(path);
    if (!store.ok()) _exit(2);
    signal(SIGXFSZ, SIG_IGN);  // get EFBIG from write() instead of being killed
    rlimit limit{};
    limit.rlim_cur = limit.rlim_max = 256 * 1024;
    if (setrlimit(RLIMIT_FSIZE, &limit) != 0) _exit(3);
    int accepted = 0;
    bool refused = false;
    for (int s = 0; s < 1000 && !refused; ++s) {
      Result<SubmitReceipt> r = store->submit_study(testing::sample_study("s" + std::to_string(s)),
                                                   testing::sample_points(kPointsPerStudy));
      if (r.ok()) {
        ++accepted;
      } else {
        refused = true;
        if (r.error().message.empty()) _exit(4);
        std::fprintf(stderr, "refused as expected: %s\n", r.error().message.c_str());
      }
    }
    Series big{"big", {{"time", "s", std::vector<double>(100000, 1.0)}}};
    const Status series = write_series_file(dir.file("big.h5"), {big});
    const bool series_refused = !series.ok() && series.error().kind == DbErrorKind::io;
    const bool no_leftovers = !std::filesystem::exists(dir.file("big.h5"));
    if (write(fds[1], &accepted, sizeof accepted) != sizeof accepted) _exit(5);
    _exit(refused && series_refused && no_leftovers ? 0 : 6);
  }
  close(fds[1]);
  int accepted = -1;
  ASSERT_EQ(read(fds[0], &accepted, sizeof accepted), static_cast<ssize_t>(sizeof accepted));
  close(fds[0]);
  int status = 0;
  ASSERT_EQ(waitpid(child, &status, 0), child);
  ASSERT_TRUE(WIFEXITED(status)) << "the child crashed: " << status;
  ASSERT_EQ(WEXITSTATUS(status), 0) << "1-3: setup, 4: empty message, 5: pipe, 6: refusal missing";
  EXPECT_GT(accepted, 0);

  // Space again: everything committed before the disk filled is there, nothing half of the
  // refused study, and the database takes new work.
  Store store = testing::open_store(path);
  EXPECT_EQ(*store.integrity_check(), "ok");
  EXPECT_EQ(store.list_studies()->size(), static_cast<std::size_t>(accepted));
  EXPECT_EQ(store.counts()->total(), static_cast<std::int64_t>(accepted) * kPointsPerStudy);
  EXPECT_TRUE(store.submit_study(testing::sample_study("after"), testing::sample_points(3)).ok());
  std::cout << accepted << " studies committed before the file-size limit\n";
}

}  // namespace
}  // namespace demcal::db
