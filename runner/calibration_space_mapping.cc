#include "runner/calibration_space_mapping.h"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <exception>
#include <limits>

namespace demcal::runner {
namespace {

// The default of calibrate.x_tolerance for the mapping: |p_k - z*| below 0.1 % of the box is
// as close as a cheap model that is itself noisy at the 0.1-1 % level can place the expensive
// optimum (docs/calibration.md, "Simulation noise").
constexpr double kDefaultMappingTolerance = 1e-3;

// B maps steps of the expensive model's scaled parameters onto the cheap model's, both over
// the same box: for two models of the same physics its entries are of order 1. A pivot below
// 1e-6 (the cheap parameter moving a millionth of its box while the expensive one crosses
// all of it) is no property of the models but a Broyden update fed by noise (two extractions
// that returned the same p for different x): such a B is not solved but replaced.
constexpr double kSingularPivot = 1e-6;

bool nearly_singular(const std::vector<std::vector<double>>& b) {
  const std::size_t n = b.size();
  std::vector<std::vector<double>> a = b;
  for (std::size_t col = 0; col < n; ++col) {
    std::size_t pivot = col;
    for (std::size_t r = col + 1; r < n; ++r) {
      if (std::abs(a[r][col]) > std::abs(a[pivot][col])) pivot = r;
    }
    if (!(std::abs(a[pivot][col]) > kSingularPivot)) return true;
    std::swap(a[pivot], a[col]);
    for (std::size_t r = col + 1; r < n; ++r) {
      const double m = a[r][col] / a[col][col];
      for (std::size_t k = col; k < n; ++k) a[r][k] -= m * a[col][k];
    }
  }
  return false;
}

std::vector<double> scaled(const studies::Calibration& c, const std::vector<double>& x) {
  std::vector<double> u(x.size());
  for (std::size_t i = 0; i < x.size(); ++i) u[i] = to_scaled(c.free[i], x[i]);
  return u;
}

std::vector<double> declared(const studies::Calibration& c, const std::vector<double>& u) {
  std::vector<double> x(u.size());
  for (std::size_t i = 0; i < u.size(); ++i) x[i] = from_scaled(c.free[i], u[i]);
  return x;
}

// The direct phase's first Jacobian takes the cheap model's slopes by central differences
// over 10 % of the box (p +- 0.05 in every scaled variable). A cheap model of a contact
// problem is chaotic at small scales (the quick Charpy bar's energy jumps by 0.14 J between
// max_strain values 2e-5 apart, docs/calibration.md) and smooth over larger ones: over 10 %
// of max_strain's box its energy moves by about 1.3 J, so the noise is a fifth of the slope,
// which Broyden's updates from the expensive runs then correct.
constexpr double kCheapJacobianStep = 0.05;

// The direct phase's first trust radius: the NLopt driver's first step, a fifth of the box.
constexpr double kDirectFirstRadius = 0.2;

double norm(const std::vector<double>& v) {
  double s = 0;
  for (double x : v) s += x * x;
  return std::sqrt(s);
}

// The cheap model's runs of one phase (the coarse search or one parameter extraction) as
// the NLopt driver sees them: numbered after everything that ran before, on the cheap
// fidelity, with the phase's role (noise replicates keep theirs). For an extraction the
// objective is the misfit to the expensive run's simulated targets instead of the
// measurements; the stored row keeps the objective against the measurements, so every
// row's objective means the same thing.
class PhaseObjective final : public Objective {
 public:
  PhaseObjective(Objective& inner, const studies::Calibration& settings, EvaluationRole role,
                 std::int64_t first_iteration, const std::vector<double>* expensive_simulated)
      : inner_(inner),
        settings_(settings),
        role_(role),
        first_(first_iteration),
        expensive_simulated_(expensive_simulated) {}

  EvaluationOutcome evaluate(const std::vector<double>& x, std::int64_t iteration) override {
    return evaluate_batch({{x, iteration, 0, studies::Fidelity::cheap, EvaluationRole::optimisation}}).at(0);
  }

