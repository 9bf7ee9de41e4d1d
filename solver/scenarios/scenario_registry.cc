#include "solver/scenarios/scenario_registry.h"

#include <utility>

namespace demcal::solver {

const ScenarioRegistry& ScenarioRegistry::builtin() {
  static const ScenarioRegistry registry = [] {
    ScenarioRegistry r;
    // One row per scenario (name, description, version, factory), in the order
    // `demcal scenarios` lists them.
    return r;
  }();
  return registry;
}

void ScenarioRegistry::add(ScenarioEntry entry) {
  for (ScenarioEntry& existing : entries_) {
    if (existing.name == entry.name) {
      existing = std::move(entry);
      return;
    }
  }
  entries_.push_back(std::move(entry));
}

const ScenarioEntry* ScenarioRegistry::find(const std::string& name) const {
  for (const ScenarioEntry& e : entries_) {
    if (e.name == name) return &e;
  }
  return nullptr;
}

}  // namespace demcal::solver
