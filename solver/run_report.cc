#include "solver/run_report.h"

#include <cstdio>

namespace demcal::solver {

std::string_view to_string(StopReason r) {
  switch (r) {
    case StopReason::kEndTime: return "end_time";
    case StopReason::kMaxSteps: return "max_steps";
    case StopReason::kStopCondition: return "stop_condition";
    case StopReason::kDivergedNonFinite: return "diverged_non_finite";
    case StopReason::kDivergedEnergy: return "diverged_energy";
    case StopReason::kDivergedSolver: return "diverged_solver";
  }
  return "unknown";
}

std::string RunReport::summary() const {
  std::string out;
  char line[256];
  const auto add = [&](const char* fmt, auto... v) {
    std::snprintf(line, sizeof line, fmt, v...);
    out += line;
    out += '\n';
  };
  add("stop reason: %s", std::string(to_string(reason)).c_str());
  add("message: %s", message.c_str());
  add("particles: %zu", particles);
  add("rods: %zu", rods);
  add("broken rods: %zu", broken_rods);
  add("steps: %llu", static_cast<unsigned long long>(steps_run));
  add("time: %.6e s", time);
  add("dt: %.6e s (stable limit %.6e s)", time_step, stable_time_step);
  add("threads: %d", threads);
  add("wall time: %.3f s", wall_seconds);
  add("energy: E0 %.6e J, kinetic %.6e, rod elastic %.6e, contact %.6e, plastic %.6e, viscous %.6e, friction %.6e, broken %.6e, external work %.6e",
      energy.initial, energy.kinetic + energy.rotational, energy.rod_elastic, energy.contact_elastic,
      energy.plastic, energy.viscous, energy.friction, energy.broken_rods, energy.external_work);
  add("energy balance error: %.3e", energy_balance_error);
  add("solver: %s", solver_version.c_str());
  return out;
}

}  // namespace demcal::solver
