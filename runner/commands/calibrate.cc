// demcal calibrate STUDY.json | --rerun ID [--set key=value]... [--fresh] | --resume ID
// demcal calibrations
// demcal calibration ID [--format table|csv|json]
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>

#include "runner/calibration_analysis.h"
#include "runner/calibration_driver.h"
#include "runner/calibration_noise.h"
#include "runner/calibration_objective.h"
#include "runner/calibration_sensitivity.h"
#include "runner/calibration_space_mapping.h"
#include "runner/calibration_uncertainty.h"
#include "runner/command_support.h"
#include "runner/commands/commands.h"
#include "runner/exit_status.h"
#include "runner/mpi_backend.h"
#include "runner/parallelism.h"
#include "runner/plot_data.h"
#include "runner/process_pool.h"
#include "runner/scenario_catalog.h"
#include "runner/study_submission.h"
#include "studies/expansion.h"
#include "studies/point.h"
#include "studies/study_canonical.h"
#include "studies/study_parser.h"

namespace demcal::runner {
namespace {

std::string format_eta(double s) {
  char buf[32];
  if (s < 90) std::snprintf(buf, sizeof buf, "%.0f s", s);
  else if (s < 5400) std::snprintf(buf, sizeof buf, "%.0f min", s / 60);
  else std::snprintf(buf, sizeof buf, "%.1f h", s / 3600);
  return buf;
}

struct CalibrateOptions {
  std::string file, db, format;
  std::int64_t rerun = 0, resume = 0;
  std::vector<std::string> sets;
  bool fresh = false;
  bool dry_run = false;
  int jobs = 0;
  bool mpi = false;
  double mpi_timeout_s = 60.0;
};

std::string read_text(const std::string& path, bool* ok) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  *ok = static_cast<bool>(in) || in.eof();
  return s.str();
}

// --set key=value edits the calibrate block of the stored study text (value parsed as JSON
// when it is JSON, else taken as a string), and the study is validated again.
bool apply_sets(std::string* text, const std::vector<std::string>& sets, std::string* error) {
  nlohmann::json j = nlohmann::json::parse(*text, nullptr, false);
  if (!j.is_object() || !j.contains("calibrate")) {
    *error = "the stored study has no calibrate block";
    return false;
  }
  for (const std::string& s : sets) {
    const auto eq = s.find('=');
    if (eq == std::string::npos || eq == 0) {
      *error = "--set '" + s + "': expected key=value (e.g. algorithm=LN_SBPLX)";
      return false;
    }
    const std::string key = s.substr(0, eq), value = s.substr(eq + 1);
    nlohmann::json v = nlohmann::json::parse(value, nullptr, false);
    j["calibrate"][key] = v.is_discarded() ? nlohmann::json(value) : v;
  }
  *text = j.dump(2);
  return true;
}

nlohmann::json params_json(const studies::Calibration& c, const std::vector<double>& x) {
  nlohmann::json j = nlohmann::json::object();
  for (std::size_t i = 0; i < c.free.size() && i < x.size(); ++i) j[c.free[i].name] = x[i];
  return j;
}

// A multi-fidelity calibration's space mapping as stored (calibrations.space_mapping): the
// coarse optimum, the last Broyden matrix (scaled variables) and the cheap model's
// parameters that reproduce the best expensive run.
nlohmann::json space_mapping_json(const studies::Calibration& c, const SpaceMappingReport& m) {
  nlohmann::json steps = nlohmann::json::array();
  for (const SpaceMappingStep& s : m.steps) {
    steps.push_back({{"evaluation", s.iteration + 1},
                     {"x", params_json(c, s.x)},
                     {"objective", s.objective ? nlohmann::json(*s.objective) : nlohmann::json()},
                     {"extracted", s.extracted.empty() ? nlohmann::json() : params_json(c, s.extracted)},
                     {"mismatch", std::isfinite(s.mismatch) ? nlohmann::json(s.mismatch) : nlohmann::json()},
                     {"phase", s.direct ? "direct" : "mapping"}});
  }
  return {{"coarse_optimum", params_json(c, m.coarse_optimum)},
          {"broyden", m.broyden},
          {"extracted_at_best", m.extracted_at_best.empty() ? nlohmann::json() : params_json(c, m.extracted_at_best)},
          {"direct_from_evaluation",
           m.direct_from_iteration >= 0 ? nlohmann::json(m.direct_from_iteration + 1) : nlohmann::json()},
          {"direct_steps", m.direct_steps},
          {"expensive_jacobian", m.expensive_jacobian},
          {"steps", steps}};
}

// The fidelity counts of a stored history: evaluations per fidelity and per role.
nlohmann::json fidelity_counts(const std::vector<db::EvaluationRow>& history) {
  nlohmann::json counts = {{"cheap", {{"evaluations", 0}}}, {"expensive", {{"evaluations", 0}}}};
  for (const auto& e : history) {
    auto& f = counts[e.fidelity == "cheap" ? "cheap" : "expensive"];
    f["evaluations"] = f["evaluations"].get<int>() + 1;
    f[e.role] = f.value(e.role, 0) + 1;
  }
  return counts;
}


nlohmann::json targets_json(const studies::Calibration& c, const std::vector<double>& best_simulated,
                            const NoiseSummary& noise) {
  nlohmann::json targets = nlohmann::json::array();
  for (std::size_t t = 0; t < c.targets.size(); ++t) {
    const auto& target = c.targets[t];
    const bool ok = t < best_simulated.size() && std::isfinite(best_simulated[t]);
    targets.push_back({{"quantity", target.quantity},
                       {"unit", target.unit},
                       {"measured", target.value},
                       {"sigma", target.sigma ? nlohmann::json(*target.sigma) : nlohmann::json()},
                       {"replicates", target.replicates.size()},
                       {"simulated", ok ? nlohmann::json(best_simulated[t]) : nlohmann::json()},
                       {"simulation_noise", t < noise.target_noise.size() && std::isfinite(noise.target_noise[t])
                                                ? nlohmann::json(noise.target_noise[t])
                                                : nlohmann::json()}});
  }
  return targets;
}

nlohmann::json uncertainty_json(const studies::Calibration& c, const ParameterUncertainty& u) {
  if (!u.available) return {{"available", false}, {"reason", u.reason}};
  nlohmann::json sigma = nlohmann::json::object();
  for (std::size_t i = 0; i < c.free.size(); ++i) sigma[c.free[i].name] = u.sigma[i];
  return {{"available", true}, {"sigma", sigma}, {"correlation", u.correlation},
          {"parameters", [&] {
             nlohmann::json names = nlohmann::json::array();
             for (const auto& f : c.free) names.push_back(f.name);
             return names;
           }()}};
}

// "  quantity: simulated X unit, measured Y +- s unit (n replicates), k sigma off", per target.
std::string targets_text(const studies::Calibration& c, const std::vector<double>& best_simulated,
                         const NoiseSummary& noise) {
  std::string out;
  for (std::size_t t = 0; t < c.targets.size(); ++t) {
    const auto& target = c.targets[t];
    const double sim = t < best_simulated.size() ? best_simulated[t] : std::nan("");
    // The unit once, after the pair; the sigma beside the measurement, so that "within 1
    // sigma" can be read off; replicates say how many they combine.
    const std::string unit = target.unit.empty() ? "" : " " + target.unit;
    out += "  " + target.quantity + ": simulated " + number_text(sim, Digits::shown) + unit + ", measured " +
           number_text(target.value, Digits::shown) +
           (target.sigma ? " +- " + number_text(*target.sigma, Digits::shown) : std::string()) + unit +
           (target.replicates.empty() ? std::string() : " (" + std::to_string(target.replicates.size()) + " replicates)") +
           (target.sigma && std::isfinite(sim)
                ? ", " + number_text(std::abs(sim - target.value) / *target.sigma, Digits::shown) + " sigma off"
                : std::string()) +
           (t < noise.target_noise.size() && std::isfinite(noise.target_noise[t])
                ? "; simulation noise " + number_text(noise.target_noise[t], Digits::shown) + unit
                : std::string()) +
           "\n";
  }
  return out;
}

// calibrate --dry-run: the validation a run would do before it stores anything (the study,
// the box's corners on every fidelity), then the experiments of one evaluation at the start
// on each fidelity; nothing is written and no database is opened.
int dry_run_calibrate(const CalibrateOptions& o, const solver::ScenarioRegistry& registry, const studies::Catalog& catalog) {
  if (o.file.empty() || o.rerun > 0 || o.resume > 0) {
    std::cerr << "demcal: calibrate --dry-run needs a STUDY file (not --rerun or --resume)\n";
    return kExitUsage;
  }
  bool ok = false;
  const std::string text = read_text(o.file, &ok);
  if (!ok) {
    std::cerr << "demcal: " << o.file << ": cannot read the file\n";
    return kExitUsage;
  }
  auto parsed = studies::parse_study(text, o.file, catalog);
  if (!parsed) {
    std::cerr << "demcal: " << parsed.error().message() << "\n";
    return kExitUsage;
  }
  if (!parsed->calibrate) {
    std::cerr << "demcal: " << o.file << ": calibrate: the study has no calibrate block (use 'demcal submit')\n";
    return kExitUsage;
  }
  if (const auto refused = check_calibration_box(*parsed, o.file, registry)) {
    std::cerr << "demcal: " << refused->message << "\n";
    return kExitUsage;
  }
  const studies::Calibration& c = *parsed->calibrate;
  std::vector<double> start;
  for (const auto& f : c.free) start.push_back(f.start);
  std::vector<studies::Fidelity> fidelities{studies::Fidelity::expensive};
  if (c.cheap_fidelity) fidelities.push_back(studies::Fidelity::cheap);
  std::cout << o.file << ": a valid calibration of " << c.free.size() << " parameter(s) against " << c.targets.size()
            << " target(s)" << (c.cheap_fidelity ? ", on two fidelities" : "") << "; one evaluation at the start runs:\n";
  for (const studies::Fidelity fidelity : fidelities) {
    for (const studies::Experiment& e : studies::calibration_experiments(*parsed, start, fidelity)) {
      std::cout << "  " << to_string(fidelity) << ": " << e.point.scenario
                << (e.point.preset ? " (preset " + *e.point.preset + ")" : std::string()) << " "
                << studies::canonical_json(e.point.parameters) << "\n";
    }
  }
  return kExitOk;
}

// `cluster`: the MPI worker ranks (rank 0 runs this), or nullptr for a local process pool.
int run_calibrate(const CalibrateOptions& o, MpiCluster* cluster) {
  const auto& registry = solver::ScenarioRegistry::builtin();
  const studies::Catalog catalog = catalog_from_registry(registry);
  const std::string db_path = resolve_db_path(o.db);
  const bool from_store = o.rerun > 0 || o.resume > 0;
  if (!from_store && o.file.empty()) {
    std::cerr << "demcal: calibrate needs a STUDY file, --rerun ID or --resume ID\n";
    return kExitUsage;
  }
  if (o.dry_run) return dry_run_calibrate(o, registry, catalog);
  auto store = open_store_or_report(db_path, /*must_exist=*/from_store);
  if (!store) return kExitUsage;

  std::string text, file = o.file;
  std::int64_t study_id = 0, calibration_id = 0;
  if (from_store) {
    auto previous = store->calibration(o.rerun > 0 ? o.rerun : o.resume);
    if (!previous) {
      std::cerr << "demcal: " << previous.error().message << "\n";
      return kExitUsage;
    }
    auto study_row = store->study(previous->study_id);
    if (!study_row) {
      std::cerr << "demcal: " << study_row.error().message << "\n";
      return kExitUsage;
    }
    study_id = study_row->id;
    text = o.resume > 0 && !previous->settings_json.empty() ? previous->settings_json : study_row->submitted_text;
    file = study_row->file_name;
    if (o.resume > 0) calibration_id = previous->id;
    std::string error;
    if (!o.sets.empty() && !apply_sets(&text, o.sets, &error)) {
      std::cerr << "demcal: " << error << "\n";
      return kExitUsage;
    }
  } else {
    bool ok = false;
    text = read_text(file, &ok);
    if (!ok) {
      std::cerr << "demcal: " << file << ": cannot read the file\n";
      return kExitUsage;
    }
  }
  auto parsed = studies::parse_study(text, file, catalog);
  if (!parsed) {
    std::cerr << "demcal: " << parsed.error().message() << "\n";
    return kExitUsage;
  }
  const studies::Study& study = *parsed;
  if (!study.calibrate) {
    std::cerr << "demcal: " << file << ": calibrate: the study has no calibrate block (use 'demcal submit')\n";
    return kExitUsage;
  }
  const studies::Calibration& c = *study.calibrate;
  if (const auto refused = check_calibration_box(study, file, registry)) {
    std::cerr << "demcal: " << refused->message << "\n";
    return kExitUsage;
  }
  if (study_id == 0) {
    db::StudyRow row;
    row.name = study.name;
    row.scenario = study.scenario;
    row.file_name = file;
    row.submitted_text = text;
    row.canonical_json = studies::canonical_json(study);
    row.kind = db::StudyKind::calibration;
    row.submitted_by = current_user();
    row.host = db::WorkerId::current().host;
    auto receipt = store->submit_study(row, {});
    if (!receipt) {
      std::cerr << "demcal: " << receipt.error().message << "\n";
      return kExitUsage;
    }
    study_id = receipt->study_id;
  }
  if (calibration_id == 0) {
    db::CalibrationRow row;
    row.study_id = study_id;
    row.algorithm = c.algorithm;
    row.settings_json = text;
    row.seed = static_cast<std::int64_t>(c.seed);
    auto id = store->create_calibration(row);
    if (!id) {
      std::cerr << "demcal: " << id.error().message << "\n";
      return kExitUsage;
    }
    calibration_id = *id;
  }
  const bool json = o.format == "json";
  std::ostream& log = std::cerr;
  if (const std::string w = identifiability_warning(c); !w.empty()) log << w << "\n";
  log << "calibration " << calibration_id << " (study " << study_id << "): " << c.algorithm << " on";
  for (const auto& p : c.free) log << " " << p.name;
  if (c.cheap_fidelity) {
    log << ": multi-fidelity ("
        << (c.cheap_fidelity->correction == studies::CheapFidelity::Correction::direct
                ? "direct correction: Gauss-Newton on the expensive runs with the cheap slopes"
                : "aggressive space mapping")
        << "): the search on the cheap model (";
    std::string cheap;
    if (c.cheap_fidelity->preset) cheap = "preset " + *c.cheap_fidelity->preset;
    for (const auto& [name, v] : c.cheap_fidelity->parameters) {
      cheap += (cheap.empty() ? "" : ", ") + name + " = " +
               (std::holds_alternative<double>(v) ? number_text(std::get<double>(v), Digits::shown) : std::get<std::string>(v));
    }
    log << cheap << "), at most " << c.max_evaluations << " evaluations per cheap phase, then at most "
        << c.max_expensive_evaluations << " expensive evaluations\n";
  } else if (c.starts > 1) {
    log << ", " << c.starts << " starts run together, at most " << c.max_evaluations << " evaluations each\n";
  } else {
    log << ", at most " << c.max_evaluations << " evaluations"
        << (c.noise ? " after " + std::to_string(c.noise->replicates) + " noise replicates" : std::string()) << "\n";
  }

  // The experiments of an evaluation run at once, one solver thread each (as before MPI), on
  // the worker ranks or in a local pool of at most the cores available.
  std::unique_ptr<ProcessPool> local_pool;
  Executor* executor = nullptr;
  if (cluster != nullptr) {
    executor = &cluster->executor(0);
    log << "mpi: " << cluster->worker_ranks() << " worker rank(s)\n" << cluster->describe();
  } else {
    const Split split = choose_split(available_cores(), 0, o.jobs, 1);
    if (!split.note.empty()) log << "note: " << split.note << "\n";
    local_pool = std::make_unique<ProcessPool>(registry, split.jobs);
    executor = local_pool.get();
  }
  RunOptions run_options;
  run_options.use_cache = !o.fresh;
  run_options.progress_interval_s = 1e9;  // the calibration prints its own line per iteration
  install_stop_handlers();
  std::ostringstream runner_log;
  StoreObjective objective(*store, *executor, registry, study, study_id, calibration_id, run_options, log);
  // Progress: evaluation k of max, objective, best so far, the mean wall time of the
  // evaluations that ran simulations (cache replays take none) and the ETA to max_evaluations
  // (an upper bound: the stopping criteria may end it earlier).
  const auto started = std::chrono::steady_clock::now();
  auto last_evaluation = started;
  double simulated_seconds = 0;
  std::int64_t simulated_evaluations = 0;
  // A multi-fidelity calibration's lines say the phase and the fidelity, and count the
  // expensive runs against their budget (the cheap phases stop on their own criteria).
  std::int64_t expensive_seen = 0;
  auto multi_fidelity_line = [&](const IterationReport& r) {
    char line[320];
    const bool expensive = r.fidelity == studies::Fidelity::expensive;
    if (expensive) ++expensive_seen;
    const std::string phase =
        expensive ? "expensive " + std::to_string(expensive_seen) + " of " + std::to_string(c.max_expensive_evaluations)
                  : std::string("cheap, ") + std::string(to_string(r.role));
    std::snprintf(line, sizeof line, "  evaluation %3lld [%s]: %s %-12.6g", static_cast<long long>(r.iteration + 1),
                  phase.c_str(),
                  r.objective_label != nullptr                ? r.objective_label
                  : r.role == EvaluationRole::extraction ? "misfit to the expensive run"
                                                          : "objective",
                  r.objective);
    log << line;
    if (expensive) log << " best expensive " << number_text(r.best_objective, Digits::shown);
    log << (r.failed ? " (failed: " + r.outcome->error + ")" : "") << " at";
    for (std::size_t i = 0; i < r.x.size(); ++i)
      log << " " << c.free[i].name << "=" << number_text(r.x[i], Digits::shown);
    if (r.outcome->simulations == 0 && !r.failed) log << " [cache]";
    log << "\n";
    if (expensive && !r.failed && r.objective <= r.best_objective) {
      (void)store->update_calibration_best(calibration_id, params_json(c, r.x).dump(), r.objective);
    }
  };
  MultiFidelitySummary multi;
  const auto progress = [&](const IterationReport& r) {
    if (c.cheap_fidelity) {
      multi_fidelity_line(r);
      return;
    }
    const auto now = std::chrono::steady_clock::now();
    if (r.outcome->simulations > 0) {
      simulated_seconds += std::chrono::duration<double>(now - last_evaluation).count();
      ++simulated_evaluations;
    }
    last_evaluation = now;
    const double per_evaluation =
        simulated_evaluations > 0 ? simulated_seconds / static_cast<double>(simulated_evaluations) : 0.0;
    const std::int64_t k = r.iteration + 1;  // iterations count from 0
    // The noise replicates run before the optimizer and outside its max_evaluations.
    const std::int64_t budget =
        static_cast<std::int64_t>(c.max_evaluations) * c.starts + (c.noise ? c.noise->replicates : 0);
    // With several starts, per_evaluation is a round's wall time shared by its evaluations.
    const auto left = std::max<std::int64_t>(0, budget - k);
    char line[320];
    std::snprintf(line, sizeof line, "  evaluation %3lld of %lld: objective %-12.6g best %-12.6g %5.1f s/evaluation, ETA <= %s,",
                  static_cast<long long>(k), static_cast<long long>(budget), r.objective,
                  r.best_objective, per_evaluation,
                  per_evaluation > 0 ? format_eta(per_evaluation * static_cast<double>(left)).c_str() : "?");
    if (c.starts > 1) log << "  start " << r.start << ":";
    log << line << (r.failed ? " (failed: " + r.outcome->error + ")" : "") << " at";
    for (std::size_t i = 0; i < r.x.size(); ++i)
      log << " " << c.free[i].name << "=" << number_text(r.x[i], Digits::shown);
    if (r.outcome->simulations == 0 && !r.failed) log << " [cache]";
    log << "\n";
    if (!r.failed && r.objective <= r.best_objective) {
      (void)store->update_calibration_best(calibration_id, params_json(c, r.x).dump(), r.objective);
    }
  };
  if (c.cheap_fidelity) multi = run_space_mapping(c, objective, progress);
  const CalibrationSummary summary = c.cheap_fidelity ? multi.summary : run_calibration(c, objective, progress);
  const std::string mapping_text = c.cheap_fidelity ? space_mapping_json(c, multi.mapping).dump() : "";
  if (c.cheap_fidelity) (void)store->set_calibration_space_mapping(calibration_id, mapping_text);
  if (!summary.error.empty() && !summary.best_objective) {
    std::cerr << "demcal: " << summary.error << "\n";
    (void)store->finish_calibration(calibration_id, db::CalibrationState::failed, "", std::nullopt, summary.error);
    return kExitUsage;
  }
  const bool stopped = summary.stop_reason.rfind("stopped", 0) == 0;
  const auto state = stopped ? db::CalibrationState::stopped
                             : (summary.best_objective ? db::CalibrationState::done : db::CalibrationState::failed);
  (void)store->finish_calibration(calibration_id, state, params_json(c, summary.best_x).dump(), summary.best_objective,
                                  summary.stop_reason);

  // The simulated values at the best point, the sensitivities and the uncertainty, from the
  // stored history.
  StoredAnalysis analysis;
  if (auto history = store->calibration_history(calibration_id)) {
    analysis = analyse_history(c, *history, summary.best_x, mapping_text);
  } else {
    analysis = analyse_history(c, {}, summary.best_x, mapping_text);
  }
  const SpaceMappingReport& m = multi.mapping;
  const nlohmann::json fidelities =
      c.cheap_fidelity
          ? nlohmann::json{{"cheap", {{"evaluations", m.cheap_evaluations}, {"simulations", m.cheap_simulations},
                                      {"coarse", m.coarse_evaluations}, {"extraction", m.extraction_evaluations},
                                      {"noise", m.noise_evaluations}}},
                           {"expensive", {{"evaluations", m.expensive_evaluations}, {"simulations", m.expensive_simulations}}}}
          : nlohmann::json();
  const std::vector<double>& best_simulated = analysis.best_simulated;
  const Sensitivity& sensitivity = analysis.sensitivity;
  nlohmann::json starts_json = nlohmann::json::array();
  for (const StartSummary& s : summary.starts) {
    starts_json.push_back({{"start", s.start},
                           {"initial", params_json(c, s.initial_x)},
                           {"best", params_json(c, s.best_x)},
                           {"objective", s.best_objective ? nlohmann::json(*s.best_objective) : nlohmann::json()},
                           {"evaluations", s.evaluations},
                           {"stop", s.stop_reason}});
  }
  if (json) {
    nlohmann::json results = nlohmann::json::object();
    for (std::size_t t = 0; t < c.targets.size(); ++t) {
      results[c.targets[t].quantity] = std::isfinite(best_simulated[t]) ? nlohmann::json(best_simulated[t]) : nlohmann::json();
    }
    nlohmann::json out{{"calibration", calibration_id},
                       {"best", params_json(c, summary.best_x)},
                       {"objective", summary.best_objective ? nlohmann::json(*summary.best_objective) : nlohmann::json()},
                       {"evaluations", summary.evaluations},
                       {"simulations", summary.simulations},
                       {"results", results},
                       {"targets", targets_json(c, best_simulated, analysis.noise)},
                       {"uncertainty", uncertainty_json(c, analysis.uncertainty)},
                       {"noise", c.noise ? nlohmann::json{{"replicates", summary.noise_replicates},
                                                          {"noise_floor", summary.noise_floor}}
                                         : nlohmann::json()},
                       {"stop", summary.stop_reason},
                       {"starts", starts_json}};
    if (c.cheap_fidelity) {
      out["fidelities"] = fidelities;
      out["space_mapping"] = nlohmann::json::parse(mapping_text);
    }
    std::cout << out.dump() << "\n";
  } else {
    std::cout << "calibration " << calibration_id << ": " << summary.evaluations << " evaluations, "
              << summary.simulations << " simulations run, stopped: " << summary.stop_reason << "\n";
    if (c.cheap_fidelity) {
      std::cout << "fidelities: " << m.cheap_evaluations << " cheap evaluations (" << m.coarse_evaluations << " coarse, "
                << m.extraction_evaluations << " parameter extraction, " << m.noise_evaluations << " noise; "
                << m.cheap_simulations << " simulations), " << m.expensive_evaluations << " expensive ("
                << m.expensive_simulations << " simulations"
                << (m.direct_steps > 0 ? ", " + std::to_string(m.direct_steps) + " of them asked for by the direct phase from evaluation " +
                                             std::to_string(m.direct_from_iteration + 1)
                                       : std::string())
                << ")\ncoarse optimum (cheap model):";
      for (std::size_t i = 0; i < c.free.size() && i < m.coarse_optimum.size(); ++i)
        std::cout << " " << c.free[i].name << " = " << number_text(m.coarse_optimum[i], Digits::shown);
      std::cout << "\n";
    }
    std::cout << "best parameters:";
    for (std::size_t i = 0; i < c.free.size(); ++i)
      std::cout << " " << c.free[i].name << " = " << number_text(summary.best_x[i], Digits::shown);
    std::cout << "\nobjective: "
              << (summary.best_objective ? number_text(*summary.best_objective, Digits::shown) : "none") << "\n";
    std::cout << targets_text(c, best_simulated, analysis.noise);
    if (c.noise) {
      std::cout << "noise: " << analysis.noise.replicates << " of " << c.noise->replicates
                << " replicates ran; the objective's noise floor is " << number_text(analysis.noise_floor, Digits::shown)
                << " (each start stops once a step improves the objective by less)\n";
    }
    if (summary.starts.size() > 1) {
      std::cout << "each start's best (overall best above):\n";
      for (const StartSummary& s : summary.starts) {
        std::cout << "  start " << s.start << ": objective "
                  << (s.best_objective ? number_text(*s.best_objective, Digits::shown) : "none") << " at";
        for (std::size_t i = 0; i < c.free.size(); ++i)
          std::cout << " " << c.free[i].name << " = " << number_text(s.best_x[i], Digits::shown);
        std::cout << " (from";
        for (std::size_t i = 0; i < c.free.size(); ++i) std::cout << " " << number_text(s.initial_x[i], Digits::shown);
        std::cout << "; " << s.evaluations << " evaluations, " << s.stop_reason << ")\n";
      }
    }
    if (!analysis.sensitivity_source.empty()) std::cout << "sensitivities: " << analysis.sensitivity_source << "\n";
    std::cout << format_sensitivity(c, sensitivity);
    std::cout << format_uncertainty(c, analysis.uncertainty, summary.best_x);
  }
  if (stopped) return kExitPointsFailed;
  return summary.best_objective ? kExitOk : kExitPointsFailed;
}

int run_calibrations(const std::string& db, const std::string& format) {
  auto store = open_store_or_report(resolve_db_path(db), true);
  if (!store) return kExitUsage;
  auto list = store->list_calibrations();
  if (!list) {
    std::cerr << "demcal: " << list.error().message << "\n";
    return kExitUsage;
  }
  Table table{{"calibration", "study", "algorithm", "state", "best_objective", "best", "stop"}, {}, {}};
  for (const auto& c : *list) {
    table.rows.push_back({c.id, c.study_id, c.algorithm, std::string(db::to_string(c.state)),
                          c.best_objective ? Cell{*c.best_objective} : Cell{},
                          format == "table" ? shown_parameters(c.best_parameters_json) : c.best_parameters_json,
                          c.stop_reason});
  }
  print_table(std::cout, table, format);
  return kExitOk;
}

int run_calibration_history(const std::string& db, const std::string& id_text, const std::string& format) {
  auto id = parse_id(id_text, "calibration");
  if (!id) return kExitUsage;
  auto store = open_store_or_report(resolve_db_path(db), true);
  if (!store) return kExitUsage;
  auto history = store->calibration_history(*id);
  if (!history) {
    std::cerr << "demcal: " << history.error().message << "\n";
    return kExitUsage;
  }
  // Evaluations are numbered from 1, as the progress lines and the plot number them; csv and
  // json also carry the database's 0-based `iteration` (the key of calibration_evaluations).
  const bool for_programs = format != "table";
  Table table{{"evaluation"}, {}, {}};
  if (for_programs) table.columns.push_back("iteration");
  table.columns.push_back("start");
  table.columns.push_back("fidelity");
  table.columns.push_back("role");
  table.columns.push_back("objective");
  std::vector<std::string> names;
  for (const auto& e : *history) {
    const auto p = nlohmann::json::parse(e.parameters_json, nullptr, false);
    if (names.empty() && p.is_object()) {
      for (const auto& [k, v] : p.items()) names.push_back(k);
      for (const auto& n : names) table.columns.push_back(n);
    }
    std::vector<Cell> row{e.iteration + 1};
    if (for_programs) row.push_back(e.iteration);
    row.push_back(static_cast<std::int64_t>(e.start));
    row.push_back(e.fidelity);
    row.push_back(e.role);
    row.push_back(e.objective ? Cell{*e.objective} : Cell{});
    for (const auto& n : names) row.push_back(p.is_object() && p.contains(n) ? Cell{p[n].get<double>()} : Cell{});
    const auto r = nlohmann::json::parse(e.residuals_json, nullptr, false);
    if (r.is_array()) {
      for (const auto& t : r) {
        const std::string col = "simulated_" + t.value("quantity", std::string("?"));
        if (std::find(table.columns.begin(), table.columns.end(), col) == table.columns.end()) table.columns.push_back(col);
        row.push_back(t.at("simulated").is_number() ? Cell{t.at("simulated").get<double>()} : Cell{});
      }
    }
    std::string points;
    for (auto pid : e.point_ids) points += (points.empty() ? "" : " ") + std::to_string(pid);
    row.push_back(points);
    table.rows.push_back(std::move(row));
  }
  table.columns.push_back("points");

  // The best point's analysis, from the stored study and history (no simulation): the targets
  // against their measurements, and the parameters' uncertainty.
  std::optional<studies::Calibration> settings;
  std::vector<double> best_x;
  std::string why, scenario, mapping_text;
  if (auto row = store->calibration(*id)) {
    mapping_text = row->space_mapping_json;
    if (auto study_row = store->study(row->study_id)) {
      scenario = study_row->scenario;
      settings = stored_calibration_settings(*row, *study_row, &why);
    }
    if (settings) best_x = stored_best_x(*settings, row->best_parameters_json);
  }
  // Units: the parameters' as their scenario declares them, the simulated targets' as parsed.
  for (const std::string& column : table.columns) {
    std::string unit;
    if (std::find(names.begin(), names.end(), column) != names.end()) unit = parameter_unit(scenario, column);
    if (settings && column.rfind("simulated_", 0) == 0) {
      for (const auto& t : settings->targets) {
        if ("simulated_" + t.quantity == column) unit = t.unit;
      }
    }
    table.units.push_back(unit);
  }
  if (format == "csv") {
    print_table(std::cout, table, format);
    return kExitOk;
  }
  bool has_best = settings.has_value() && !best_x.empty();
  for (double x : best_x) has_best &= std::isfinite(x);
  if (format == "json") {
    std::ostringstream rows;
    print_table(rows, table, "json");
    nlohmann::json out{{"evaluations", nlohmann::json::parse(rows.str())}};
    out["fidelities"] = fidelity_counts(*history);
    if (settings && settings->cheap_fidelity && !mapping_text.empty()) {
      out["space_mapping"] = nlohmann::json::parse(mapping_text, nullptr, false);
    }
    if (has_best) {
      const StoredAnalysis a = analyse_history(*settings, *history, best_x, mapping_text);
      out["best"] = params_json(*settings, best_x);
      out["targets"] = targets_json(*settings, a.best_simulated, a.noise);
      if (settings->noise) {
        out["noise"] = {{"replicates", a.noise.replicates}, {"noise_floor", a.noise_floor}};
      }
      out["uncertainty"] = uncertainty_json(*settings, a.uncertainty);
    }
    std::cout << out.dump(2) << "\n";
    return kExitOk;
  }
  print_table(std::cout, table, format);
  {
    // Runs of each fidelity, by role: what the calibration cost.
    const nlohmann::json counts = fidelity_counts(*history);
    std::string line;
    for (const char* fidelity : {"expensive", "cheap"}) {
      const auto& f = counts[fidelity];
      if (f["evaluations"].get<int>() == 0) continue;
      std::string roles;
      for (const auto& [role, n] : f.items()) {
        if (role == "evaluations" || role == fidelity) continue;
        roles += (roles.empty() ? "" : ", ") + role + " " + std::to_string(n.get<int>());
      }
      line += (line.empty() ? "" : "; ") + std::to_string(f["evaluations"].get<int>()) + " " + fidelity +
              (roles.empty() ? "" : " (" + roles + ")");
    }
    std::cout << "\nevaluations: " << line << "\n";
  }
  if (has_best) {
    const StoredAnalysis a = analyse_history(*settings, *history, best_x, mapping_text);
    std::cout << "\nbest:";
    for (std::size_t i = 0; i < best_x.size(); ++i) {
      std::cout << " " << settings->free[i].name << " = " << number_text(best_x[i], Digits::shown);
    }
    std::cout << "\n" << targets_text(*settings, a.best_simulated, a.noise)
              << (a.sensitivity_source.empty() ? "" : "sensitivities: " + a.sensitivity_source + "\n")
              << format_sensitivity(*settings, a.sensitivity)
              << format_uncertainty(*settings, a.uncertainty, best_x);
  } else if (!why.empty()) {
    std::cout << "\n(no analysis of the best point: " << why << ")\n";
  }
  return kExitOk;
}

}  // namespace

