// Wall time and particle count of each scenario preset (issue 4, "Speed"). Prints one line per
// run; asserts nothing. Usage: scenario_presets [preset ...] (default: quick). The paper
// presets run for minutes each (docs/validation.md, "Scenarios", has the measured figures).
#include <cstdio>
#include <string>
#include <vector>

#include "solver/scenarios/scenario_registry.h"

int main(int argc, char** argv) {
  using namespace demcal::solver;
  std::vector<std::string> presets;
  for (int i = 1; i < argc; ++i) presets.emplace_back(argv[i]);
  if (presets.empty()) presets = {"quick"};
  std::printf("%-22s %-6s %10s %8s %10s %9s %10s  %s\n", "scenario", "preset", "particles", "rods", "steps", "wall_s",
              "energy_err", "stop");
  int failures = 0;
  for (const ScenarioEntry& entry : ScenarioRegistry::builtin().entries()) {
    const auto scenario = entry.factory();
    for (const std::string& preset : presets) {
      const auto resolved = resolve_parameters(*scenario, preset, {});
      if (const auto* e = std::get_if<ScenarioError>(&resolved)) {
        std::printf("%-22s %-6s refused: %s\n", entry.name.c_str(), preset.c_str(), e->message.c_str());
        ++failures;
        continue;
      }
      const ScenarioResult result = scenario->run(std::get<ParameterSet>(resolved), RunContext{});
      if (const auto* e = std::get_if<ScenarioError>(&result)) {
        std::printf("%-22s %-6s failed: %s\n", entry.name.c_str(), preset.c_str(), e->message.c_str());
        ++failures;
        continue;
      }
      const ScenarioProvenance& p = std::get<ScenarioOutput>(result).provenance;
      std::printf("%-22s %-6s %10lld %8lld %10lld %9.2f %10.2e  %s\n", entry.name.c_str(), preset.c_str(), p.particles,
                  p.rods, p.steps, p.wall_time, p.energy_balance_error, p.stop_reason.c_str());
      for (const ScalarResult& s : std::get<ScenarioOutput>(result).scalars) {
        std::printf("    %s = %.6g %s\n", s.name.c_str(), s.value, s.unit.c_str());
      }
      std::fflush(stdout);
    }
  }
  return failures == 0 ? 0 : 1;
}
