// Aggressive space mapping (runner/calibration_space_mapping.h) on analytic pairs of models:
// an expensive model that is the cheap one at shifted and scaled parameters,
// expensive(x) = cheap(A x + b), so the cheap optimum is off the expensive one by a known
// amount and the mapping must find the expensive optimum with a few expensive runs.
#include "runner/calibration_space_mapping.h"

#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <map>

namespace demcal::runner {
namespace {

// Two targets of two parameters, non-linear, with a unique root in the unit box.
std::vector<double> cheap_model(const std::vector<double>& p) {
  return {p[0] + 0.3 * p[1] * p[1], p[1] + 0.2 * p[0] * p[1]};
}

// The expensive model's parameters as the cheap model sees them: p = A x + b.
std::vector<double> shifted(const std::vector<double>& x) {
  return {0.8 * x[0] + 0.1 * x[1] + 0.1, -0.05 * x[0] + 1.15 * x[1] - 0.05};
}

const std::vector<double> kExpensiveOptimum{0.4, 0.6};

class TwoFidelityObjective final : public Objective {
 public:
  explicit TwoFidelityObjective(const studies::Calibration& c) : c_(c) {}
  EvaluationOutcome evaluate(const std::vector<double>& x, std::int64_t iteration) override {
    return evaluate_batch({{x, iteration, 0, studies::Fidelity::expensive, EvaluationRole::optimisation}}).at(0);
  }
  std::vector<EvaluationOutcome> evaluate_batch(const std::vector<EvaluationRequest>& batch) override {
    std::vector<EvaluationOutcome> out;
    for (const EvaluationRequest& r : batch) {
      requests.push_back(r);
      ++runs[r.fidelity];
      const auto sim = r.fidelity == studies::Fidelity::cheap ? cheap_model(r.x) : cheap_model(shifted(r.x));
      EvaluationOutcome o;
      o.simulations = 1;
      o.simulated = sim;
      double f = 0;
      for (std::size_t t = 0; t < sim.size(); ++t) {
        o.residuals.push_back(sim[t] - c_.targets[t].value);
        f += c_.targets[t].residual_weight() * o.residuals[t] * o.residuals[t];
      }
      o.objective = f;
      out.push_back(std::move(o));
    }
    return out;
  }
  std::vector<EvaluationRequest> requests;
  std::map<studies::Fidelity, int> runs;

