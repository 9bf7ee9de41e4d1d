#include "solver/scenarios/scenario_registry.h"

#include <utility>

#include "solver/scenarios/charpy.h"
#include "solver/scenarios/cutting.h"
#include "solver/scenarios/cutting_elastic_tool.h"
#include "solver/scenarios/tensile.h"

namespace demcal::solver {

const ScenarioRegistry& ScenarioRegistry::builtin() {
  static const ScenarioRegistry registry = [] {
    ScenarioRegistry r;
    // One row per scenario (name, description, version, factory), in the order
    // `demcal scenarios` lists them.
    r.add({"tensile", "tensile test of a prismatic specimen pulled at a strain rate until it breaks", "1",
           [] { return std::make_unique<TensileScenario>(); }});
    // charpy 3: the energy split among the results.
    r.add({"charpy", "Charpy V-notch impact test: a striker of its own mass breaks a notched bar on two anvils", "3",
           [] { return std::make_unique<CharpyScenario>(); }});
    // cutting 3, cutting_elastic_tool 3: the tool's load by face and the rake face's slip
    // among the results. 4: the chip compression by mass conservation (chip_flow.h).
    r.add({"cutting", "orthogonal cutting of a workpiece by a rigid tool at a depth of cut and cutting speed", "4",
           [] { return std::make_unique<CuttingScenario>(); }});
    r.add({"cutting_elastic_tool",
           "orthogonal cutting with the tool on a rotational spring-damper, co-simulated with its own integrator", "4",
           [] { return std::make_unique<CuttingElasticToolScenario>(); }});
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
