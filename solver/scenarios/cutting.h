#pragma once
// `cutting` (sections 14.3.2.5-14.3.2.6, Figs. 14.15-14.21): orthogonal cutting of a workpiece by a
// rigid tool moving at cutting_speed at depth_of_cut (the rig and every measured quantity:
// cutting_rig.h).
#include "solver/scenarios/scenario.h"

namespace demcal::solver {

class CuttingScenario final : public Scenario {
 public:
  CuttingScenario();
  [[nodiscard]] const std::vector<ParamSpec>& parameters() const override { return specs_; }
  [[nodiscard]] const std::map<std::string, ParameterSet>& presets() const override { return presets_; }
  [[nodiscard]] const std::vector<std::pair<std::string, std::string>>& results() const override { return results_; }
  ScenarioResult run(const ParameterSet& parameters, const RunContext& context) const override;

 private:
  std::vector<ParamSpec> specs_;
  std::map<std::string, ParameterSet> presets_;
  std::vector<std::pair<std::string, std::string>> results_;
};

}  // namespace demcal::solver
