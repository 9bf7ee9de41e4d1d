#pragma once
// The report every run ends with (style.md, practice 14): why it stopped, where, and the
// provenance that makes its numbers traceable. A diverged run is a stop reason, not a crash.
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

#include "solver/energy_book.h"

namespace demcal::solver {

// Bump when a change alters results, so caches keyed on it miss instead of serving stale runs.
inline constexpr std::string_view kSolverVersion = "demcal-solver 1";

enum class StopReason {
  kEndTime,         // reached RunControl::end_time
  kMaxSteps,        // reached RunControl::max_steps
  kStopCondition,   // the caller's stop_when returned true
  kDivergedNonFinite,  // a position, velocity or energy became NaN or infinite
  kDivergedEnergy,  // the energy balance error grew past divergence_tolerance
  kDivergedSolver,  // the implicit step's Newton iteration did not converge
};
[[nodiscard]] std::string_view to_string(StopReason r);
[[nodiscard]] inline bool is_divergence(StopReason r) {
  return r == StopReason::kDivergedNonFinite || r == StopReason::kDivergedEnergy ||
         r == StopReason::kDivergedSolver;
}

// Wall time of the time loop by phase [s].
struct PhaseTimes {
  double neighbor = 0, rods = 0, contacts = 0, meshes = 0, integration = 0, heat = 0;
  [[nodiscard]] double total() const { return neighbor + rods + contacts + meshes + integration + heat; }
};

struct RunReport {
  StopReason reason = StopReason::kEndTime;
  std::string message;          // one line: what happened, with step and time
  std::uint64_t step = 0;       // step count at the stop (since the simulation was created)
  double time = 0;              // simulated time at the stop [s]
  std::uint64_t steps_run = 0;  // steps of this run() call
  std::size_t particles = 0;
  std::size_t rods = 0;         // rods created at set-up
  std::size_t broken_rods = 0;
  double time_step = 0;         // [s]
  double stable_time_step = 0;  // the limit it was chosen under [s]
  int heat_interval = 0;        // steps per conduction sub-step
  int threads = 1;
  std::uint64_t neighbor_builds = 0;
  double wall_seconds = 0;      // of this run() call
  double energy_balance_error = 0;  // EnergyBook::balance_error() at the stop
  EnergyBook energy;
  PhaseTimes phases;
  std::string solver_version{kSolverVersion};

  [[nodiscard]] bool ok() const { return !is_divergence(reason); }
  // Multi-line human-readable summary ("key: value" lines), for the CLI and logs.
  [[nodiscard]] std::string summary() const;
};

}  // namespace demcal::solver
