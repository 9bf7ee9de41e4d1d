#include "runner/calibration_driver.h"
#include "runner/calibration_noise.h"

#include <nlopt.hpp>

#include <algorithm>
#include <cmath>
#include <exception>
#include <limits>
#include <condition_variable>
#include <mutex>
#include <set>
#include <thread>

#include "studies/sweep_sobol.h"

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

// The accounting of one start: its penalty history, its best, its NLopt result.
struct StartState {
  int index = 0;
  std::vector<double> u0;
  std::int64_t evaluations = 0;
  double largest = 0;
  bool any_success = false;
  std::optional<double> best;
  std::vector<double> best_x;
  std::string stop_reason;
  bool success = false;
  std::string error;
  bool stop_requested = false;
  std::string stop_error;
};

// The hand-over between a start's thread and the coordinator (multi-start only).
struct Slot {
  enum class State { running, submitted, answered, finished };
  State state = State::running;
  std::vector<double> x;  // declared units, set with `submitted`
  double value = 0;       // set with `answered`
  bool stop = false;
  std::condition_variable answered;
};

struct Driver {
  const studies::Calibration* settings = nullptr;
  double initial_step = 0.2;  // a local optimizer's first step in the scaled variables
  Objective* objective = nullptr;
  const std::function<void(const IterationReport&)>* on_iteration = nullptr;
  std::vector<StartState> starts;
  std::int64_t iteration = 0;
  std::int64_t simulations = 0;
  std::optional<double> best;
  std::vector<double> best_x;
  // calibrate.noise: the objective's noise floor (CalibrationSummary::noise_floor); > 0 stops
  // a start once a step improves the objective by less (NLopt ftol_abs).
  double objective_noise = 0;
  // Multi-start hand-over.
  bool concurrent = false;
  std::mutex mutex;
  std::condition_variable submitted;
  std::vector<std::unique_ptr<Slot>> slots;

  // Books one outcome of start `s` (on the coordinating thread, in iteration order) and
  // returns the value NLopt sees; sets *stop when the objective asked to stop.
  double account(StartState& st, std::int64_t it, const std::vector<double>& x, EvaluationOutcome& outcome,
                 bool* stop, EvaluationRole role = EvaluationRole::optimisation) {
    simulations += outcome.simulations;
    ++st.evaluations;
    IterationReport report;
    report.iteration = it;
    report.role = role;
    report.start = st.index;
    report.x = x;
    report.outcome = &outcome;
    double value = 0;
    if (outcome.objective && std::isfinite(*outcome.objective)) {
      value = *outcome.objective;
      st.largest = st.any_success ? std::max(st.largest, value) : value;
      st.any_success = true;
      if (!st.best || value < *st.best) {
        st.best = value;
        st.best_x = x;
      }
      if (!best || value < *best) {
        best = value;
        best_x = x;
      }
    } else {
      // The penalty follows this start's own history, so a start's path does not depend on
      // what the other starts met.
      value = std::max(1e6, 10.0 * st.largest);
      report.failed = true;
    }
    report.objective = value;
    report.best_objective = best.value_or(value);
    report.best_x = best ? best_x : x;
    if (*on_iteration) (*on_iteration)(report);
    *stop = outcome.stop;
    if (outcome.stop) {
      st.stop_requested = true;
      st.stop_error = outcome.error;
    }
    return value;
  }
};

struct StartContext {
  Driver* driver = nullptr;
  int index = 0;
};

std::vector<double> to_declared(const studies::Calibration& c, unsigned n, const double* u) {
  std::vector<double> x(n);
  for (unsigned i = 0; i < n; ++i) x[i] = from_scaled(c.free[i], u[i]);
  return x;
}

EvaluationOutcome failed_outcome(const std::string& error) {
  EvaluationOutcome outcome;
  outcome.error = error;
  return outcome;
}