  std::vector<EvaluationOutcome> evaluate_batch(const std::vector<EvaluationRequest>& batch) override {
    std::vector<EvaluationRequest> requests = batch;
    for (EvaluationRequest& r : requests) {
      r.iteration += first_;
      r.fidelity = studies::Fidelity::cheap;
      if (r.role != EvaluationRole::noise) r.role = role_;
    }
    std::vector<EvaluationOutcome> outcomes = inner_.evaluate_batch(requests);
    for (EvaluationOutcome& o : outcomes) {
      simulations += o.simulations;
      if (expensive_simulated_ != nullptr && o.objective) o.objective = extraction_misfit(o.simulated);
    }
    evaluations += static_cast<std::int64_t>(requests.size());
    return outcomes;
  }

  std::int64_t evaluations = 0;
  std::int64_t simulations = 0;

 private:
  // sum_t w_t (c_t(p) - e_t(x_k))^2, in the targets' own weights; nullopt when a target is
  // missing on either side.
  std::optional<double> extraction_misfit(const std::vector<double>& simulated) const {
    double sum = 0;
    for (std::size_t t = 0; t < settings_.targets.size(); ++t) {
      const double c = t < simulated.size() ? simulated[t] : std::nan("");
      const double e = t < expensive_simulated_->size() ? (*expensive_simulated_)[t] : std::nan("");
      if (!std::isfinite(c) || !std::isfinite(e)) return std::nullopt;
      sum += settings_.targets[t].residual_weight() * (c - e) * (c - e);
    }
    return sum;
  }

  Objective& inner_;
  const studies::Calibration& settings_;
  EvaluationRole role_;
  std::int64_t first_;
  const std::vector<double>* expensive_simulated_;
};

// The residuals in sigmas, sqrt(w_t) (sim_t - value_t), whose squares sum to the objective;
// nullopt when one is missing.
std::optional<Eigen::VectorXd> whitened_residuals(const studies::Calibration& c, const EvaluationOutcome& o) {
  Eigen::VectorXd r(static_cast<Eigen::Index>(c.targets.size()));
  for (std::size_t t = 0; t < c.targets.size(); ++t) {
    const double v = t < o.residuals.size() ? o.residuals[t] : std::nan("");
    if (!std::isfinite(v)) return std::nullopt;
    r[static_cast<Eigen::Index>(t)] = std::sqrt(c.targets[t].residual_weight()) * v;
  }
  return r;
}

Eigen::VectorXd to_eigen(const std::vector<double>& v) {
  return Eigen::Map<const Eigen::VectorXd>(v.data(), static_cast<Eigen::Index>(v.size()));
}

std::vector<double> to_std(const Eigen::VectorXd& v) { return {v.data(), v.data() + v.size()}; }

// Within 1 sigma on every target (a weighted target's sigma is 1/sqrt(weight)).
bool within_one_sigma(const studies::Calibration& c, const EvaluationOutcome& o) {
  for (std::size_t t = 0; t < c.targets.size(); ++t) {
    const double r = t < o.residuals.size() ? o.residuals[t] : std::nan("");
    if (!std::isfinite(r) || r * r * c.targets[t].residual_weight() > 1.0) return false;
  }
  return true;
}

}  // namespace

std::vector<double> space_mapping_step(const std::vector<double>& x, const std::vector<std::vector<double>>& b,
                                       const std::vector<double>& f) {
  const std::size_t n = x.size();
  // Solve B d = -f by Gaussian elimination with partial pivoting (n is the number of free
  // parameters: a handful).
  std::vector<std::vector<double>> a = b;
  std::vector<double> d(n);
  for (std::size_t i = 0; i < n; ++i) d[i] = -f[i];
  bool singular = false;
  for (std::size_t col = 0; col < n && !singular; ++col) {
    std::size_t pivot = col;
    for (std::size_t r = col + 1; r < n; ++r) {
      if (std::abs(a[r][col]) > std::abs(a[pivot][col])) pivot = r;
    }
    if (!(std::abs(a[pivot][col]) > kSingularPivot)) {
      singular = true;
      break;
    }
    std::swap(a[pivot], a[col]);
    std::swap(d[pivot], d[col]);
    for (std::size_t r = col + 1; r < n; ++r) {
      const double m = a[r][col] / a[col][col];
      for (std::size_t k = col; k < n; ++k) a[r][k] -= m * a[col][k];
      d[r] -= m * d[col];
    }
  }
  if (!singular) {
    for (std::size_t i = n; i-- > 0;) {
      double s = d[i];
      for (std::size_t k = i + 1; k < n; ++k) s -= a[i][k] * d[k];
      d[i] = s / a[i][i];
    }
  } else {
    for (std::size_t i = 0; i < n; ++i) d[i] = -f[i];
  }
  std::vector<double> next(n);
  for (std::size_t i = 0; i < n; ++i) next[i] = std::clamp(x[i] + d[i], 0.0, 1.0);
  return next;
}

bool broyden_update(std::vector<std::vector<double>>& b, const std::vector<double>& h, const std::vector<double>& df) {
  const std::size_t n = h.size();
  double hh = 0;
  for (double v : h) hh += v * v;
  if (!(hh > 0)) return false;
  const std::vector<std::vector<double>> before = b;
  std::vector<double> r(n);  // df - B h
  for (std::size_t i = 0; i < n; ++i) {
    double bh = 0;
    for (std::size_t k = 0; k < n; ++k) bh += b[i][k] * h[k];
    r[i] = df[i] - bh;
  }
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t k = 0; k < n; ++k) b[i][k] += r[i] * h[k] / hh;
  }
  if (nearly_singular(b)) {
    b = before;
    return false;
  }
  return true;
}

