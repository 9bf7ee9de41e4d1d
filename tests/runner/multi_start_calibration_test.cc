// Multi-start calibrations (calibrate.starts, issue 7): K local optimizers whose evaluations
// run together in rounds, one x per live start per batch, with deterministic iteration
// numbers, so that K starts find the global minimum of a two-well misfit that the declared
// start alone misses, and two runs are the same bit for bit.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <tuple>

#include "runner/calibration_driver.h"

namespace demcal::runner {
namespace {

// Two wells over max_strain: a shallow one (objective 1) at 0.06, next to the declared start,
// and the global one (objective 0) at 0.17.
std::optional<double> two_wells(const std::vector<double>& x) {
  const double s = 0.03;
  const double left = (x[0] - 0.06) / s, right = (x[0] - 0.17) / s;
  return std::min(left * left + 1.0, right * right);
}

// A formula objective that records every batch it is given.
class BatchRecorder final : public Objective {
 public:
  explicit BatchRecorder(std::function<std::optional<double>(const std::vector<double>&)> f) : f_(std::move(f)) {}
  EvaluationOutcome evaluate(const std::vector<double>& x, std::int64_t iteration) override {
    singles.emplace_back(iteration, x);
    return outcome(x, iteration);
  }
  std::vector<EvaluationOutcome> evaluate_batch(const std::vector<EvaluationRequest>& batch) override {
    batches.push_back(batch);
    std::vector<EvaluationOutcome> out;
    for (const auto& r : batch) out.push_back(outcome(r.x, r.iteration));
    return out;
  }
  std::vector<std::vector<EvaluationRequest>> batches;
  std::vector<std::pair<std::int64_t, std::vector<double>>> singles;
  std::int64_t stop_at = -1;