double objective_trampoline(unsigned n, const double* u, double* gradient, void* data) {
  auto& ctx = *static_cast<StartContext*>(data);
  Driver& d = *ctx.driver;
  (void)gradient;  // only derivative-free algorithms are accepted at submit
  std::vector<double> x = to_declared(*d.settings, n, u);
  if (!d.concurrent) {
    EvaluationOutcome outcome;
    const std::int64_t it = d.iteration++;
    try {
      outcome = d.objective->evaluate(x, it);
    } catch (const std::exception& e) {
      outcome = failed_outcome(std::string("objective threw: ") + e.what());
    }
    bool stop = false;
    const double value = d.account(d.starts[static_cast<std::size_t>(ctx.index)], it, x, outcome, &stop);
    if (stop) throw nlopt::forced_stop();
    return value;
  }
  // Multi-start: hand x to the coordinator and wait for its outcome.
  Slot& slot = *d.slots[static_cast<std::size_t>(ctx.index)];
  std::unique_lock lock(d.mutex);
  slot.x = std::move(x);
  slot.state = Slot::State::submitted;
  d.submitted.notify_one();
  slot.answered.wait(lock, [&] { return slot.state == Slot::State::answered; });
  slot.state = Slot::State::running;
  if (slot.stop) throw nlopt::forced_stop();
  return slot.value;
}

// Runs one start's NLopt optimizer to its end (on the calling thread or on its own).
void run_start(Driver& d, StartContext& ctx, nlopt_algorithm algorithm) {
  const studies::Calibration& settings = *d.settings;
  StartState& st = d.starts[static_cast<std::size_t>(ctx.index)];
  const unsigned n = static_cast<unsigned>(settings.free.size());
  std::vector<double> u = st.u0;
  try {
    // NLopt's random-number state is per thread: seed it on the thread that optimizes.
    nlopt::srand(settings.seed);
    nlopt::opt opt(static_cast<nlopt::algorithm>(algorithm), n);
    opt.set_lower_bounds(std::vector<double>(n, 0.0));
    opt.set_upper_bounds(std::vector<double>(n, 1.0));
    opt.set_min_objective(objective_trampoline, &ctx);
    opt.set_maxeval(settings.max_evaluations);
    if (settings.max_time) opt.set_maxtime(*settings.max_time);
    if (settings.f_tolerance) opt.set_ftol_rel(*settings.f_tolerance);
    if (d.objective_noise > 0) opt.set_ftol_abs(d.objective_noise);
    if (settings.x_tolerance) opt.set_xtol_rel(*settings.x_tolerance);
    if (settings.stop_value) opt.set_stopval(*settings.stop_value);
    if (settings.population) opt.set_population(static_cast<unsigned>(*settings.population));
    // The first step of a local optimizer: a fifth of the unit box by default, so the first
    // iterates explore the declared range instead of crawling from the start.
    opt.set_initial_step(std::vector<double>(n, d.initial_step));
    if (settings.local_algorithm) {
      const nlopt_algorithm local_algorithm = nlopt_algorithm_from_string(settings.local_algorithm->c_str());
      if (static_cast<int>(local_algorithm) < 0) {
        st.error = "calibrate.local_algorithm: '" + *settings.local_algorithm + "' is not an NLopt algorithm";
        return;
      }
      nlopt::opt local(static_cast<nlopt::algorithm>(local_algorithm), n);
      local.set_xtol_rel(settings.x_tolerance.value_or(1e-4));
      local.set_ftol_rel(settings.f_tolerance.value_or(1e-8));
      opt.set_local_optimizer(local);
    }
    double f = 0;
    const nlopt::result result = opt.optimize(u, f);
    st.success = result > 0;
    st.stop_reason = nlopt_result_to_string(static_cast<nlopt_result>(result));
  } catch (const nlopt::forced_stop&) {
    st.stop_reason = st.stop_error.empty() ? "stopped" : "stopped: " + st.stop_error;
  } catch (const nlopt::roundoff_limited&) {
    st.stop_reason = "ROUNDOFF_LIMITED";
    st.success = st.best.has_value();
  } catch (const std::exception& e) {
    st.stop_reason = std::string("NLopt failed: ") + e.what();
    st.error = st.stop_reason;
  }
}