 private:
  const studies::Calibration& c_;
};

studies::Calibration two_parameters(double sigma) {
  studies::Calibration c;
  c.free = {{"a", 0.0, 1.0, 0.5, studies::Scale::Linear}, {"b", 0.0, 1.0, 0.5, studies::Scale::Linear}};
  const auto measured = cheap_model(shifted(kExpensiveOptimum));
  for (double v : measured) {
    studies::Target t;
    t.quantity = "q";
    t.value = v;
    t.sigma = sigma;
    c.targets.push_back(t);
  }
  c.algorithm = "LN_BOBYQA";
  c.max_evaluations = 200;
  c.x_tolerance = 1e-6;
  c.cheap_fidelity = studies::CheapFidelity{};
  c.max_expensive_evaluations = 10;
  return c;
}

TEST(SpaceMappingStep, SolvesTheBroydenSystemAndClampsToTheBox) {
  const std::vector<std::vector<double>> b{{2.0, 0.0}, {0.0, 4.0}};
  const auto next = space_mapping_step({0.5, 0.5}, b, {0.2, -0.4});
  EXPECT_NEAR(next[0], 0.4, 1e-15);
  EXPECT_NEAR(next[1], 0.6, 1e-15);
  const auto clamped = space_mapping_step({0.9, 0.1}, {{1, 0}, {0, 1}}, {-0.5, 0.5});
  EXPECT_EQ(clamped, (std::vector<double>{1.0, 0.0}));
  // A singular B steps as B = I would.
  const auto singular = space_mapping_step({0.5, 0.5}, {{1, 1}, {1, 1}}, {0.1, 0.2});
  EXPECT_NEAR(singular[0], 0.4, 1e-15);
  EXPECT_NEAR(singular[1], 0.3, 1e-15);
}

TEST(SpaceMappingStep, BroydenUpdateMeetsTheSecantEquation) {
  std::vector<std::vector<double>> b{{1, 0}, {0, 1}};
  const std::vector<double> h{0.1, -0.2}, df{0.05, 0.3};
  EXPECT_TRUE(broyden_update(b, h, df));
  for (int i = 0; i < 2; ++i) EXPECT_NEAR(b[i][0] * h[0] + b[i][1] * h[1], df[i], 1e-15);
  // Directions orthogonal to h keep what B did to them.
  EXPECT_NEAR(b[0][0] * 0.2 + b[0][1] * 0.1, 0.2, 1e-15);
  EXPECT_NEAR(b[1][0] * 0.2 + b[1][1] * 0.1, 0.1, 1e-15);
}

TEST(SpaceMappingStep, BroydenUpdateThatWouldMakeBSingularIsRefused) {
  // Two extractions that returned the same p (df = 0) for different x, as noise makes them:
  // the secant says the map does not move, and B = 0 would send the next step off the box.
  std::vector<std::vector<double>> b{{0.9}};
  EXPECT_FALSE(broyden_update(b, {0.002}, {0.0}));
  EXPECT_EQ(b[0][0], 0.9);
}

TEST(SpaceMapping, FindsTheExpensiveOptimumOfAShiftedAndScaledCheapModelInAFewExpensiveRuns) {
  const auto c = two_parameters(1e-4);
  TwoFidelityObjective f(c);
  const MultiFidelitySummary s = run_space_mapping(c, f, {});
  ASSERT_TRUE(s.summary.best_objective) << s.summary.stop_reason;
  EXPECT_TRUE(s.summary.success) << s.summary.stop_reason;
  // The coarse optimum is the cheap model's own: A x* + b, about 0.08 off the expensive one.
  const auto z = shifted(kExpensiveOptimum);
  EXPECT_NEAR(s.mapping.coarse_optimum[0], z[0], 1e-4);
  EXPECT_NEAR(s.mapping.coarse_optimum[1], z[1], 1e-4);
  EXPECT_GT(std::hypot(z[0] - kExpensiveOptimum[0], z[1] - kExpensiveOptimum[1]), 0.05);
  // The mapping ends within 1 sigma (1e-4) of both targets: x to about 1e-4.
  EXPECT_NEAR(s.summary.best_x[0], kExpensiveOptimum[0], 3e-4);
  EXPECT_NEAR(s.summary.best_x[1], kExpensiveOptimum[1], 3e-4);
  EXPECT_EQ(s.summary.stop_reason, "TARGETS_WITHIN_1_SIGMA");
  EXPECT_LE(s.mapping.expensive_evaluations, 5);
  EXPECT_EQ(f.runs[studies::Fidelity::expensive], s.mapping.expensive_evaluations);
  EXPECT_EQ(f.runs[studies::Fidelity::cheap], s.mapping.cheap_evaluations);
  EXPECT_EQ(s.summary.evaluations, s.mapping.cheap_evaluations + s.mapping.expensive_evaluations);
  // Every request is numbered in order and says what it is for.
  for (std::size_t i = 0; i < f.requests.size(); ++i) {
    const EvaluationRequest& r = f.requests[i];
    EXPECT_EQ(r.iteration, static_cast<std::int64_t>(i));
    EXPECT_EQ(r.fidelity == studies::Fidelity::expensive, r.role == EvaluationRole::expensive) << i;
    EXPECT_NE(r.role, EvaluationRole::optimisation) << i;
  }
  EXPECT_EQ(f.requests.front().role, EvaluationRole::coarse);
  // The Broyden matrix has learnt the map's Jacobian A along the steps it took.
  ASSERT_EQ(s.mapping.broyden.size(), 2u);
  EXPECT_FALSE(s.mapping.broyden[0][0] == 1.0 && s.mapping.broyden[1][1] == 1.0);
}

TEST(SpaceMapping, NeedsFewerExpensiveRunsThanBobyqaOnTheExpensiveModelAlone) {
  const auto c = two_parameters(1e-4);
  TwoFidelityObjective mapped(c);
  const MultiFidelitySummary s = run_space_mapping(c, mapped, {});
  // Plain BOBYQA on the expensive model until it is as close (the same 1 sigma).
  auto plain = c;
  plain.cheap_fidelity.reset();
  plain.stop_value = 2.0;  // within 1 sigma on both targets is at most 2
  TwoFidelityObjective alone(plain);
  const CalibrationSummary p = run_calibration(plain, alone, {});
  ASSERT_TRUE(p.best_objective);
  EXPECT_LE(*p.best_objective, 2.0);
  std::cout << "space mapping: " << s.mapping.expensive_evaluations << " expensive + " << s.mapping.cheap_evaluations
            << " cheap runs; BOBYQA on the expensive model alone: " << p.evaluations << " runs\n";
  EXPECT_LT(s.mapping.expensive_evaluations * 3, p.evaluations)
      << "space mapping " << s.mapping.expensive_evaluations << " expensive runs, BOBYQA " << p.evaluations;
}

TEST(SpaceMapping, StopsAtMaxExpensiveEvaluationsWithTheBestSoFar) {
  auto c = two_parameters(1e-9);  // unreachable: 1 sigma is below what the extraction resolves
  c.max_expensive_evaluations = 2;
  c.x_tolerance = 1e-12;
  TwoFidelityObjective f(c);
  const MultiFidelitySummary s = run_space_mapping(c, f, {});
  EXPECT_EQ(s.summary.stop_reason, "MAX_EXPENSIVE_EVALUATIONS_REACHED");
  EXPECT_EQ(s.mapping.expensive_evaluations, 2);
  ASSERT_EQ(s.mapping.steps.size(), 2u);
  ASSERT_TRUE(s.summary.best_objective);
  double lowest = *s.mapping.steps[0].objective;
  for (const auto& step : s.mapping.steps) lowest = std::min(lowest, *step.objective);
  EXPECT_EQ(*s.summary.best_objective, lowest);
}

TEST(SpaceMapping, ReplaysTheSameRequestsInTheSameOrder) {
  const auto c = two_parameters(1e-4);
  TwoFidelityObjective first(c), second(c);
  const auto a = run_space_mapping(c, first, {});
  const auto b = run_space_mapping(c, second, {});
  ASSERT_EQ(first.requests.size(), second.requests.size());
  for (std::size_t i = 0; i < first.requests.size(); ++i) {
    EXPECT_EQ(first.requests[i].x, second.requests[i].x) << i;
    EXPECT_EQ(first.requests[i].role, second.requests[i].role) << i;
  }
  EXPECT_EQ(a.summary.best_x, b.summary.best_x);
}

TEST(SpaceMapping, NoiseReplicatesRunOnTheCheapModelBeforeTheCoarseSearch) {
  auto c = two_parameters(1e-4);
  c.noise = studies::NoiseEstimate{4, 1e-9};
  TwoFidelityObjective f(c);
  const MultiFidelitySummary s = run_space_mapping(c, f, {});
  ASSERT_GE(f.requests.size(), 5u);
  for (int k = 0; k < 4; ++k) {
    EXPECT_EQ(f.requests[k].role, EvaluationRole::noise) << k;
    EXPECT_EQ(f.requests[k].fidelity, studies::Fidelity::cheap) << k;
  }
  EXPECT_EQ(f.requests[4].role, EvaluationRole::coarse);
  EXPECT_EQ(s.mapping.noise_evaluations, 4);
  EXPECT_EQ(s.summary.noise_replicates, 4);
  EXPECT_EQ(s.mapping.noise_evaluations + s.mapping.coarse_evaluations + s.mapping.extraction_evaluations,
            s.mapping.cheap_evaluations);
  // A smooth model has no noise: the floor is 0 and the mapping stops on the targets.
  EXPECT_EQ(s.summary.stop_reason, "TARGETS_WITHIN_1_SIGMA");
}

// A one-target energy pair: energy = 6.99 (p / p_ref)^1.5 plus a jitter of the given half-width
// that jumps at the slightest change of x (calibration_driver_test's NoisyEnergy), with the
// expensive model the cheap one at p = a x + b, against 6.99 J +- sigma.
struct EnergyPairShape {
  double a, b, p_ref;
  double cheap_jitter, expensive_jitter;
  double sigma;
};

class EnergyPair final : public Objective {
 public:
  explicit EnergyPair(EnergyPairShape shape) : shape_(shape) {}
  EvaluationOutcome evaluate(const std::vector<double>& x, std::int64_t iteration) override {
    return evaluate_batch({{x, iteration, 0, studies::Fidelity::expensive, EvaluationRole::optimisation}}).at(0);
  }
  std::vector<EvaluationOutcome> evaluate_batch(const std::vector<EvaluationRequest>& batch) override {
    std::vector<EvaluationOutcome> out;
    for (const EvaluationRequest& r : batch) {
      const bool cheap = r.fidelity == studies::Fidelity::cheap;
      expensive_runs += cheap ? 0 : 1;
      const double p = cheap ? r.x[0] : shape_.a * r.x[0] + shape_.b;
      const double h = std::sin(r.x[0] * (cheap ? 1.29898e10 : 7.8233e9)) * 43758.5453;
      const double jump = 2 * (h - std::floor(h)) - 1;
      const double energy = 6.99 * std::pow(p / shape_.p_ref, 1.5) +
                            (cheap ? shape_.cheap_jitter : shape_.expensive_jitter) * jump;
      EvaluationOutcome o;
      o.simulations = 1;
      o.simulated = {energy};
      o.residuals = {energy - 6.99};
      o.objective = (energy - 6.99) * (energy - 6.99) / (shape_.sigma * shape_.sigma);
      out.push_back(std::move(o));
    }
    return out;
  }
  int expensive_runs = 0;

