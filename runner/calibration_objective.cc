#include "runner/calibration_objective.h"

#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>
#include <ostream>

#include "runner/point_translation.h"
#include "studies/expansion.h"
#include "studies/point.h"

namespace demcal::runner {

StoreObjective::StoreObjective(db::Store& store, Executor& executor, const solver::ScenarioRegistry& registry,
                               const studies::Study& study, std::int64_t study_id, std::int64_t calibration_id,
                               RunOptions run_options, std::ostream& progress)
    : store_(store),
      executor_(executor),
      registry_(registry),
      study_(study),
      study_id_(study_id),
      calibration_id_(calibration_id),
      run_options_(std::move(run_options)),
      progress_(progress) {
  run_options_.study_id = study_id;
  run_options_.keep_waiting = false;
  if (auto history = store_.calibration_history(calibration_id)) {
    for (const auto& e : *history) stored_iterations_.insert(e.iteration);
  }
  if (auto points = store_.points_of(study_id)) {
    for (const auto& p : *points) next_idx_ = std::max(next_idx_, p.idx + 1);
  }
}

std::optional<std::int64_t> StoreObjective::point_for(const std::string& scenario, const std::string& parameters_json,
                                                      const std::string& config_hash, bool* must_run,
                                                      std::string* error) {
  *must_run = false;
  if (run_options_.use_cache) {
    auto cached = store_.find_cached(config_hash);
    if (!cached) {
      *error = cached.error().message;
      return std::nullopt;
    }
    if (cached->has_value()) return (*cached)->id;
  }
  // A point of this study with the same configuration that has not run yet (a calibration
  // killed mid-evaluation): run that one rather than a copy.
  if (auto points = store_.points_of(study_id_)) {
    for (const auto& p : *points) {
      if (p.config_hash == config_hash &&
          (p.state == db::PointState::queued || p.state == db::PointState::running)) {
        *must_run = true;
        return p.id;
      }
    }
  }
  auto ids = store_.add_points(study_id_, {{next_idx_++, parameters_json, config_hash, scenario, ""}});
  if (!ids) {
    *error = ids.error().message;
    return std::nullopt;
  }
  *must_run = true;
  return ids->at(0);
}

EvaluationOutcome StoreObjective::evaluate(const std::vector<double>& x, std::int64_t iteration) {
  return evaluate_batch({{x, iteration, 0, studies::Fidelity::expensive, EvaluationRole::optimisation}}).at(0);
}

std::vector<EvaluationOutcome> StoreObjective::evaluate_batch(const std::vector<EvaluationRequest>& batch) {
  const auto& calibrate = *study_.calibrate;
  struct Pending {
    std::vector<studies::Experiment> experiments;
    std::vector<std::int64_t> experiment_points;  // 0: refused, no point
  };
  std::vector<EvaluationOutcome> outcomes(batch.size());
  std::vector<Pending> pending(batch.size());
  std::set<std::int64_t> to_run;  // the points this batch must run, each counted once
  bool stop = false;
  std::string stop_error;

  // 1. The points of every request (cache, queued, or new).
  for (std::size_t b = 0; b < batch.size() && !stop; ++b) {
    EvaluationOutcome& outcome = outcomes[b];
    Pending& p = pending[b];
    p.experiments = studies::calibration_experiments(study_, batch[b].x, batch[b].fidelity);
    outcome.simulated.assign(calibrate.targets.size(), std::numeric_limits<double>::quiet_NaN());
    outcome.residuals.assign(calibrate.targets.size(), std::numeric_limits<double>::quiet_NaN());
    for (const studies::Experiment& e : p.experiments) {
      const solver::ScenarioEntry* entry = registry_.find(e.point.scenario);
      if (entry == nullptr) {
        stop = true;
        stop_error = "unknown scenario '" + e.point.scenario + "'";
        break;
      }
      const auto scenario = entry->factory();
      auto resolved = resolve_point(*scenario, e.point);
      if (!resolved.ok()) {
        outcome.error = resolved.error().message;  // a refused parameter set: a failed evaluation
        p.experiment_points.push_back(0);
        continue;
      }
      const StoredParameters stored =
          stored_parameters(*entry, e.point.scenario, resolved.value());
      bool must_run = false;
      std::string error;
      auto id = point_for(e.point.scenario, stored.parameters_json, stored.config_hash, &must_run, &error);
      if (!id) {
        stop = true;  // the store failed: nothing sensible to do but stop
        stop_error = error;
        break;
      }
      // A point another request of this batch already claimed runs once; the first claims it.
      if (must_run && to_run.insert(*id).second) ++outcome.simulations;
      p.experiment_points.push_back(*id);
      outcome.point_ids.push_back(*id);
    }
  }
  auto stop_all = [&](const std::string& error) {
    for (auto& o : outcomes) {
      o.objective.reset();
      o.error = error;
      o.stop = true;
    }
    return outcomes;
  };
  if (stop) return stop_all(stop_error);

  // 2. One run_queue for all of them: they run in parallel on the executor.
  if (!to_run.empty()) {
    const RunSummary summary = run_queue(store_, executor_, registry_, run_options_, progress_);
    // Solver runs beyond the batch's own points (a resumed calibration's leftovers) are
    // counted with the first request.
    const std::int64_t ran = summary.done + summary.failed;
    const auto claimed = static_cast<std::int64_t>(to_run.size());
    if (ran != claimed) outcomes.front().simulations += ran - claimed;
    if (!summary.fatal_error.empty() || summary.interrupted) {
      return stop_all(summary.fatal_error.empty() ? "interrupted" : summary.fatal_error);
    }
  }

  // 3. Each request's objective from its points' results, and its stored row.
  for (std::size_t b = 0; b < batch.size(); ++b) {
    EvaluationOutcome& outcome = outcomes[b];
    const Pending& p = pending[b];
    double objective = 0;
    bool failed = false;
    // Each target's expression reads one value per ref, from the experiments that measure it.
    std::vector<std::vector<double>> read(calibrate.targets.size());
    for (std::size_t t = 0; t < calibrate.targets.size(); ++t) {
      read[t].assign(calibrate.targets[t].expression.refs().size(), std::numeric_limits<double>::quiet_NaN());
    }
    for (std::size_t k = 0; k < p.experiments.size(); ++k) {
      const std::int64_t id = p.experiment_points[k];
      if (id == 0) {
        failed = true;
        continue;
      }
      auto detail = store_.show_point(id);
      if (!detail || detail->point.state != db::PointState::done) {
        failed = true;
        if (detail && outcome.error.empty()) outcome.error = "point " + std::to_string(id) + ": " + detail->point.error;
        continue;
      }
      for (const studies::TargetRead& r : p.experiments[k].reads) {
        const std::string& result = calibrate.targets[r.target].expression.refs()[r.ref].result;
        bool found = false;
        for (const auto& stored : detail->results) {
          if (stored.name != result) continue;
          found = true;
          read[r.target][r.ref] = stored.value;
        }
        if (!found) {
          failed = true;
          outcome.error = "point " + std::to_string(id) + " has no result '" + result + "'";
        }
      }
    }
    for (std::size_t t = 0; t < calibrate.targets.size(); ++t) {
      const studies::Target& target = calibrate.targets[t];
      const double simulated = target.expression.evaluate(read[t]);
      if (!std::isfinite(simulated)) {
        if (!failed && outcome.error.empty()) outcome.error = "target " + target.quantity + " is not finite (a division by zero?)";
        failed = true;
        continue;
      }
      outcome.simulated[t] = simulated;
      outcome.residuals[t] = simulated - target.value;
      objective += target.residual_weight() * outcome.residuals[t] * outcome.residuals[t];
    }
    if (!failed && std::isfinite(objective)) outcome.objective = objective;

    const std::int64_t iteration = batch[b].iteration;
    if (!stored_iterations_.contains(iteration)) {
      db::EvaluationRow row;
      row.calibration_id = calibration_id_;
      row.iteration = iteration;
      row.start = batch[b].start;
      row.fidelity = std::string(to_string(batch[b].fidelity));
      row.role = std::string(to_string(batch[b].role));
      nlohmann::json params = nlohmann::json::object();
      for (std::size_t i = 0; i < batch[b].x.size(); ++i) params[calibrate.free[i].name] = batch[b].x[i];
      row.parameters_json = params.dump();
      row.objective = outcome.objective;
      nlohmann::json residuals = nlohmann::json::array();
      for (std::size_t t = 0; t < calibrate.targets.size(); ++t) {
        const bool ok = std::isfinite(outcome.simulated[t]);
        residuals.push_back({{"quantity", calibrate.targets[t].quantity},
                             {"measured", calibrate.targets[t].value},
                             {"simulated", ok ? nlohmann::json(outcome.simulated[t]) : nlohmann::json(nullptr)},
                             {"residual", ok ? nlohmann::json(outcome.residuals[t]) : nlohmann::json(nullptr)}});
      }
      row.residuals_json = residuals.dump();
      row.point_ids = outcome.point_ids;
      if (auto s = store_.add_evaluation(row); !s) return stop_all(s.error().message);
      stored_iterations_.insert(iteration);
    }
  }
  return outcomes;
}

}  // namespace demcal::runner
