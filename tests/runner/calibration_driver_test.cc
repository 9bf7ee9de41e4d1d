#include "runner/calibration_driver.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <iostream>

namespace demcal::runner {
namespace {

// An objective from a formula: f(x) = sum of squared residuals against `target` values.
class FormulaObjective final : public Objective {
 public:
  explicit FormulaObjective(std::function<std::optional<double>(const std::vector<double>&)> f) : f_(std::move(f)) {}
  EvaluationOutcome evaluate(const std::vector<double>& x, std::int64_t iteration) override {
    calls.push_back(x);
    EvaluationOutcome out;
    out.objective = f_(x);
    out.simulations = 1;
    if (!out.objective) out.error = "formula refused";
    if (stop_at >= 0 && iteration >= stop_at) out.stop = true;
    return out;
  }
  std::vector<std::vector<double>> calls;
  std::int64_t stop_at = -1;

 private:
  std::function<std::optional<double>(const std::vector<double>&)> f_;
};

studies::Calibration one_parameter(const std::string& algorithm) {
  studies::Calibration c;
  c.free = {{"max_strain", 0.03, 0.2, 0.08, studies::Scale::Linear}};
  c.algorithm = algorithm;
  c.max_evaluations = 60;
  c.x_tolerance = 1e-6;
  return c;
}

// A monotonic response like the Charpy energy over max_strain, with its root at 0.1234.
std::optional<double> energy_misfit(const std::vector<double>& x) {
  const double energy = 6.99 * std::pow(x[0] / 0.1234, 1.5);
  const double r = (energy - 6.99) / 0.07;
  return r * r;
}

TEST(CalibrationDriver, ScalingMapsTheBoundsToTheUnitIntervalLinearAndLog) {
  studies::FreeParameter lin{"a", 2.0, 6.0, 3.0, studies::Scale::Linear};
  studies::FreeParameter log{"E", 1e10, 1e12, 1e11, studies::Scale::Log};
  EXPECT_DOUBLE_EQ(to_scaled(lin, 3.0), 0.25);
  EXPECT_DOUBLE_EQ(from_scaled(lin, 0.25), 3.0);
  EXPECT_NEAR(to_scaled(log, 1e11), 0.5, 1e-15);
  EXPECT_NEAR(from_scaled(log, 0.5), 1e11, 1e-3);
  EXPECT_DOUBLE_EQ(from_scaled(log, 0.0), 1e10);
  EXPECT_DOUBLE_EQ(from_scaled(log, 1.0), 1e12);
}

TEST(CalibrationDriver, BobyqaFindsTheRootOfAMonotonicResponse) {
  FormulaObjective f(energy_misfit);
  const auto s = run_calibration(one_parameter("LN_BOBYQA"), f, {});
  ASSERT_TRUE(s.best_objective) << s.stop_reason;
  EXPECT_NEAR(s.best_x[0], 0.1234, 1e-4);
  EXPECT_LE(s.evaluations, 60);
  EXPECT_TRUE(s.success) << s.stop_reason;
  EXPECT_EQ(s.simulations, s.evaluations);
}

TEST(CalibrationDriver, EveryNamedDerivativeFreeAlgorithmConverges) {
  for (const char* name : {"LN_COBYLA", "LN_SBPLX", "LN_NELDERMEAD", "GN_DIRECT_L", "GN_CRS2_LM"}) {
    FormulaObjective f(energy_misfit);
    auto settings = one_parameter(name);
    settings.max_evaluations = 400;
    const auto s = run_calibration(settings, f, {});
    ASSERT_TRUE(s.best_objective) << name;
    EXPECT_NEAR(s.best_x[0], 0.1234, 2e-3) << name << ": " << s.stop_reason;
  }
}

TEST(CalibrationDriver, MlslTakesALocalOptimizer) {
  FormulaObjective f(energy_misfit);
  auto settings = one_parameter("G_MLSL_LDS");
  settings.local_algorithm = "LN_BOBYQA";
  settings.max_evaluations = 300;
  const auto s = run_calibration(settings, f, {});
  ASSERT_TRUE(s.best_objective);
  EXPECT_NEAR(s.best_x[0], 0.1234, 1e-3);
}

TEST(CalibrationDriver, TwoParametersOnALogScale) {
  studies::Calibration c;
  c.free = {{"rod_modulus", 1e10, 1e12, 5e10, studies::Scale::Log},
            {"max_strain", 0.03, 0.2, 0.08, studies::Scale::Linear}};
  c.algorithm = "LN_BOBYQA";
  c.max_evaluations = 200;
  c.x_tolerance = 1e-8;
  FormulaObjective f([](const std::vector<double>& x) -> std::optional<double> {
    const double a = std::log10(x[0]) - std::log10(1.8e11), b = (x[1] - 0.16) / 0.01;
    return a * a + b * b;
  });
  const auto s = run_calibration(c, f, {});
  ASSERT_TRUE(s.best_objective);
  EXPECT_NEAR(s.best_x[0] / 1.8e11, 1.0, 1e-3);
  EXPECT_NEAR(s.best_x[1], 0.16, 1e-4);
}

TEST(CalibrationDriver, AFailedEvaluationIsPenalisedAndTheSearchGoesOn) {
  // Fails (a 'diverged run') for max_strain below 0.06, where BOBYQA's first steps from 0.08
  // go: the optimum at 0.1234 is still found.
  FormulaObjective f([](const std::vector<double>& x) -> std::optional<double> {
    if (x[0] < 0.06) return std::nullopt;
    return energy_misfit(x);
  });
  std::vector<IterationReport> reports;
  auto settings = one_parameter("LN_BOBYQA");
  const auto s = run_calibration(settings, f, [&](const IterationReport& r) { reports.push_back(r); });
  ASSERT_TRUE(s.best_objective);
  EXPECT_NEAR(s.best_x[0], 0.1234, 1e-3);
  bool saw_failure = false;
  for (const auto& r : reports) {
    if (r.failed) {
      saw_failure = true;
      EXPECT_GE(r.objective, 1e6);
    }
  }
  EXPECT_TRUE(saw_failure) << "the search never stepped below 0.06; the test lost its point";
}

TEST(CalibrationDriver, TheSameSettingsGiveTheSameIteratesBitForBit) {
  for (const char* name : {"LN_BOBYQA", "GN_CRS2_LM"}) {
    auto settings = one_parameter(name);
    settings.max_evaluations = 40;
    FormulaObjective a(energy_misfit), b(energy_misfit);
    const auto sa = run_calibration(settings, a, {});
    const auto sb = run_calibration(settings, b, {});
    EXPECT_EQ(a.calls, b.calls) << name;
    EXPECT_EQ(sa.best_x, sb.best_x) << name;
  }
}

TEST(CalibrationDriver, AStopFromTheObjectiveEndsTheRunWithItsReason) {
  FormulaObjective f(energy_misfit);
  f.stop_at = 3;
  const auto s = run_calibration(one_parameter("LN_BOBYQA"), f, {});
  EXPECT_EQ(s.evaluations, 4);
  EXPECT_EQ(s.stop_reason.rfind("stopped", 0), 0u) << s.stop_reason;
  EXPECT_TRUE(s.best_objective.has_value());
}

// A chaotic simulation in miniature: the energy response of energy_misfit plus a noise of
// amplitude 0.5 sigma (0.035 J) that jumps at the slightest change of x (a hash of its bits),
// as the cutting forces jump under a one-ulp change of the depth of cut. It reports its
// simulated target, as the store's objective does.
class NoisyEnergy final : public Objective {
 public:
  EvaluationOutcome evaluate(const std::vector<double>& x, std::int64_t) override {
    calls.push_back(x);
    const double h = std::sin(x[0] * 1.29898e10) * 43758.5453;
    const double noise = 2 * (h - std::floor(h)) - 1;  // uniform-looking in [-1, 1)
    const double energy = 6.99 * std::pow(x[0] / 0.1234, 1.5) + 0.035 * noise;
    EvaluationOutcome out;
    out.simulated = {energy};
    const double r = (energy - 6.99) / 0.07;
    out.objective = r * r;
    out.simulations = 1;
    return out;
  }
  std::vector<std::vector<double>> calls;
};

studies::Calibration energy_calibration() {
  studies::Calibration c = one_parameter("LN_BOBYQA");
  studies::Target t;
  t.quantity = "absorbed_energy";
  t.value = 6.99;
  t.sigma = 0.07;
  c.targets = {t};
  return c;
}

TEST(CalibrationDriver, NoiseReplicatesMeasureEachTargetsNoiseAndStopTheSearchInsideIt) {
  studies::Calibration c = energy_calibration();
  NoisyEnergy plain;
  const auto without = run_calibration(c, plain, {});
  c.noise = studies::NoiseEstimate{8, 1e-9};
  NoisyEnergy noisy;
  const auto with = run_calibration(c, noisy, {});
  EXPECT_EQ(with.noise_replicates, 8);
  // The replicates: the first 8 evaluations, the declared start moved by k 1e-9 of the box.
  ASSERT_GE(noisy.calls.size(), 8u);
  EXPECT_EQ(noisy.calls[0][0], 0.08);
  EXPECT_NEAR(noisy.calls[7][0], 0.08 + 7e-9 * (0.2 - 0.03), 1e-15);
  // Uniform noise of half-width 0.035 J has the standard deviation 0.035 / sqrt 3 = 0.0202 J;
  // 8 replicates estimate it to a factor of 2. The noise floor is (0.0202 / 0.07)^2 = 0.083.
  ASSERT_EQ(with.target_noise.size(), 1u);
  const double expected = 0.035 / std::sqrt(3.0);
  std::cout << "[ figure ] energy noise " << with.target_noise[0] << " J (expected " << expected << "), noise floor "
            << with.noise_floor << "\n";
  EXPECT_GT(with.target_noise[0], 0.5 * expected);
  EXPECT_LT(with.target_noise[0], 2.0 * expected);
  EXPECT_DOUBLE_EQ(with.noise_floor, with.target_noise[0] * with.target_noise[0] / (0.07 * 0.07));
  // The search stops once a step improves by less than the floor, instead of chasing the
  // noise down to x_tolerance, and ends inside the noise of the root (0.035 J is about
  // 4e-4 of max_strain).
  std::cout << "[ figure ] evaluations: " << without.evaluations << " without the noise estimate, "
            << with.evaluations << " with it (8 of them replicates); best " << with.best_x[0] << "\n";
  EXPECT_LT(with.evaluations - 8, without.evaluations);
  EXPECT_NEAR(with.best_x[0], 0.1234, 1e-3);
}

TEST(CalibrationDriver, WarnsWhenParametersOutnumberIndependentTargets) {
  studies::Calibration c = one_parameter("LN_BOBYQA");
  c.free.push_back({"rod_modulus", 1e10, 1e12, 5e10, studies::Scale::Log});
  studies::Target t;
  t.quantity = "absorbed_energy";
  t.scenario = "charpy";
  t.value = 6.99;
  t.sigma = 0.07;
  c.targets = {t, t};  // the same measurement twice is still one piece of information
  EXPECT_NE(identifiability_warning(c).find("2 free parameters but only 1 independent target"), std::string::npos);
  studies::Target force = t;
  force.quantity = "cutting_force";
  force.scenario = "cutting";
  c.targets.push_back(force);
  EXPECT_EQ(identifiability_warning(c), "");
}

}  // namespace
}  // namespace demcal::runner