void add_calibrate_command(CLI::App& sub, CommandResult& result) {
  auto o = std::make_shared<CalibrateOptions>();
  sub.add_option("STUDY", o->file, "a study file with a calibrate block");
  sub.add_option("--rerun", o->rerun, "run a stored calibration again (as a new calibration)");
  sub.add_option("--resume", o->resume, "continue a calibration that was stopped or killed");
  sub.add_option("--set", o->sets, "with --rerun: change a calibrate setting, e.g. --set algorithm=LN_SBPLX");
  sub.add_flag("--fresh", o->fresh, "run every evaluation's simulations even if they are in the cache");
  sub.add_flag("--dry-run", o->dry_run,
               "validate the study and its box (on every fidelity), print one evaluation's experiments; write nothing");
  sub.add_option("--jobs,-j", o->jobs, "experiments run at once (with --mpi: per worker rank; default: the cores)");
  sub.add_flag("--mpi", o->mpi, "run under mpirun/srun: the experiments of each evaluation run on the worker ranks");
  sub.add_option("--mpi-timeout", o->mpi_timeout_s,
                 "with --mpi: seconds of silence after which a worker rank is taken as lost (default 60)");
  add_db_option(sub, &o->db);
  add_format_option(sub, &o->format, {"table", "json"});
  sub.footer("Examples:\n  demcal calibrate studies/examples/charpy-energy-quick.json\n"
             "  demcal calibrate --rerun 1 --set algorithm=LN_SBPLX --set max_evaluations=80\n"
             "  demcal calibrate --resume 1\n"
             "  demcal calibrate studies/examples/aluminium-charpy-paper.json --dry-run\n"
             "  mpirun -np 5 demcal calibrate --mpi studies/examples/charpy-plus-cutting.json");
  sub.callback([o, &result] {
    if (!o->mpi) {
      result.exit_status = run_calibrate(*o, nullptr);
      return;
    }
    if (!(o->mpi_timeout_s > 0)) {
      std::cerr << "demcal: --mpi-timeout = " << o->mpi_timeout_s << ": must be a positive number of seconds\n";
      result.exit_status = kExitUsage;
      return;
    }
    MpiSettings settings;
    settings.timeout_s = o->mpi_timeout_s;
    settings.jobs = o->jobs;
    settings.threads = 1;
    result.exit_status = run_with_mpi(settings, solver::ScenarioRegistry::builtin(),
                                      [&](MpiCluster& cluster) { return run_calibrate(*o, &cluster); }, std::cerr);
  });
}

