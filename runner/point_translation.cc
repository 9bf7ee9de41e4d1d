#include "runner/point_translation.h"

#include <nlohmann/json.hpp>

#include "demcal_version.h"

namespace demcal::runner {

solver::ParameterSet to_solver_parameters(const studies::ParamMap& parameters) {
  solver::ParameterSet out;
  for (const auto& [name, value] : parameters) {
    out[name] = std::visit([](const auto& v) { return solver::ParamValue(v); }, value);
  }
  return out;
}

studies::ParamMap to_study_parameters(const solver::ParameterSet& parameters) {
  studies::ParamMap out;
  for (const auto& [name, value] : parameters) {
    out[name] = std::visit([](const auto& v) { return studies::ParamValue(v); }, value);
  }
  return out;
}

bool parse_parameters_json(const std::string& text, solver::ParameterSet* out, std::string* error) {
  const nlohmann::json j = nlohmann::json::parse(text, nullptr, /*allow_exceptions=*/false);
  if (!j.is_object()) {
    if (error != nullptr) *error = "stored parameters are not a JSON object: " + text.substr(0, 200);
    return false;
  }
  out->clear();
  for (const auto& [name, value] : j.items()) {
    if (value.is_number()) {
      (*out)[name] = value.get<double>();
    } else if (value.is_string()) {
      (*out)[name] = value.get<std::string>();
    } else {
      if (error != nullptr) *error = "stored parameter '" + name + "' is neither a number nor a string";
      return false;
    }
  }
  return true;
}

solver::Result<solver::ParameterSet, solver::ScenarioError> resolve_point(const solver::Scenario& scenario,
                                                                          const studies::Point& point) {
  return solver::resolve_parameters(scenario, point.preset.value_or(""), to_solver_parameters(point.parameters));
}

std::string cache_version(const solver::ScenarioEntry& entry) {
  // The scenario's version covers its set-up and results; the demcal version covers the
  // solver's laws (bumped with any change that alters numbers).
  return entry.name + "/" + entry.version + "; demcal " + DEMCAL_VERSION;
}

StoredParameters stored_parameters(const solver::ScenarioEntry& entry, const std::string& scenario,
                                   const solver::ParameterSet& resolved) {
  const studies::ParamMap full = to_study_parameters(resolved);
  StoredParameters stored;
  stored.parameters_json = studies::canonical_json(full);
  // The preset is already in the values: the hash is of what runs, not of how it was named.
  stored.config_hash =
      studies::config_hash(studies::canonical_config(scenario, std::nullopt, full), cache_version(entry));
  return stored;
}

std::vector<db::ResultValue> to_db_results(const std::vector<solver::ScalarResult>& scalars) {
  std::vector<db::ResultValue> results;
  results.reserve(scalars.size());
  for (const auto& s : scalars) results.push_back({s.name, s.value, s.unit});
  return results;
}

db::Provenance to_db_provenance(const solver::ScenarioProvenance& p, const std::string& settings_json,
                                double wall_time_s, const std::string& host) {
  db::Provenance d;
  d.demcal_version = DEMCAL_VERSION;
  d.git_commit = DEMCAL_GIT_COMMIT;
  d.solver_settings_json = settings_json;
  d.host = host.empty() ? db::WorkerId::current().host : host;
  d.wall_time_s = p.wall_time > 0 ? p.wall_time : wall_time_s;
  d.particle_count = p.particles;
  d.rod_count = p.rods;
  d.dt = p.time_step;
  d.steps = p.steps;
  d.energy_error = p.energy_balance_error;
  d.stop_reason = p.stop_reason;
  return d;
}

std::vector<db::Series> to_db_series(const std::vector<solver::SeriesResult>& series) {
  std::vector<db::Series> out;
  for (const auto& s : series) {
    db::Series d;
    d.name = s.name;
    for (std::size_t c = 0; c < s.columns.size(); ++c) {
      d.columns.push_back({s.columns[c], c < s.units.size() ? s.units[c] : "", s.values.at(c)});
    }
    out.push_back(std::move(d));
  }
  return out;
}

}  // namespace demcal::runner
