#include "runner/study_submission.h"

#include <algorithm>
#include <cstdlib>

#include "runner/command_support.h"
#include "runner/point_translation.h"
#include "runner/scenario_catalog.h"
#include "studies/expansion.h"
#include "studies/study_canonical.h"
#include "studies/study_parser.h"

namespace demcal::runner {
namespace {

// "particle_radius = 0.0011, notch_depth = 0.002": the values of `names` in the set.
std::string named_values(const solver::ParameterSet& set, const std::vector<std::string>& names) {
  std::string out;
  for (const std::string& name : names) {
    const auto it = set.find(name);
    if (it == set.end()) continue;
    if (!out.empty()) out += ", ";
    out += name + " = ";
    if (const auto* x = std::get_if<double>(&it->second)) {
      out += number_text(*x, Digits::shown);
    } else {
      out += std::get<std::string>(it->second);
    }
  }
  return out;
}

}  // namespace

std::optional<studies::Calibration> stored_calibration_settings(const db::CalibrationRow& calibration,
                                                                const db::StudyRow& study, std::string* why) {
  const std::string& text = !calibration.settings_json.empty() ? calibration.settings_json : study.submitted_text;
  auto parsed = studies::parse_study(text, study.file_name, catalog_from_registry(solver::ScenarioRegistry::builtin()));
  if (parsed && parsed->calibrate) return parsed->calibrate;
  if (why != nullptr) *why = parsed ? "the stored study has no calibrate block" : parsed.error().message();
  return std::nullopt;
}

std::variant<PreparedStudy, InputError> prepare_study(const std::string& path,
                                                       const solver::ScenarioRegistry& registry) {
  const studies::Catalog catalog = catalog_from_registry(registry);
  // Read once: the text parsed is the text stored.
  const studies::Result<std::string> text = studies::read_study_file(path);
  if (!text) return InputError{text.error().message()};
  auto parsed = studies::parse_study(*text, path, catalog);
  if (!parsed) return InputError{parsed.error().message()};
  const studies::Study& study = *parsed;
  if (study.calibrate) {
    return InputError{path + ": calibrate: a calibration study runs with 'demcal calibrate " + path +
                      "', not with submit"};
  }
  PreparedStudy prepared;
  prepared.row.name = study.name;
  prepared.row.scenario = study.scenario;
  prepared.row.file_name = path;
  prepared.row.submitted_text = *text;
  prepared.row.kind = db::StudyKind::sweep;
  prepared.row.submitted_by = current_user();
  prepared.row.host = db::WorkerId::current().host;

  // The study's canonical form (studies/study_canonical.h). Points' config hashes do not
  // depend on it: they hash each point's own canonical config.
  prepared.row.canonical_json = studies::canonical_json(study);
  for (const studies::Point& point : studies::expand(study)) {
    const solver::ScenarioEntry* entry = registry.find(point.scenario);
    if (entry == nullptr) return InputError{path + ": scenario: unknown scenario '" + point.scenario + "'"};
    const std::unique_ptr<solver::Scenario> scenario = entry->factory();
    auto resolved = resolve_point(*scenario, point);
    if (!resolved.ok()) {
      return InputError{path + ": point " + std::to_string(point.index) + ": " + resolved.error().message};
    }
    // What the run would refuse before its first step (Scenario::check), so the study is
    // refused now and not point by point after hours of running.
    if (const auto refusal = scenario->check(resolved.value())) {
      return InputError{path + ": point " + std::to_string(point.index) + " (" +
                        named_values(resolved.value(), refusal->parameters) +
                        ") would be refused when it runs: " + refusal->message};
    }
    StoredParameters stored = stored_parameters(*entry, point.scenario, resolved.value());
    PreparedPoint p;
    p.idx = static_cast<std::int64_t>(point.index);
    p.scenario = point.scenario;
    p.snapshots = study.snapshots;
    p.parameters_json = std::move(stored.parameters_json);
    p.config_hash = std::move(stored.config_hash);
    prepared.points.push_back(std::move(p));
  }
  return prepared;
}

std::optional<InputError> check_calibration_box(const studies::Study& study, const std::string& path,
                                                const solver::ScenarioRegistry& registry) {
  const auto& free = study.calibrate->free;
  const std::size_t n = free.size();
  std::vector<double> start;
  std::vector<std::string> free_names;
  for (const auto& f : free) start.push_back(f.start), free_names.push_back(f.name);
  std::vector<std::vector<double>> probes{start};
  if (n <= 12) {
    for (std::size_t corner = 0; corner < (std::size_t{1} << n); ++corner) {
      std::vector<double> x;
      for (std::size_t k = 0; k < n; ++k) x.push_back((corner >> k) & 1 ? free[k].max : free[k].min);
      probes.push_back(std::move(x));
    }
  } else {
    for (std::size_t k = 0; k < n; ++k) {
      for (const double end : {free[k].min, free[k].max}) {
        probes.push_back(start);
        probes.back()[k] = end;
      }
    }
  }
  // Both models of a multi-fidelity calibration run across the box: the cheap one's corners
  // are checked as the expensive one's (a coarser radius may not fit the specimen).
  std::vector<studies::Fidelity> fidelities{studies::Fidelity::expensive};
  if (study.calibrate->cheap_fidelity) fidelities.push_back(studies::Fidelity::cheap);
  for (const studies::Fidelity fidelity : fidelities)
  for (const std::vector<double>& x : probes) {
    for (const studies::Experiment& e : studies::calibration_experiments(study, x, fidelity)) {
      const solver::ScenarioEntry* entry = registry.find(e.point.scenario);
      if (entry == nullptr) return InputError{path + ": scenario: unknown scenario '" + e.point.scenario + "'"};
      const auto scenario = entry->factory();
      auto resolved = resolve_point(*scenario, e.point);
      const std::string where = std::string(x == start ? "the start" : "the corner") +
                                (fidelity == studies::Fidelity::cheap ? " on the cheap fidelity" : "");
      if (!resolved.ok()) {
        return InputError{path + ": calibrate.free: " + where + " (" +
                          named_values(to_solver_parameters(e.point.parameters), free_names) + ") is refused: " + resolved.error().message};
      }
      const auto& set = resolved.value();
      if (const auto refusal = scenario->check(set)) {
        std::vector<std::string> names = free_names;  // and the others the rule involves
        for (const std::string& name : refusal->parameters) {
          if (std::find(names.begin(), names.end(), name) == names.end()) names.push_back(name);
        }
        return InputError{path + ": calibrate.free: " + where + " of the box (" + named_values(set, names) +
                          ") would be refused when it runs (" + e.point.scenario + "): " + refusal->message};
      }
    }
  }
  return std::nullopt;
}

std::variant<SubmitReceiptView, InputError> store_study(db::Store& store, const PreparedStudy& study) {
  std::vector<db::NewPoint> points;
  points.reserve(study.points.size());
  for (const PreparedPoint& p : study.points) {
    points.push_back({p.idx, p.parameters_json, p.config_hash, p.scenario, p.snapshots});
  }
  auto receipt = store.submit_study(study.row, points);
  if (!receipt) return InputError{receipt.error().message};
  return SubmitReceiptView{receipt->study_id, receipt->point_ids.size()};
}

}  // namespace demcal::runner