// The coordinator of a multi-start calibration: rounds of one x per live start.
void coordinate(Driver& d, std::vector<StartContext>& contexts, nlopt_algorithm algorithm) {
  const std::size_t k = d.starts.size();
  d.concurrent = true;
  for (std::size_t s = 0; s < k; ++s) d.slots.push_back(std::make_unique<Slot>());
  std::vector<std::thread> threads;
  threads.reserve(k);
  for (std::size_t s = 0; s < k; ++s) {
    threads.emplace_back([&d, &contexts, s, algorithm] {
      run_start(d, contexts[s], algorithm);
      std::lock_guard lock(d.mutex);
      d.slots[s]->state = Slot::State::finished;
      d.submitted.notify_one();
    });
  }
  bool stop_all = false;
  for (;;) {
    std::vector<std::size_t> round;
    std::vector<EvaluationRequest> batch;
    {
      std::unique_lock lock(d.mutex);
      d.submitted.wait(lock, [&] {
        for (const auto& slot : d.slots) {
          if (slot->state != Slot::State::submitted && slot->state != Slot::State::finished) return false;
        }
        return true;
      });
      for (std::size_t s = 0; s < k; ++s) {
        if (d.slots[s]->state != Slot::State::submitted) continue;
        round.push_back(s);
        batch.push_back({d.slots[s]->x, d.iteration++, static_cast<int>(s), studies::Fidelity::expensive,
                         EvaluationRole::optimisation});
      }
    }
    if (round.empty()) break;
    std::vector<EvaluationOutcome> outcomes;
    try {
      outcomes = d.objective->evaluate_batch(batch);
    } catch (const std::exception& e) {
      outcomes.assign(batch.size(), failed_outcome(std::string("objective threw: ") + e.what()));
    }
    if (outcomes.size() != batch.size()) {
      outcomes.assign(batch.size(), failed_outcome("the objective returned " + std::to_string(outcomes.size()) +
                                                   " outcomes for " + std::to_string(batch.size()) + " requests"));
      for (auto& o : outcomes) o.stop = true;
    }
    std::vector<double> values(round.size(), 0.0);
    try {
      for (std::size_t i = 0; i < round.size(); ++i) {
        bool stop = false;
        values[i] = d.account(d.starts[round[i]], batch[i].iteration, batch[i].x, outcomes[i], &stop);
        if (stop && !stop_all) {
          stop_all = true;
          for (auto& st : d.starts) {
            if (!st.stop_requested) st.stop_error = outcomes[i].error;
          }
        }
      }
    } catch (const std::exception& e) {
      // The progress callback failed: stop every start rather than leave threads waiting.
      stop_all = true;
      for (auto& st : d.starts) st.stop_error = std::string("progress report failed: ") + e.what();
    }
    std::lock_guard lock(d.mutex);
    for (std::size_t i = 0; i < round.size(); ++i) {
      Slot& slot = *d.slots[round[i]];
      slot.value = values[i];
      slot.stop = stop_all;
      slot.state = Slot::State::answered;
      slot.answered.notify_one();
    }
  }
  for (auto& t : threads) t.join();
}

}  // namespace

std::vector<std::vector<double>> start_points(const studies::Calibration& settings) {
  const std::size_t n = settings.free.size();
  const std::size_t k = static_cast<std::size_t>(std::max(1, settings.starts));
  std::vector<std::vector<double>> points;
  std::vector<double> u0(n);
  for (std::size_t i = 0; i < n; ++i) u0[i] = to_scaled(settings.free[i], settings.free[i].start);
  points.push_back(std::move(u0));
  if (k > 1) {
    const auto sobol = studies::sobol_points(k, n, /*scramble=*/true, settings.seed);
    for (std::size_t s = 1; s < k; ++s) points.push_back(sobol[s]);
  }
  return points;
}