 private:
  EvaluationOutcome outcome(const std::vector<double>& x, std::int64_t iteration) const {
    EvaluationOutcome out;
    out.objective = f_(x);
    out.simulations = 1;
    if (stop_at >= 0 && iteration >= stop_at) {
      out.stop = true;
      out.error = "told to stop";
    }
    return out;
  }
  std::function<std::optional<double>(const std::vector<double>&)> f_;
};

studies::Calibration two_well_settings(int starts) {
  studies::Calibration c;
  c.free = {{"max_strain", 0.03, 0.2, 0.055, studies::Scale::Linear}};
  c.algorithm = "LN_BOBYQA";
  c.max_evaluations = 40;
  c.x_tolerance = 1e-6;
  c.starts = starts;
  c.seed = 1;
  return c;
}

TEST(MultiStartCalibration, OneStartFromTheDeclaredStartEndsInTheShallowWell) {
  BatchRecorder f(two_wells);
  const auto s = run_calibration(two_well_settings(1), f, {});
  ASSERT_TRUE(s.best_objective);
  EXPECT_NEAR(s.best_x[0], 0.06, 1e-3);
  EXPECT_NEAR(*s.best_objective, 1.0, 1e-4);
  // The single-start path evaluates one x at a time, as before multi-start existed.
  EXPECT_TRUE(f.batches.empty());
  EXPECT_EQ(static_cast<std::int64_t>(f.singles.size()), s.evaluations);
  ASSERT_EQ(s.starts.size(), 1u);
  EXPECT_EQ(s.starts[0].evaluations, s.evaluations);
}

TEST(MultiStartCalibration, FourStartsFindTheGlobalWellThatTheDeclaredStartMisses) {
  BatchRecorder f(two_wells);
  const auto s = run_calibration(two_well_settings(4), f, {});
  ASSERT_TRUE(s.best_objective) << s.stop_reason;
  EXPECT_NEAR(s.best_x[0], 0.17, 1e-3) << s.stop_reason;
  EXPECT_LT(*s.best_objective, 1e-4);
  ASSERT_EQ(s.starts.size(), 4u);
  // Start 0 is the declared start and still ends in the shallow well; at least one other
  // start found the deep one.
  EXPECT_DOUBLE_EQ(s.starts[0].initial_x[0], 0.055);
  EXPECT_NEAR(s.starts[0].best_x[0], 0.06, 1e-3);
  int in_global = 0;
  std::int64_t total = 0;
  for (const auto& st : s.starts) {
    total += st.evaluations;
    EXPECT_LE(st.evaluations, 40) << "max_evaluations is per start";
    if (st.best_objective && *st.best_objective < 1e-4) ++in_global;
    EXPECT_GE(st.initial_x[0], 0.03);
    EXPECT_LE(st.initial_x[0], 0.2);
  }
  EXPECT_GE(in_global, 1);
  EXPECT_EQ(total, s.evaluations);
  EXPECT_EQ(s.simulations, s.evaluations);
}

TEST(MultiStartCalibration, EachRoundBatchesOneXPerLiveStartWithIterationsInStartOrder) {
  BatchRecorder f(two_wells);
  std::vector<IterationReport> reports;
  const auto s = run_calibration(two_well_settings(4), f, [&](const IterationReport& r) { reports.push_back(r); });
  ASSERT_FALSE(f.batches.empty());
  EXPECT_TRUE(f.singles.empty()) << "multi-start evaluates in batches only";
  EXPECT_EQ(f.batches.front().size(), 4u) << "the first round holds every start's first x";
  std::int64_t next = 0;
  std::size_t previous_size = 4;
  std::vector<int> per_start(4, 0);
  std::string sizes;
  for (const auto& batch : f.batches) {
    sizes += std::to_string(batch.size()) + " ";
    EXPECT_LE(batch.size(), previous_size) << "a finished start never comes back: " << sizes;
    previous_size = batch.size();
    for (std::size_t i = 0; i < batch.size(); ++i) {
      EXPECT_EQ(batch[i].iteration, next++) << "iterations are consecutive in start order";
      if (i > 0) {
        EXPECT_LT(batch[i - 1].start, batch[i].start) << "one x per start, in start order";
      }
      ++per_start[static_cast<std::size_t>(batch[i].start)];
    }
  }
  EXPECT_EQ(next, s.evaluations);
  for (int k = 0; k < 4; ++k) EXPECT_EQ(per_start[static_cast<std::size_t>(k)], s.starts[static_cast<std::size_t>(k)].evaluations);
  // The progress callback sees the evaluations in iteration order, each with its start.
  ASSERT_EQ(static_cast<std::int64_t>(reports.size()), s.evaluations);
  for (std::size_t i = 0; i < reports.size(); ++i) EXPECT_EQ(reports[i].iteration, static_cast<std::int64_t>(i));
  std::cout << "batch sizes: " << sizes << "\n";
}

TEST(MultiStartCalibration, TwoRunsGiveTheSameRoundsAndResultBitForBit) {
  BatchRecorder a(two_wells), b(two_wells);
  const auto sa = run_calibration(two_well_settings(4), a, {});
  const auto sb = run_calibration(two_well_settings(4), b, {});
  ASSERT_EQ(a.batches.size(), b.batches.size());
  for (std::size_t r = 0; r < a.batches.size(); ++r) {
    ASSERT_EQ(a.batches[r].size(), b.batches[r].size()) << "round " << r;
    for (std::size_t i = 0; i < a.batches[r].size(); ++i) {
      EXPECT_EQ(a.batches[r][i].x, b.batches[r][i].x) << "round " << r;
      EXPECT_EQ(a.batches[r][i].iteration, b.batches[r][i].iteration);
      EXPECT_EQ(a.batches[r][i].start, b.batches[r][i].start);
    }
  }
  EXPECT_EQ(sa.best_x, sb.best_x);
  EXPECT_EQ(sa.best_objective, sb.best_objective);
  EXPECT_EQ(sa.stop_reason, sb.stop_reason);
  // Another seed moves starts 1..K-1, never start 0.
  auto other = two_well_settings(4);
  other.seed = 7;
  const auto points = start_points(other), base = start_points(two_well_settings(4));
  EXPECT_EQ(points[0], base[0]);
  EXPECT_NE(points[1], base[1]);
}

TEST(MultiStartCalibration, AStopFromOneEvaluationStopsEveryStart) {
  BatchRecorder f(two_wells);
  f.stop_at = 5;  // in the second round of four starts
  const auto s = run_calibration(two_well_settings(4), f, {});
  EXPECT_EQ(s.stop_reason, "stopped: told to stop");
  EXPECT_EQ(s.evaluations, 8) << "the round that asked to stop completes, no further round starts";
  for (const auto& st : s.starts) EXPECT_EQ(st.stop_reason.rfind("stopped", 0), 0u) << st.stop_reason;
}

TEST(MultiStartCalibration, APenaltyFollowsTheStartsOwnHistory) {
  // Start 0's evaluations all fail; the others succeed with objectives up to 100. Start 0's
  // penalty stays 1e6 (its own history has no success), whatever the other starts saw.
  BatchRecorder f([](const std::vector<double>& x) -> std::optional<double> {
    if (x[0] < 0.06) return std::nullopt;
    return 1e5 * (x[0] - 0.17) * (x[0] - 0.17);
  });
  auto settings = two_well_settings(3);
  settings.free[0].start = 0.04;
  settings.max_evaluations = 10;
  std::vector<IterationReport> reports;
  run_calibration(settings, f, [&](const IterationReport& r) { reports.push_back(r); });
  bool saw = false;
  for (const auto& r : reports) {
    if (r.start == 0 && r.failed) {
      saw = true;
      EXPECT_EQ(r.objective, 1e6);
    }
  }
  EXPECT_TRUE(saw);
}

}  // namespace
}  // namespace demcal::runner
