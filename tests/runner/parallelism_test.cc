// The split of cores into points at once x threads per point (issue 7): never more than the
// cores, one thread per point while points outnumber cores, all cores for a single point.
#include "runner/parallelism.h"

#include <gtest/gtest.h>

namespace demcal::runner {
namespace {

TEST(ChooseSplit, ManyPointsGetOneThreadEach) {
  const Split s = choose_split(16, 300, 0, 0);
  EXPECT_EQ(s.jobs, 16);
  EXPECT_EQ(s.threads, 1);
  EXPECT_TRUE(s.note.empty());
}

TEST(ChooseSplit, OneBigPointGetsEveryCore) {
  const Split s = choose_split(16, 1, 0, 0);
  EXPECT_EQ(s.jobs, 1);
  EXPECT_EQ(s.threads, 16);
}

TEST(ChooseSplit, FewPointsShareTheCoresWithoutExceedingThem) {
  const Split s = choose_split(16, 3, 0, 0);
  EXPECT_EQ(s.jobs, 3);
  EXPECT_EQ(s.threads, 5);
  EXPECT_LE(s.jobs * s.threads, 16);
}

TEST(ChooseSplit, UnknownPointCountRunsOnePointPerCore) {
  const Split s = choose_split(4, 0, 0, 0);
  EXPECT_EQ(s.jobs, 4);
  EXPECT_EQ(s.threads, 1);
}

TEST(ChooseSplit, ThreadsAloneFixTheJobs) {
  const Split s = choose_split(16, 100, 0, 4);
  EXPECT_EQ(s.jobs, 4);
  EXPECT_EQ(s.threads, 4);
}

TEST(ChooseSplit, JobsAloneRunOneThreadEach) {
  const Split s = choose_split(16, 1, 2, 0);
  EXPECT_EQ(s.jobs, 2);
  EXPECT_EQ(s.threads, 1);
}

TEST(ChooseSplit, AnOversubscribingRequestIsLoweredAndSaysSo) {
  const Split s = choose_split(2, 10, 2, 2);
  EXPECT_EQ(s.jobs, 2);
  EXPECT_EQ(s.threads, 1);
  EXPECT_NE(s.note.find("oversubscribe the 2 core(s)"), std::string::npos) << s.note;

  const Split t = choose_split(2, 10, 4, 0);
  EXPECT_EQ(t.jobs, 2);
  EXPECT_EQ(t.threads, 1);
  EXPECT_FALSE(t.note.empty());

  const Split u = choose_split(2, 10, 0, 8);
  EXPECT_EQ(u.jobs, 1);
  EXPECT_EQ(u.threads, 2);
  EXPECT_FALSE(u.note.empty());
}

TEST(ChooseSplit, EveryRequestStaysWithinTheCores) {
  for (int cores = 1; cores <= 9; ++cores) {
    for (int points = 0; points <= 12; ++points) {
      for (int jobs = 0; jobs <= 10; ++jobs) {
        for (int threads = 0; threads <= 10; ++threads) {
          const Split s = choose_split(cores, points, jobs, threads);
          EXPECT_GE(s.jobs, 1);
          EXPECT_GE(s.threads, 1);
          EXPECT_LE(s.jobs * s.threads, cores) << cores << " " << points << " " << jobs << " " << threads;
        }
      }
    }
  }
}

TEST(AvailableCores, IsAtLeastOne) { EXPECT_GE(available_cores(), 1); }

}  // namespace
}  // namespace demcal::runner
