#include "runner/scenario_catalog.h"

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

}  // namespace demcal::runner