 private:
  EnergyPairShape shape_;
};

// A chaotic pair in miniature: a noise of half-width 0.035 J on both models, the expensive one
// the cheap one at 0.9 x + 0.01, against a sigma of 0.01 J, below the noise: 1 sigma cannot be
// told apart, and the mapping must stop on the noise floor.
EnergyPair noisy_energy_pair() { return EnergyPair({0.9, 0.01, 0.1234, 0.035, 0.035, 0.01}); }

// max_strain in [lo, hi] from `start` against 6.99 J +- sigma, two fidelities, BOBYQA.
studies::Calibration energy_calibration(double lo, double hi, double start, double sigma, int max_evaluations) {
  studies::Calibration c;
  c.free = {{"max_strain", lo, hi, start, studies::Scale::Linear}};
  studies::Target t;
  t.quantity = "absorbed_energy";
  t.value = 6.99;
  t.sigma = sigma;
  c.targets = {t};
  c.algorithm = "LN_BOBYQA";
  c.max_evaluations = max_evaluations;
  c.cheap_fidelity = studies::CheapFidelity{};
  c.max_expensive_evaluations = 10;
  return c;
}

TEST(SpaceMapping, StopsOnTheNoiseFloorWhenTheNoiseHidesOneSigma) {
  studies::Calibration c = energy_calibration(0.03, 0.2, 0.08, 0.01, 60);
  c.x_tolerance = 1e-6;  // below what the noise lets the extraction resolve
  c.noise = studies::NoiseEstimate{8, 1e-9};
  EnergyPair f = noisy_energy_pair();
  const MultiFidelitySummary s = run_space_mapping(c, f, {});
  std::cout << "noisy pair: " << s.mapping.expensive_evaluations << " expensive runs, noise floor "
            << s.summary.noise_floor << ", best " << s.summary.best_x[0] << ", " << s.summary.stop_reason << "\n";
  EXPECT_GT(s.summary.noise_floor, 1.0) << "noise of 2 sigma: a floor of about 4";
  EXPECT_EQ(s.summary.stop_reason.rfind("NOISE_FLOOR_REACHED", 0), 0u) << s.summary.stop_reason;
  EXPECT_LT(s.mapping.expensive_evaluations, 10);
  // B stays a map of order 1 (a Broyden update fed by two equal extractions would zero it).
  EXPECT_GT(std::abs(s.mapping.broyden[0][0]), 0.1);
  // The expensive root is (0.1234 - 0.01) / 0.9 = 0.126; the noise (0.02 J standard
  // deviation on either model) is about 3e-4 of max_strain on each.
  EXPECT_NEAR(s.summary.best_x[0], 0.126, 1.5e-3);
}

// The paper Charpy pair in miniature (docs/calibration.md, "Multi-fidelity"): a cheap bar
// whose energy jumps by up to +-0.3 J at the slightest change of max_strain, and a smooth
// expensive one (run-to-run scatter 0.0014 J) at 0.97 x + 0.004, against 6.99 +- 0.02 J. Where
// the cheap jitter is larger than the expensive runs' remaining misfit, the extraction finds a
// p that matches an expensive run anywhere near its start: it can return z* itself for an
// expensive run 6 sigma off (the mapping alone then stopped at once, "converged"), or the
// same p for two different x. The expensive runs still resolve the step.
EnergyPair chaotic_cheap_smooth_expensive() { return EnergyPair({0.97, 0.004, 0.257, 0.3, 0.0014, 0.02}); }

studies::Calibration charpy_pair() {
  studies::Calibration c = energy_calibration(0.05, 0.4, 0.257, 0.02, 30);
  c.f_tolerance = 1e-4;
  return c;
}

TEST(SpaceMapping, DirectPhaseTakesTheStepFromTheExpensiveRunsWhereTheCheapNoiseHidesIt) {
  const auto c = charpy_pair();
  EnergyPair f = chaotic_cheap_smooth_expensive();
  const MultiFidelitySummary s = run_space_mapping(c, f, {});
  std::cout << "chaotic cheap, smooth expensive: " << s.mapping.expensive_evaluations << " expensive runs ("
            << s.mapping.direct_steps << " direct), " << s.mapping.cheap_evaluations << " cheap, best "
            << s.summary.best_x[0] << " at " << *s.summary.best_objective << ", " << s.summary.stop_reason << "\n";
  EXPECT_EQ(s.summary.stop_reason, "TARGETS_WITHIN_1_SIGMA");
  EXPECT_LE(s.mapping.expensive_evaluations, 6);
  // The expensive root: 0.97 x + 0.004 = 0.257, to 1 sigma of energy over the slope.
  EXPECT_NEAR(s.summary.best_x[0], (0.257 - 0.004) / 0.97, 0.02 / (1.5 * 6.99 / 0.257 * 0.97));
  ASSERT_GE(s.mapping.direct_from_iteration, 0) << "the mapping did not stall: the pair does not test the direct phase";
  EXPECT_GE(s.mapping.direct_steps, 1);
  EXPECT_TRUE(s.mapping.steps.back().direct);
  ASSERT_EQ(s.mapping.expensive_jacobian.size(), 1u);
  // The expensive slope in sigmas over the box near the root, 1.5 E / p * 0.97 * 0.35 / 0.02
  // = 693, from the secants of the expensive runs: within the curvature between them.
  EXPECT_NEAR(s.mapping.expensive_jacobian[0][0], 1.5 * 6.99 / 0.257 * 0.97 * 0.35 / 0.02, 0.1 * 693.0);
}

TEST(SpaceMapping, DirectCorrectionReachesTheExpensiveOptimumWithoutAnExtraction) {
  auto c = two_parameters(1e-4);
  c.cheap_fidelity->correction = studies::CheapFidelity::Correction::direct;
  TwoFidelityObjective f(c);
  const MultiFidelitySummary s = run_space_mapping(c, f, {});
  std::cout << "direct correction: " << s.mapping.expensive_evaluations << " expensive + "
            << s.mapping.cheap_evaluations << " cheap runs, " << s.summary.stop_reason << "\n";
  EXPECT_EQ(s.summary.stop_reason, "TARGETS_WITHIN_1_SIGMA");
  EXPECT_EQ(s.mapping.direct_from_iteration, s.mapping.coarse_evaluations) << "from the first expensive run";
  // The only cheap runs after the coarse search are the 2 n slope runs.
  EXPECT_EQ(s.mapping.extraction_evaluations, 4);
  EXPECT_LE(s.mapping.expensive_evaluations, 8);
  EXPECT_NEAR(s.summary.best_x[0], kExpensiveOptimum[0], 1e-3);
  EXPECT_NEAR(s.summary.best_x[1], kExpensiveOptimum[1], 1e-3);
}

TEST(SpaceMappingStep, DirectStepSolvesALinearModelAndKeepsInsideRadiusAndBox) {
  // r(x) = J (x - x*) with x* = (0.6, 0.3): one step from anywhere lands on x*.
  const std::vector<std::vector<double>> j{{2.0, 0.5}, {-1.0, 3.0}, {0.5, 0.5}};
  const std::vector<double> x{0.5, 0.5}, star{0.6, 0.3};
  std::vector<double> r(3);
  for (int t = 0; t < 3; ++t) r[t] = j[t][0] * (x[0] - star[0]) + j[t][1] * (x[1] - star[1]);
  const DirectStep full = direct_step(x, r, j, 1.0);
  EXPECT_NEAR(full.x[0], 0.6, 1e-12);
  EXPECT_NEAR(full.x[1], 0.3, 1e-12);
  EXPECT_NEAR(full.predicted_objective, 0.0, 1e-20);
  EXPECT_NEAR(full.length, std::hypot(0.1, 0.2), 1e-12);
  const DirectStep short_step = direct_step(x, r, j, 0.05);
  EXPECT_NEAR(short_step.length, 0.05, 1e-12);
  EXPECT_NEAR((short_step.x[0] - 0.5) / (short_step.x[1] - 0.5), 0.1 / -0.2, 1e-12) << "same direction";
  // A root outside the box: clamped, and the length is the step as taken.
  const std::vector<double> edge{0.95, 0.5};
  std::vector<double> r_edge(3);
  for (int t = 0; t < 3; ++t) r_edge[t] = j[t][0] * (edge[0] - 1.2) + j[t][1] * (edge[1] - 0.5);
  const DirectStep clamped = direct_step(edge, r_edge, j, 1.0);
  EXPECT_DOUBLE_EQ(clamped.x[0], 1.0);
  EXPECT_NEAR(clamped.length, 0.05, 1e-12);
}

TEST(SpaceMappingStep, JacobianBroydenUpdateMeetsTheSecantEquationAndKeepsTheOrthogonalPart) {
  std::vector<std::vector<double>> j{{1.0, 0.0}, {0.0, 1.0}, {1.0, 1.0}};
  const std::vector<double> h{0.2, 0.0}, dr{0.6, -0.1, 0.1};
  broyden_update_jacobian(j, h, dr);
  for (int t = 0; t < 3; ++t) EXPECT_NEAR(j[t][0] * h[0] + j[t][1] * h[1], dr[t], 1e-14);
  // Broyden changes J only along h: the column of the parameter h does not move stays.
  EXPECT_DOUBLE_EQ(j[0][1], 0.0);
  EXPECT_DOUBLE_EQ(j[1][1], 1.0);
  EXPECT_DOUBLE_EQ(j[2][1], 1.0);
}

// A rerun or a resume replays the stored evaluations from the cache, which only works if the
// driver asks for the same requests in the same order given the same outcomes: here through
// a stall, the slope runs and the direct phase's trust-radius changes.
TEST(SpaceMapping, DirectPhaseReplaysTheSameRequestsInTheSameOrder) {
  const auto c = charpy_pair();
  EnergyPair first = chaotic_cheap_smooth_expensive(), second = chaotic_cheap_smooth_expensive();
  std::vector<EvaluationRequest> asked_first, asked_second;
  const auto a = run_space_mapping(c, first, [&](const IterationReport& r) {
    asked_first.push_back({r.x, r.iteration, 0, r.fidelity, r.role});
  });
  const auto b = run_space_mapping(c, second, [&](const IterationReport& r) {
    asked_second.push_back({r.x, r.iteration, 0, r.fidelity, r.role});
  });
  ASSERT_GE(a.mapping.direct_steps, 1) << "the pair must reach the direct phase";
  ASSERT_EQ(asked_first.size(), asked_second.size());
  for (std::size_t i = 0; i < asked_first.size(); ++i) {
    EXPECT_EQ(asked_first[i].x, asked_second[i].x) << i;
    // One numbering for the whole calibration, the slope runs included: a resume finds each
    // stored evaluation by its number.
    EXPECT_EQ(asked_first[i].iteration, static_cast<std::int64_t>(i)) << i;
    EXPECT_EQ(asked_first[i].role, asked_second[i].role) << i;
  }
  EXPECT_EQ(a.summary.best_x, b.summary.best_x);
  EXPECT_EQ(a.mapping.expensive_jacobian, b.mapping.expensive_jacobian);
}

TEST(SpaceMapping, ProgressReportsSayTheFidelityAndThePhase) {
  const auto c = two_parameters(1e-4);
  TwoFidelityObjective f(c);
  std::vector<IterationReport> reports;
  (void)run_space_mapping(c, f, [&](const IterationReport& r) { reports.push_back(r); });
  ASSERT_EQ(reports.size(), f.requests.size());
  for (std::size_t i = 0; i < reports.size(); ++i) {
    EXPECT_EQ(reports[i].iteration, f.requests[i].iteration);
    EXPECT_EQ(reports[i].role, f.requests[i].role) << i;
    EXPECT_EQ(reports[i].fidelity, f.requests[i].fidelity) << i;
  }
}

}  // namespace
}  // namespace demcal::runner
