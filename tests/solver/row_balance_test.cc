// The threads' rows dealt by measured busy time (solver/row_balance.h, issue 19): the shares'
// update against the fixed point it must reach (shares inverse to each thread's cost per
// share), the split of the rows by shares, and a run whose thread 0 carries work the model
// does not count giving that thread fewer rows while its results stay those of one thread to
// round-off.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numeric>
#include <vector>

#include "impact_fixture.h"
#include "solver/packing_fcc.h"
#include "solver/row_balance.h"
#include "solver/simulation.h"

namespace demcal::solver {
namespace {

double sum(const std::vector<double>& v) { return std::accumulate(v.begin(), v.end(), 0.0); }

// balance_shares on a copy: the shares after one deal.
std::vector<double> balanced(std::vector<double> shares, const std::vector<double>& busy) {
  balance_shares(shares, busy);
  return shares;
}

TEST(RowShares, EqualBusyTimesKeepTheShares) {
  const std::vector<double> shares{0.3, 0.7};
  const std::vector<double> next = balanced(shares, std::vector<double>{0.01, 0.01});
  EXPECT_NEAR(next[0], 0.3, 1e-15);
  EXPECT_NEAR(next[1], 0.7, 1e-15);
}

TEST(RowShares, AThreadTwiceAsSlowPerShareMovesHalfWayToEqualTimes) {
  // Equal shares, thread 1 busy twice as long: equal times need 2/3 and 1/3; half way there.
  const std::vector<double> next = balanced(std::vector<double>{0.5, 0.5}, std::vector<double>{1.0, 2.0});
  EXPECT_NEAR(next[0], 0.5 + 0.5 * (2.0 / 3 - 0.5), 1e-15);
  EXPECT_NEAR(next[1], 0.5 + 0.5 * (1.0 / 3 - 0.5), 1e-15);
  EXPECT_NEAR(sum(next), 1.0, 1e-15);
}

TEST(RowShares, RepeatedDealsConvergeToSharesInverseToEachThreadsCost) {
  // Thread t takes cost[t] seconds per share: equal busy times at shares proportional to
  // 1 / cost, (1, 2/3, 1/3) / 2 here. Each deal halves the distance.
  const std::vector<double> cost{1.0, 1.5, 3.0};
  std::vector<double> shares{1.0 / 3, 1.0 / 3, 1.0 / 3};
  for (int deal = 0; deal < 40; ++deal) {
    std::vector<double> busy(3);
    for (std::size_t t = 0; t < 3; ++t) busy[t] = shares[t] * cost[t];
    shares = balanced(shares, busy);
  }
  EXPECT_NEAR(shares[0], 0.5, 1e-9);
  EXPECT_NEAR(shares[1], 1.0 / 3, 1e-9);
  EXPECT_NEAR(shares[2], 1.0 / 6, 1e-9);
}

TEST(RowShares, AWindowTooShortToTimeChangesNothing) {
  const std::vector<double> shares{0.4, 0.6};
  for (const double bad : {0.0, -1.0, std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity()}) {
    EXPECT_EQ(balanced(shares, std::vector<double>{0.01, bad}), shares) << bad;
  }
  EXPECT_EQ(balanced(shares, std::vector<double>{0.01}), shares);  // not one time per thread
}

TEST(RowShares, AStalledThreadKeepsAQuarterOfAnEqualShare) {
  // Thread 1 a thousand times slower, deal after deal: it keeps 1/8 of the work (a quarter of
  // 1/2), so it is not starved of rows by one bad stretch of the host.
  std::vector<double> shares{0.5, 0.5};
  for (int deal = 0; deal < 30; ++deal) shares = balanced(shares, std::vector<double>{shares[0], 1000 * shares[1]});
  EXPECT_NEAR(shares[1], 0.125, 1e-12);
  EXPECT_NEAR(shares[0], 0.875, 1e-12);
}

TEST(BusyTime, AThreadOnItsCoreThroughoutIsBusyItsWallTimeLessItsWaits) {
  EXPECT_DOUBLE_EQ(busy_seconds(2.0, 2.0, 0.5), 1.5);
  EXPECT_DOUBLE_EQ(busy_seconds(2.0, 2.0 + 1e-7, 0.5), 1.5);  // the CPU clock a little ahead
  EXPECT_EQ(busy_seconds(0.0, 0.0, 0.0), 0.0);
}

TEST(BusyTime, AThreadOffItsCoreHalfTheWindowIsNotTakenForASlowOne) {
  // Two threads in lockstep; thread 1 is taken off its core for long stretches, half of the
  // window. Thread 0 runs throughout, working while thread 1 runs and waiting (spinning) while
  // it is away; thread 1 works whenever it runs. Their work is the same, and so must be their
  // busy times and shares, else the deal would give the present thread more rows to do in the
  // stretches where both run (stop 28, docs/scaling.md).
  const double wall = 1.0;
  const double busy0 = busy_seconds(wall, 1.0, 0.5), busy1 = busy_seconds(wall, 0.5, 0.0);
  EXPECT_DOUBLE_EQ(busy0, busy1);
  const std::vector<double> next = balanced(std::vector<double>{0.5, 0.5}, std::vector<double>{busy0, busy1});
  EXPECT_NEAR(next[0], 0.5, 1e-15);
}

TEST(RowSplit, SharesSplitTheWorkAndNoSharesSplitItEvenly) {
  const auto work = [](std::size_t i) { return 3.0 * static_cast<double>(i); };  // 3 units a row
  std::vector<std::uint32_t> rows;
  split_rows(1000, 2, std::vector<double>{0.25, 0.75}, work, rows);
  EXPECT_EQ(rows, (std::vector<std::uint32_t>{0, 250, 1000}));
  split_rows(1000, 4, {}, work, rows);
  EXPECT_EQ(rows, (std::vector<std::uint32_t>{0, 250, 500, 750, 1000}));
  split_rows(1000, 3, std::vector<double>{0.5, 0.25, 0.25}, work, rows);
  EXPECT_EQ(rows, (std::vector<std::uint32_t>{0, 500, 750, 1000}));
}

std::unique_ptr<Simulation> impact(int threads, RowBalance balance) {
  SimulationOptions o = testing::impact_options();
  o.threads = threads;
  o.row_balance = balance;
  o.balance_interval = 100;
  auto sim = testing::impact_block(o);
  sim->fix(sim->select([](double, double, double z) { return z < 1e-4; }));
  RunControl c;
  c.max_steps = 1000;
  c.check_interval = 150;  // several regions: the window goes on across them
  const RunReport rep = sim->run(c);
  EXPECT_TRUE(rep.ok()) << rep.message;
  return sim;
}

TEST(MeasuredRowBalance, DealsEveryIntervalAcrossRegionsAndAgreesWithOneThreadToRoundOff) {
  auto one = impact(1, RowBalance::kWork), two = impact(2, RowBalance::kMeasured);
  EXPECT_EQ(two->row_balance_deals(), 10u);  // 1000 steps, a deal every 100
  ASSERT_EQ(two->row_shares().size(), 2u);
  EXPECT_NEAR(sum(two->row_shares()), 1.0, 1e-12);
  // The rows are those the shares give the work model (simulation_threads.cc).
  const Rods& rods = two->rods();
  const NeighborList& nl = two->neighbors();
  std::vector<std::uint32_t> rows;
  split_rows(two->particles().size(), 2, two->row_shares(),
             [&](std::size_t i) { return static_cast<double>(rods.row_start[i] + nl.row_start[i]) + 1.5 * static_cast<double>(i); },
             rows);
  EXPECT_EQ(two->thread_rows(), rows);
  // The same physics: the rows decide only the order of a few sums.
  double worst = 0, scale = 0;
  for (std::size_t i = 0; i < one->particles().size(); ++i) {
    worst = std::max(worst, std::abs(one->particles().z[i] - two->particles().z[i]));
    scale = std::max(scale, std::abs(one->particles().z[i]));
  }
  EXPECT_LT(worst / scale, 1e-9);
  EXPECT_EQ(one->broken_rods(), two->broken_rods());
  EXPECT_NEAR(one->energy().balance_error(), two->energy().balance_error(), 1e-9);
  // The work model's split deals nothing and holds no shares.
  auto work = impact(2, RowBalance::kWork);
  EXPECT_EQ(work->row_balance_deals(), 0u);
  EXPECT_TRUE(work->row_shares().empty());
}

TEST(MeasuredRowBalance, AThreadCarryingWorkTheModelDoesNotCountGetsFewerRows) {
  // A block at rest on two threads; the recorder, which runs on thread 0 (no meshes) and which
  // no thread waits for, spins four two-thread steps' time a step: more than a whole
  // one-thread step, so equal busy times would need thread 0 to hold less than nothing, and it
  // must end at the floor. The spin is scaled to the measured step so that it holds under a
  // sanitizer or a loaded machine as well.
  const double r = 0.4e-3, a = fcc_lattice_constant(r);
  Particles p;
  add_fcc_block(p, {.radius = r, .size_x = 6 * a, .size_y = 6 * a, .size_z = 6 * a});
  SimulationOptions o;
  o.threads = 2;
  o.row_balance = RowBalance::kMeasured;
  o.balance_interval = 100;
  auto created = Simulation::create(std::move(p), o);
  ASSERT_TRUE(created.ok()) << created.error().message();
  auto sim = std::move(created).value();
  const std::uint32_t even_split = sim->thread_rows()[1];
  using Clock = std::chrono::steady_clock;
  const auto t0 = Clock::now();
  sim->advance(200);
  const auto spin_time = 4 * (Clock::now() - t0) / 200;
  const auto spin = [&](std::uint64_t, double) {
    const auto s0 = Clock::now();
    while (Clock::now() - s0 < spin_time) {
    }
  };
  EXPECT_EQ(sim->advance(2000, spin, Simulation::StepStopTest{}), 2000u);
  EXPECT_EQ(sim->row_balance_deals(), 22u);
  std::printf("[ figure ] thread 0's share %.3f, first row of thread 1 %u (equal shares: %u)\n",
              sim->row_shares()[0], sim->thread_rows()[1], even_split);
  EXPECT_NEAR(sim->row_shares()[0], 0.125, 0.02);
  EXPECT_LT(sim->thread_rows()[1], even_split / 2);
}

}  // namespace
}  // namespace demcal::solver
