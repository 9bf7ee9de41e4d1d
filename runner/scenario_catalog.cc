#include "runner/scenario_catalog.h"

#include <nlohmann/json.hpp>

#include "demcal_version.h"

namespace demcal::runner {

studies::Catalog catalog_from_registry(const solver::ScenarioRegistry& registry) {
  studies::Catalog catalog;
  for (const solver::ScenarioEntry& entry : registry.entries()) {
    const std::unique_ptr<solver::Scenario> scenario = entry.factory();
    studies::ScenarioSpec spec;
    spec.name = entry.name;
    spec.description = entry.description;
    for (const solver::ParamSpec& p : scenario->parameters()) {
      studies::ParamSpec s;
      s.name = p.name;
      s.unit = p.unit;
      s.meaning = p.meaning;
      s.default_value = p.default_value;
      s.min = p.min;
      s.max = p.max;
      switch (p.kind) {
        case solver::ParamKind::kReal: s.kind = studies::ParamSpec::Kind::Real; break;
        case solver::ParamKind::kInteger: s.kind = studies::ParamSpec::Kind::Integer; break;
        case solver::ParamKind::kChoice:
          s.kind = studies::ParamSpec::Kind::Choice;
          s.choices = p.choices;
          s.default_choice = p.choices.at(static_cast<std::size_t>(p.default_value));
          break;
      }
      spec.params.push_back(std::move(s));
    }
    for (const auto& [name, unit] : scenario->results()) spec.results.push_back({name, unit, ""});
    for (const auto& [name, values] : scenario->presets()) spec.presets.push_back(name);
    catalog.add(std::move(spec));
  }
  return catalog;
}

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

std::string cache_version(const solver::ScenarioEntry& entry) {
  // The scenario's version covers its set-up and results; the demcal version covers the
  // solver's laws (bumped with any change that alters numbers).
  return entry.name + "/" + entry.version + "; demcal " + DEMCAL_VERSION;
}

}  // namespace demcal::runner