void broyden_update_jacobian(std::vector<std::vector<double>>& j, const std::vector<double>& h,
                             const std::vector<double>& dr) {
  double hh = 0;
  for (double v : h) hh += v * v;
  if (!(hh > 0)) return;
  for (std::size_t t = 0; t < j.size(); ++t) {
    double jh = 0;
    for (std::size_t i = 0; i < h.size(); ++i) jh += j[t][i] * h[i];
    const double miss = dr[t] - jh;
    for (std::size_t i = 0; i < h.size(); ++i) j[t][i] += miss * h[i] / hh;
  }
}

DirectStep direct_step(const std::vector<double>& x, const std::vector<double>& r,
                       const std::vector<std::vector<double>>& j, double radius) {
  const auto m = static_cast<Eigen::Index>(r.size());
  const auto n = static_cast<Eigen::Index>(x.size());
  Eigen::MatrixXd a(m, n);
  for (Eigen::Index t = 0; t < m; ++t) {
    for (Eigen::Index i = 0; i < n; ++i) a(t, i) = j[static_cast<std::size_t>(t)][static_cast<std::size_t>(i)];
  }
  const Eigen::VectorXd rv = to_eigen(r);
  // The least-squares step with the least length: fewer targets than parameters leave a
  // subspace free, and the step does not wander along it.
  Eigen::VectorXd d = a.completeOrthogonalDecomposition().solve(-rv);
  if (!d.allFinite()) d.setZero();
  if (d.norm() > radius) d *= radius / d.norm();
  DirectStep out;
  out.x.resize(x.size());
  Eigen::VectorXd taken(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    const auto k = static_cast<std::size_t>(i);
    out.x[k] = std::clamp(x[k] + d[i], 0.0, 1.0);
    taken[i] = out.x[k] - x[k];
  }
  out.length = taken.norm();
  out.predicted_objective = (rv + a * taken).squaredNorm();
  out.predicted_shift = (a * taken).norm();
  return out;
}

