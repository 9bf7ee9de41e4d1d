#pragma once
// The one table of scenarios, looked up by name. Adding a scenario is one file in
// solver/scenarios/ plus one row in scenario_registry.cc (an explicit table: a static library's
// linker would drop self-registering objects). Tests may add their own entries to a registry
// of their own.
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "solver/scenarios/scenario.h"

namespace demcal::solver {

struct ScenarioEntry {
  std::string name;         // "charpy"; the file is solver/scenarios/charpy.cc
  std::string description;  // one line
  std::string version;      // bump when results change, so cached results are not served
  std::function<std::unique_ptr<Scenario>()> factory;
};

class ScenarioRegistry {
 public:
  // The built-in scenarios (tensile, charpy, cutting, cutting_elastic_tool as they land).
  static const ScenarioRegistry& builtin();

  void add(ScenarioEntry entry);
  [[nodiscard]] const ScenarioEntry* find(const std::string& name) const;
  [[nodiscard]] const std::vector<ScenarioEntry>& entries() const { return entries_; }

 private:
  std::vector<ScenarioEntry> entries_;
};

}  // namespace demcal::solver
