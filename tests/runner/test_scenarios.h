#pragma once
// Scenarios registered by the runner's tests, so the executors and the job runner are tested
// on behaviour they cannot otherwise provoke on demand: a known answer, a segfault, an
// exception, a run that never ends.
#include <unistd.h>

#include <csignal>
#include <thread>

#include "solver/scenarios/scenario_registry.h"

namespace demcal::testing {

// `mode`: 0 answers y = a * x^2 with a series, 1 segfaults, 2 throws, 3 sleeps `seconds`,
// 4 refuses its parameters, 5 answers y = its process id (which worker ran it).
class ProbeScenario final : public solver::Scenario {
 public:
  ProbeScenario() {
    using solver::ParamKind;
    specs_ = {{"x", "m", ParamKind::kReal, 1.0, -1e6, 1e6, {}, "abscissa"},
              {"a", "", ParamKind::kReal, 2.0, -1e6, 1e6, {}, "coefficient"},
              {"mode", "", ParamKind::kInteger, 0, 0, 5, {}, "what the probe does"},
              {"seconds", "s", ParamKind::kReal, 0.0, 0.0, 3600, {}, "how long mode 3 sleeps"},
              {"seed", "", ParamKind::kInteger, 1, 0, 1e9, {}, "unused seed"}};
    results_ = {{"y", "m^2"}};
  }
  const std::vector<solver::ParamSpec>& parameters() const override { return specs_; }
  const std::map<std::string, solver::ParameterSet>& presets() const override { return presets_; }
  const std::vector<std::pair<std::string, std::string>>& results() const override { return results_; }
  // Foresees nothing: mode 4 stands for a refusal that only the run finds.
  std::optional<solver::ScenarioError> check(const solver::ParameterSet&) const override { return std::nullopt; }
  solver::ScenarioResult run(const solver::ParameterSet& p, const solver::RunContext& context) const override {
    const double x = std::get<double>(p.at("x")), a = std::get<double>(p.at("a"));
    switch (static_cast<int>(std::get<double>(p.at("mode")))) {
      case 1:
        // Default action, so a sanitizer's own SIGSEGV handler does not turn it into exit(1).
        std::signal(SIGSEGV, SIG_DFL);
        std::raise(SIGSEGV);
        break;
      case 2:
        throw std::runtime_error("probe asked to throw");
      case 3: {
        const double seconds = std::get<double>(p.at("seconds"));
        for (double t = 0; t < seconds; t += 0.01) {
          if (context.cancel != nullptr && context.cancel->load()) break;
          if (context.progress) context.progress(t, seconds);
          std::this_thread::sleep_for(std::chrono::milliseconds(10));
        }
        break;
      }
      case 4: {
        solver::ScenarioError e;
        e.kind = solver::ScenarioError::Kind::kRefusedParameters;
        e.parameters = {"x"};
        e.message = "x: refused by the probe";
        return e;
      }
      case 5: {
        solver::ScenarioOutput pid;
        pid.scalars.push_back({"y", static_cast<double>(::getpid()), ""});
        return pid;
      }
      default:
        break;
    }
    solver::ScenarioOutput out;
    out.scalars.push_back({"y", a * x * x, "m^2"});
    out.series.push_back({"curve", {"time", "y"}, {"s", "m^2"}, {{0.0, 1.0, 2.0}, {0.0, a * x, a * x * x}}});
    out.provenance.particles = 2;
    out.provenance.steps = 3;
    out.provenance.stop_reason = "end_time";
    return out;
  }

 private:
  std::vector<solver::ParamSpec> specs_;
  std::map<std::string, solver::ParameterSet> presets_;
  std::vector<std::pair<std::string, std::string>> results_;
};

inline const solver::ScenarioRegistry& probe_registry() {
  static const solver::ScenarioRegistry r = [] {
    solver::ScenarioRegistry reg;
    reg.add({"probe", "test probe", "1", [] { return std::make_unique<ProbeScenario>(); }});
    return reg;
  }();
  return r;
}

inline solver::ParameterSet probe_parameters(double x, int mode = 0, double seconds = 0.0) {
  return {{"x", x}, {"a", 2.0}, {"mode", static_cast<double>(mode)}, {"seconds", seconds}, {"seed", 1.0}};
}

}  // namespace demcal::testing
