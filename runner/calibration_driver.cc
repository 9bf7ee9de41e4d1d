#include "runner/calibration_driver.h"

#include <nlopt.hpp>

#include <algorithm>
#include <cmath>
#include <exception>
#include <limits>
#include <set>

namespace demcal::runner {

double to_scaled(const studies::FreeParameter& p, double x) {
  if (p.scale == studies::Scale::Log) return std::log(x / p.min) / std::log(p.max / p.min);
  return (x - p.min) / (p.max - p.min);
}

double from_scaled(const studies::FreeParameter& p, double u) {
  u = std::clamp(u, 0.0, 1.0);
  if (p.scale == studies::Scale::Log) return p.min * std::pow(p.max / p.min, u);
  return p.min + u * (p.max - p.min);
}

std::string identifiability_warning(const studies::Calibration& settings) {
  // Targets that measure the same quantity of the same experiment are one piece of
  // information, however many times it was measured.
  std::set<std::string> independent;
  for (const auto& t : settings.targets) {
    std::string key = t.quantity + "|" + t.scenario + "|" + t.preset.value_or("");
    for (const auto& [name, value] : t.parameters) {
      key += "|" + name + "=" + (std::holds_alternative<double>(value) ? std::to_string(std::get<double>(value))
                                                                        : std::get<std::string>(value));
    }
    independent.insert(key);
  }
  if (settings.free.size() <= independent.size()) return "";
  return "warning: " + std::to_string(settings.free.size()) + " free parameters but only " +
         std::to_string(independent.size()) +
         " independent target(s): the parameters cannot all be identified (one measurement fixes one parameter); "
         "expect a valley of equally good solutions and read the sensitivities at the end";
}

namespace {

struct DriverState {
  const studies::Calibration* settings = nullptr;
  Objective* objective = nullptr;
  const std::function<void(const IterationReport&)>* on_iteration = nullptr;
  std::int64_t iteration = 0;
  std::int64_t simulations = 0;
  double largest = 0;
  bool any_success = false;
  std::optional<double> best;
  std::vector<double> best_x;
  bool stop_requested = false;
  std::string stop_error;
};

double objective_trampoline(unsigned n, const double* u, double* gradient, void* data) {
  auto& s = *static_cast<DriverState*>(data);
  (void)gradient;  // only derivative-free algorithms are accepted at submit
  std::vector<double> x(n);
  for (unsigned i = 0; i < n; ++i) x[i] = from_scaled(s.settings->free[i], u[i]);
  EvaluationOutcome outcome;
  try {
    outcome = s.objective->evaluate(x, s.iteration);
  } catch (const std::exception& e) {
    outcome.objective.reset();
    outcome.error = std::string("objective threw: ") + e.what();
  }
  s.simulations += outcome.simulations;
  IterationReport report;
  report.iteration = s.iteration++;
  report.x = x;
  report.outcome = &outcome;
  double value = 0;
  if (outcome.objective && std::isfinite(*outcome.objective)) {
    value = *outcome.objective;
    s.largest = s.any_success ? std::max(s.largest, value) : value;
    s.any_success = true;
    if (!s.best || value < *s.best) {
      s.best = value;
      s.best_x = x;
    }
  } else {
    value = std::max(1e6, 10.0 * s.largest);
    report.failed = true;
  }
  report.objective = value;
  report.best_objective = s.best.value_or(value);
  report.best_x = s.best ? s.best_x : x;
  if (*s.on_iteration) (*s.on_iteration)(report);
  if (outcome.stop) {
    s.stop_requested = true;
    s.stop_error = outcome.error;
    throw nlopt::forced_stop();
  }
  return value;
}

}  // namespace

CalibrationSummary run_calibration(const studies::Calibration& settings, Objective& objective,
                                   const std::function<void(const IterationReport&)>& on_iteration) {
  CalibrationSummary summary;
  const unsigned n = static_cast<unsigned>(settings.free.size());
  const nlopt_algorithm algorithm = nlopt_algorithm_from_string(settings.algorithm.c_str());
  if (static_cast<int>(algorithm) < 0) {
    summary.error = "calibrate.algorithm: '" + settings.algorithm + "' is not an NLopt algorithm of this build";
    return summary;
  }
  DriverState state;
  state.settings = &settings;
  state.objective = &objective;
  state.on_iteration = &on_iteration;
  std::vector<double> u(n);
  for (unsigned i = 0; i < n; ++i) u[i] = to_scaled(settings.free[i], settings.free[i].start);
  try {
    nlopt::srand(settings.seed);
    nlopt::opt opt(static_cast<nlopt::algorithm>(algorithm), n);
    opt.set_lower_bounds(std::vector<double>(n, 0.0));
    opt.set_upper_bounds(std::vector<double>(n, 1.0));
    opt.set_min_objective(objective_trampoline, &state);
    opt.set_maxeval(settings.max_evaluations);
    if (settings.max_time) opt.set_maxtime(*settings.max_time);
    if (settings.f_tolerance) opt.set_ftol_rel(*settings.f_tolerance);
    if (settings.x_tolerance) opt.set_xtol_rel(*settings.x_tolerance);
    if (settings.stop_value) opt.set_stopval(*settings.stop_value);
    if (settings.population) opt.set_population(static_cast<unsigned>(*settings.population));
    // The first step of a local optimizer: a fifth of the unit box, so the first iterates
    // explore the declared range instead of crawling from the start.
    opt.set_initial_step(std::vector<double>(n, 0.2));
    if (settings.local_algorithm) {
      const nlopt_algorithm local_algorithm = nlopt_algorithm_from_string(settings.local_algorithm->c_str());
      if (static_cast<int>(local_algorithm) < 0) {
        summary.error = "calibrate.local_algorithm: '" + *settings.local_algorithm + "' is not an NLopt algorithm";
        return summary;
      }
      nlopt::opt local(static_cast<nlopt::algorithm>(local_algorithm), n);
      local.set_xtol_rel(settings.x_tolerance.value_or(1e-4));
      local.set_ftol_rel(settings.f_tolerance.value_or(1e-8));
      opt.set_local_optimizer(local);
    }
    double f = 0;
    const nlopt::result result = opt.optimize(u, f);
    summary.success = result > 0;
    summary.stop_reason = nlopt_result_to_string(static_cast<nlopt_result>(result));
  } catch (const nlopt::forced_stop&) {
    summary.stop_reason = state.stop_error.empty() ? "stopped" : "stopped: " + state.stop_error;
  } catch (const nlopt::roundoff_limited&) {
    summary.stop_reason = "ROUNDOFF_LIMITED";
    summary.success = state.best.has_value();
  } catch (const std::exception& e) {
    summary.stop_reason = std::string("NLopt failed: ") + e.what();
    summary.error = summary.stop_reason;
  }
  summary.evaluations = state.iteration;
  summary.simulations = state.simulations;
  summary.best_objective = state.best;
  if (state.best) {
    summary.best_x = state.best_x;
  } else {
    for (const auto& p : settings.free) summary.best_x.push_back(p.start);
  }
  return summary;
}

}  // namespace demcal::runner