namespace {

// The cheap model's Jacobian of the whitened residuals at p (scaled), by central differences
// over kCheapJacobianStep each way (one-sided where p is that close to the box), from 2 n cheap
// runs numbered from `first_iteration`, each reported as a slope run of the direct phase.
struct CheapSlopes {
  std::vector<std::vector<double>> jacobian;  // targets x parameters
  std::int64_t evaluations = 0, simulations = 0;
  std::string stop;   // the objective asked to stop (Ctrl-C, store failure)
  std::string error;  // a slope run failed
};

CheapSlopes cheap_slopes(Objective& objective, const studies::Calibration& settings, const std::vector<double>& p,
                         std::int64_t first_iteration, const std::optional<double>& best,
                         const std::vector<double>& best_x,
                         const std::function<void(const IterationReport&)>& on_iteration) {
  const std::size_t n = p.size();
  std::vector<EvaluationRequest> stencil;
  std::vector<double> lo(n), hi(n);
  for (std::size_t i = 0; i < n; ++i) {
    lo[i] = std::max(0.0, p[i] - kCheapJacobianStep);
    hi[i] = std::min(1.0, p[i] + kCheapJacobianStep);
    for (double u : {lo[i], hi[i]}) {
      std::vector<double> q = p;
      q[i] = u;
      stencil.push_back({declared(settings, q), static_cast<std::int64_t>(stencil.size()), 0,
                         studies::Fidelity::cheap, EvaluationRole::extraction});
    }
  }
  PhaseObjective stencil_objective(objective, settings, EvaluationRole::extraction, first_iteration, nullptr);
  const std::vector<EvaluationOutcome> sides = stencil_objective.evaluate_batch(stencil);
  CheapSlopes out;
  out.evaluations = stencil_objective.evaluations;
  out.simulations = stencil_objective.simulations;
  for (std::size_t k = 0; k < stencil.size(); ++k) {
    IterationReport sr;
    sr.iteration = first_iteration + static_cast<std::int64_t>(k);
    sr.x = stencil[k].x;
    const bool side_ok = k < sides.size() && sides[k].objective.has_value();
    sr.objective = side_ok ? *sides[k].objective : std::numeric_limits<double>::quiet_NaN();
    sr.failed = !side_ok;
    sr.best_objective = best.value_or(sr.objective);
    sr.best_x = best_x;
    sr.outcome = k < sides.size() ? &sides[k] : nullptr;
    sr.fidelity = studies::Fidelity::cheap;
    sr.role = EvaluationRole::extraction;
    sr.objective_label = "slope run for the direct phase, objective";
    if (on_iteration) on_iteration(sr);
    if (k < sides.size() && sides[k].stop) {
      out.stop = sides[k].error.empty() ? "stopped" : "stopped: " + sides[k].error;
      return out;
    }
  }
  out.jacobian.assign(settings.targets.size(), std::vector<double>(n, 0.0));
  for (std::size_t i = 0; i < n; ++i) {
    const auto minus = sides.size() > 2 * i ? whitened_residuals(settings, sides[2 * i]) : std::nullopt;
    const auto plus = sides.size() > 2 * i + 1 ? whitened_residuals(settings, sides[2 * i + 1]) : std::nullopt;
    if (!minus || !plus || !(hi[i] > lo[i])) {
      out.error = "the cheap model failed beside the parameters the direct phase starts from, so it has no slopes";
      return out;
    }
    for (std::size_t t = 0; t < settings.targets.size(); ++t) {
      const auto e = static_cast<Eigen::Index>(t);
      out.jacobian[t][i] = ((*plus)[e] - (*minus)[e]) / (hi[i] - lo[i]);
    }
  }
  return out;
}

}  // namespace