CalibrationSummary run_calibration(const studies::Calibration& settings, Objective& objective,
                                   const std::function<void(const IterationReport&)>& on_iteration,
                                   double initial_step) {
  CalibrationSummary summary;
  const nlopt_algorithm algorithm = nlopt_algorithm_from_string(settings.algorithm.c_str());
  if (static_cast<int>(algorithm) < 0) {
    summary.error = "calibrate.algorithm: '" + settings.algorithm + "' is not an NLopt algorithm of this build";
    return summary;
  }
  if (settings.starts > 1 && settings.free.size() > studies::kSobolMaxDimensions) {
    summary.error = "calibrate.starts: more than one start needs at most " +
                    std::to_string(studies::kSobolMaxDimensions) + " free parameters";
    return summary;
  }
  Driver d;
  d.initial_step = initial_step > 0 ? std::min(initial_step, 0.5) : 0.2;
  d.settings = &settings;
  d.objective = &objective;
  d.on_iteration = &on_iteration;
  const auto points = start_points(settings);
  std::vector<StartContext> contexts;
  for (std::size_t s = 0; s < points.size(); ++s) {
    StartState st;
    st.index = static_cast<int>(s);
    st.u0 = points[s];
    d.starts.push_back(std::move(st));
    contexts.push_back({&d, static_cast<int>(s)});
  }
  // The noise replicates first, as one batch of start 0's evaluations (iterations 0 .. R-1),
  // so that the optimizer's stop can use their spread; a rerun replays them from the cache.
  bool stopped_early = false;
  if (settings.noise && settings.noise->replicates > 1) {
    std::vector<EvaluationRequest> batch;
    for (int k = 0; k < settings.noise->replicates; ++k) {
      batch.push_back({noise_replicate_point(settings, d.starts[0].u0, k), d.iteration++, 0,
                       studies::Fidelity::expensive, EvaluationRole::noise});
    }
    std::vector<EvaluationOutcome> outcomes;
    try {
      outcomes = objective.evaluate_batch(batch);
    } catch (const std::exception& e) {
      outcomes.assign(batch.size(), failed_outcome(std::string("objective threw: ") + e.what()));
    }
    if (outcomes.size() != batch.size()) outcomes.assign(batch.size(), failed_outcome("the objective lost the replicates"));
    std::vector<std::vector<double>> simulated;
    std::vector<double> objectives;
    for (std::size_t k = 0; k < batch.size(); ++k) {
      bool stop = false;
      d.account(d.starts[0], batch[k].iteration, batch[k].x, outcomes[k], &stop, EvaluationRole::noise);
      stopped_early = stopped_early || stop;
      simulated.push_back(outcomes[k].simulated);
      objectives.push_back(outcomes[k].objective.value_or(std::nan("")));
    }
    const NoiseSummary noise = summarize_noise(simulated, objectives);
    summary.noise_replicates = noise.replicates;
    summary.target_noise = noise.target_noise;
    summary.objective_noise = noise.objective_noise;
    summary.noise_floor = noise_floor(settings, noise);  // the stop's threshold
    d.objective_noise = summary.noise_floor;
    if (stopped_early) {
      for (auto& st : d.starts) st.stop_reason = "stopped" + (outcomes.front().error.empty() ? "" : ": " + outcomes.front().error);
    }
  }
  if (!stopped_early) {
    if (d.starts.size() == 1) {
      run_start(d, contexts[0], algorithm);
    } else {
      coordinate(d, contexts, algorithm);
    }
  }

  summary.evaluations = d.iteration;
  summary.simulations = d.simulations;
  summary.best_objective = d.best;
  bool all_errors = true;
  for (const StartState& st : d.starts) {
    StartSummary s;
    s.start = st.index;
    if (st.index == 0) {
      for (const auto& p : settings.free) s.initial_x.push_back(p.start);  // exactly as declared
    } else {
      s.initial_x = to_declared(settings, static_cast<unsigned>(st.u0.size()), st.u0.data());
    }
    s.best_objective = st.best;
    s.best_x = st.best ? st.best_x : s.initial_x;
    s.evaluations = st.evaluations;
    s.stop_reason = st.stop_reason;
    s.success = st.success;
    summary.success = summary.success || st.success;
    if (st.error.empty()) all_errors = false;
    summary.starts.push_back(std::move(s));
  }
  if (all_errors) summary.error = d.starts.front().error;
  // One reason for the whole: a stop of any start (they all stop together), else the common
  // reason, else each start's.
  std::string stopped, each;
  bool same = true;
  for (const StartSummary& s : summary.starts) {
    if (stopped.empty() && s.stop_reason.rfind("stopped", 0) == 0) stopped = s.stop_reason;
    if (s.stop_reason != summary.starts.front().stop_reason) same = false;
    each += (each.empty() ? "" : "; ") + ("start " + std::to_string(s.start) + ": " + s.stop_reason);
  }
  summary.stop_reason = !stopped.empty() ? stopped : (same ? summary.starts.front().stop_reason : each);
  if (d.best) {
    summary.best_x = d.best_x;
  } else {
    for (const auto& p : settings.free) summary.best_x.push_back(p.start);
  }
  return summary;
}

}  // namespace demcal::runner