void add_calibrations_command(CLI::App& sub, CommandResult& result) {
  auto db = std::make_shared<std::string>();
  auto format = std::make_shared<std::string>();
  add_db_option(sub, db.get());
  add_format_option(sub, format.get(), {"table", "csv", "json"});
  sub.footer("Example:\n  demcal calibrations");
  sub.callback([db, format, &result] { result.exit_status = run_calibrations(*db, *format); });
}

void add_calibration_command(CLI::App& sub, CommandResult& result) {
  auto db = std::make_shared<std::string>();
  auto format = std::make_shared<std::string>();
  auto id = std::make_shared<std::string>();
  sub.add_option("ID", *id, "the calibration id")->required();
  add_db_option(sub, db.get());
  add_format_option(sub, format.get(), {"table", "csv", "json"});
  sub.footer("One row per evaluation: its start (multi-start), fidelity (expensive: the study's own configuration;\n"
             "cheap: calibrate.cheap_fidelity) and role (optimisation, noise, coarse, expensive, extraction), objective,\n"
             "parameters, simulated targets, points; the count of each fidelity's evaluations;\n"
             "then (table, json) the best point: its targets against the measurements, the sensitivities and\n"
             "each parameter's uncertainty and their correlation. --format json: {\"evaluations\": [...],\n"
             "\"fidelities\", \"best\", \"targets\", \"uncertainty\", \"space_mapping\"}; csv: the evaluations only.\n"
             "Example:\n  demcal calibration 1 --format csv > history.csv");
  sub.callback([db, format, id, &result] { result.exit_status = run_calibration_history(*db, *id, *format); });
}

}  // namespace demcal::runner