MultiFidelitySummary run_space_mapping(const studies::Calibration& settings, Objective& objective,
                                       const std::function<void(const IterationReport&)>& on_iteration) {
  MultiFidelitySummary out;
  CalibrationSummary& summary = out.summary;
  SpaceMappingReport& mapping = out.mapping;
  const std::size_t n = settings.free.size();
  std::int64_t next_iteration = 0;
  std::optional<double> best;
  std::vector<double> best_x;
  std::size_t best_step = 0;

  // The cheap phases' progress: their own numbering and best, shifted into the whole's.
  auto phase_reporter = [&](EvaluationRole role, std::int64_t first) {
    return std::function<void(const IterationReport&)>([&, role, first](const IterationReport& r) {
      IterationReport report = r;
      report.iteration += first;
      report.fidelity = studies::Fidelity::cheap;
      if (report.role != EvaluationRole::noise) report.role = role;
      if (on_iteration) on_iteration(report);
    });
  };

  // 1. The coarse search on the cheap model.
  PhaseObjective coarse_objective(objective, settings, EvaluationRole::coarse, next_iteration, nullptr);
  const CalibrationSummary coarse =
      run_calibration(settings, coarse_objective, phase_reporter(EvaluationRole::coarse, next_iteration));
  next_iteration += coarse.evaluations;
  mapping.cheap_evaluations += coarse_objective.evaluations;
  mapping.cheap_simulations += coarse_objective.simulations;
  // The replicates run first, as one batch of the coarse search (calibration_driver.h).
  mapping.noise_evaluations = std::min<std::int64_t>(settings.noise ? settings.noise->replicates : 0,
                                                     coarse_objective.evaluations);
  mapping.coarse_evaluations = coarse_objective.evaluations - mapping.noise_evaluations;
  summary.noise_replicates = coarse.noise_replicates;
  summary.target_noise = coarse.target_noise;
  summary.objective_noise = coarse.objective_noise;
  summary.noise_floor = coarse.noise_floor;
  auto finish = [&](std::string reason, bool success) {
    summary.stop_reason = std::move(reason);
    summary.success = success && best.has_value();
    summary.best_objective = best;
    summary.best_x = best ? best_x : mapping.coarse_optimum;
    if (summary.best_x.empty()) {
      for (const auto& p : settings.free) summary.best_x.push_back(p.start);
    }
    summary.evaluations = next_iteration;
    summary.simulations = mapping.cheap_simulations + mapping.expensive_simulations;
    if (best && best_step < mapping.steps.size()) mapping.extracted_at_best = mapping.steps[best_step].extracted;
    StartSummary s;
    for (const auto& p : settings.free) s.initial_x.push_back(p.start);
    s.best_x = summary.best_x;
    s.best_objective = best;
    s.evaluations = summary.evaluations;
    s.stop_reason = summary.stop_reason;
    s.success = summary.success;
    summary.starts = {s};
    return out;
  };
  if (!coarse.best_objective) {
    summary.error = coarse.error.empty() ? "the coarse search on the cheap model found no point: " + coarse.stop_reason
                                         : coarse.error;
    return finish(coarse.stop_reason.rfind("stopped", 0) == 0 ? coarse.stop_reason : "coarse search failed", false);
  }
  if (coarse.stop_reason.rfind("stopped", 0) == 0) return finish(coarse.stop_reason, false);
  mapping.coarse_optimum = coarse.best_x;
  const std::vector<double> z = scaled(settings, coarse.best_x);

  // The extraction's optimizer: the study's local algorithm (BOBYQA for a global one: the
  // extraction starts next to its answer), finer than the mapping's tolerance, no replicates.
  studies::Calibration extraction = settings;
  extraction.noise.reset();
  extraction.starts = 1;
  extraction.stop_value.reset();
  extraction.local_algorithm.reset();
  if (!extraction.algorithm.starts_with("LN_")) extraction.algorithm = "LN_BOBYQA";
  const double tolerance = settings.x_tolerance.value_or(kDefaultMappingTolerance);
  extraction.x_tolerance = 0.1 * tolerance;

  // 2.-4. The mapping, then (4b) the direct phase.
  mapping.broyden.assign(n, std::vector<double>(n, 0.0));
  for (std::size_t i = 0; i < n; ++i) mapping.broyden[i][i] = 1.0;
  std::vector<double> x = z, p = z, x_prev, f_prev;
  // The expensive runs' whitened residuals: the last one's, and the best one's with its x
  // (scaled), for the direct phase.
  std::vector<double> r_prev, r_best, u_best;  // r_best, u_best: of `best`
  const bool direct_only =
      settings.cheap_fidelity && settings.cheap_fidelity->correction == studies::CheapFidelity::Correction::direct;
  bool direct = false;
  double radius = kDirectFirstRadius;
  // The replicates' scatter of the targets in sigmas, over all targets (0: not measured).
  double residual_noise = 0;
  for (std::size_t t = 0; t < settings.targets.size() && t < summary.target_noise.size(); ++t) {
    const double v = summary.target_noise[t];
    if (std::isfinite(v)) residual_noise += settings.targets[t].residual_weight() * v * v;
  }
  residual_noise = std::sqrt(residual_noise);
  double last_direct_length = 0;
  for (;;) {
    if (mapping.expensive_evaluations >= settings.max_expensive_evaluations) {
      return finish("MAX_EXPENSIVE_EVALUATIONS_REACHED", true);
    }
    // The expensive run at x_k.
    EvaluationRequest request{declared(settings, x), next_iteration++, 0, studies::Fidelity::expensive,
                              EvaluationRole::expensive};
    EvaluationOutcome outcome;
    try {
      auto outcomes = objective.evaluate_batch({request});
      if (outcomes.size() == 1) outcome = std::move(outcomes.front());
      else outcome.error = "the objective returned " + std::to_string(outcomes.size()) + " outcomes for 1 request";
    } catch (const std::exception& e) {
      outcome.error = std::string("objective threw: ") + e.what();
    }
    ++mapping.expensive_evaluations;
    mapping.expensive_simulations += outcome.simulations;
    const auto whitened = whitened_residuals(settings, outcome);
    const bool ok = outcome.objective && std::isfinite(*outcome.objective) && whitened.has_value();
    SpaceMappingStep step;
    step.iteration = request.iteration;
    step.x = request.x;
    step.objective = ok ? outcome.objective : std::nullopt;
    step.mismatch = std::nan("");
    step.direct = direct;
    mapping.steps.push_back(step);
    if (direct) ++mapping.direct_steps;
    // The direct phase's base: the best run before this one.
    const std::optional<double> base_objective = best;
    const std::vector<double> u_base = u_best, r_base = r_best;
    if (ok && (!best || *outcome.objective < *best)) {
      best = outcome.objective;
      best_x = request.x;
      best_step = mapping.steps.size() - 1;
      u_best = x;
      r_best = to_std(*whitened);
    }
    IterationReport report;
    report.iteration = request.iteration;
    report.x = request.x;
    report.objective = ok ? *outcome.objective : std::numeric_limits<double>::quiet_NaN();
    report.failed = !ok;
    report.best_objective = best.value_or(report.objective);
    report.best_x = best ? best_x : request.x;
    report.outcome = &outcome;
    report.fidelity = studies::Fidelity::expensive;
    report.role = EvaluationRole::expensive;
    if (on_iteration) on_iteration(report);
    if (outcome.stop) return finish(outcome.error.empty() ? "stopped" : "stopped: " + outcome.error, false);
    if (!ok) return finish("expensive evaluation " + std::to_string(request.iteration + 1) + " failed: " + outcome.error, false);
    if (within_one_sigma(settings, outcome)) return finish("TARGETS_WITHIN_1_SIGMA", true);
    const std::vector<double> r = to_std(*whitened);

    if (direct) {
      // 4b. Broyden's update from the step just taken (from the best run before it), then
      // the trust radius: wider after a step that paid, half the step after one that did not.
      std::vector<double> h(n), dr(r.size());
      for (std::size_t i = 0; i < n; ++i) h[i] = x[i] - u_base[i];
      for (std::size_t t = 0; t < r.size(); ++t) dr[t] = r[t] - r_base[t];
      broyden_update_jacobian(mapping.expensive_jacobian, h, dr);
      if (*outcome.objective < *base_objective) {
        radius = std::min(kDirectFirstRadius, std::max(radius, 2.0 * last_direct_length));
      } else {
        radius = 0.5 * last_direct_length;
      }
    } else {
      // With correction "direct" the first expensive run starts the direct phase at p = z*
      // (B = I); otherwise the mapping goes on until it stalls.
      if (!direct_only) {
        // The most the mapping can still gain: from here down to the cheap model's optimum,
        // which is what e(x) approaches as p(x) approaches z*. Less than the noise floor cannot
        // be told from the noise.
        if (summary.noise_floor > 0 && *outcome.objective - *coarse.best_objective < summary.noise_floor) {
          return finish("NOISE_FLOOR_REACHED", true);
        }

        // Parameter extraction at x_k, from the previous p.
        studies::Calibration at = extraction;
        const std::vector<double> p_declared = declared(settings, p);
        for (std::size_t i = 0; i < n; ++i) at.free[i].start = p_declared[i];
        PhaseObjective extract_objective(objective, settings, EvaluationRole::extraction, next_iteration,
                                         &outcome.simulated);
        // Its first step: after a Broyden step the answer is about |f_{k-1}| from p_{k-1} (with
        // an exact B, p_k = z*, so p_k - p_{k-1} = -f_{k-1}); the first extraction does not know
        // the shift and starts with the driver's fifth of the box.
        const double first_step = f_prev.empty() ? 0.2 : std::clamp(norm(f_prev), 10.0 * tolerance, 0.2);
        const CalibrationSummary extracted = run_calibration(
            at, extract_objective, phase_reporter(EvaluationRole::extraction, next_iteration), first_step);
        next_iteration += extracted.evaluations;
        mapping.cheap_evaluations += extract_objective.evaluations;
        mapping.cheap_simulations += extract_objective.simulations;
        mapping.extraction_evaluations += extract_objective.evaluations;
        if (extracted.stop_reason.rfind("stopped", 0) == 0) return finish(extracted.stop_reason, false);
        if (!extracted.best_objective) return finish("parameter extraction failed: " + extracted.stop_reason, false);
        const std::vector<double> p_before = p;
        p = scaled(settings, extracted.best_x);
        mapping.steps.back().extracted = extracted.best_x;
        std::vector<double> f(n);
        for (std::size_t i = 0; i < n; ++i) f[i] = p[i] - z[i];
        mapping.steps.back().mismatch = norm(f);
        if (!x_prev.empty()) {
          std::vector<double> h(n), df(n);
          for (std::size_t i = 0; i < n; ++i) h[i] = x[i] - x_prev[i], df[i] = f[i] - f_prev[i];
          broyden_update(mapping.broyden, h, df);
        }
        // The mapping has told all it can when p_k = z* (the expensive run is where the cheap
        // model puts the optimum, yet its targets are not within 1 sigma) or when the cheap
        // model cannot tell this expensive run from the last one: on a noisy cheap model the
        // extraction then returns (nearly) the same p for a different x, and another mapping
        // step would only repeat the last one. The expensive runs themselves still resolve the
        // step: the direct phase takes it from them.
        bool stalled = norm(f) < tolerance;
        if (!x_prev.empty()) {
          std::vector<double> dp(n);
          for (std::size_t i = 0; i < n; ++i) dp[i] = p[i] - p_before[i];
          stalled = stalled || norm(dp) < 0.1 * tolerance;
        }
        if (!stalled) {
          const std::vector<double> next = space_mapping_step(x, mapping.broyden, f);
          if (next == x) return finish("BOX_LIMITED (the step leaves the box where x already is)", true);
          x_prev = x;
          f_prev = f;
          r_prev = r;
          x = next;
          continue;
        }
      }
      // 4b. The direct phase starts: the expensive model's Jacobian is the cheap one's at p,
      // mapped through B (e(x) ~ c(p(x)), dp/dx ~ B), updated by Broyden with the secant of
      // the last two expensive runs.
      direct = true;
      mapping.direct_from_iteration = request.iteration;
      const CheapSlopes slopes =
          cheap_slopes(objective, settings, p, next_iteration, best, best_x, on_iteration);
      if (!slopes.stop.empty()) return finish(slopes.stop, false);
      next_iteration += slopes.evaluations;
      mapping.cheap_evaluations += slopes.evaluations;
      mapping.cheap_simulations += slopes.simulations;
      mapping.extraction_evaluations += slopes.evaluations;
      if (!slopes.error.empty()) return finish(slopes.error, false);
      const std::vector<std::vector<double>>& jc = slopes.jacobian;
      mapping.expensive_jacobian.assign(r.size(), std::vector<double>(n, 0.0));
      for (std::size_t t = 0; t < r.size(); ++t) {
        for (std::size_t j = 0; j < n; ++j) {
          for (std::size_t i = 0; i < n; ++i) mapping.expensive_jacobian[t][j] += jc[t][i] * mapping.broyden[i][j];
        }
      }
      if (!x_prev.empty() && r_prev.size() == r.size()) {
        std::vector<double> h(n), dr(r.size());
        for (std::size_t i = 0; i < n; ++i) h[i] = x[i] - x_prev[i];
        for (std::size_t t = 0; t < r.size(); ++t) dr[t] = r[t] - r_prev[t];
        broyden_update_jacobian(mapping.expensive_jacobian, h, dr);
      }
    }

    // 4b. The Gauss-Newton step from the best expensive run so far, inside the trust radius.
    const DirectStep next = direct_step(u_best, r_best, mapping.expensive_jacobian, radius);
    if (next.length < tolerance) {
      return finish("XTOL_REACHED (the direct phase's step is below x_tolerance)", true);
    }
    // A step that moves the targets, by the Jacobian, by less than their measured noise (in
    // sigmas, over all targets) asks the next run a question its own scatter answers.
    if (residual_noise > 0 && next.predicted_shift < residual_noise) {
      return finish("NOISE_FLOOR_REACHED (the direct step moves the targets less than their noise)", true);
    }
    last_direct_length = next.length;
    x_prev = x;
    r_prev = r;
    x = next.x;
  }
}

}  // namespace demcal::runner
