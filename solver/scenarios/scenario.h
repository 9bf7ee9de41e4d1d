#pragma once
// The contract every virtual experiment keeps (issue 4): it declares its parameters once,
// takes a flat, fully resolved parameter set, builds its specimen and fixtures, runs the
// solver and returns named scalars with units, named time series and a provenance record.
// No JSON, SQLite or HDF5 here: the runner translates.
#include <atomic>
#include <cstdint>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "solver/parameter_error.h"
#include "solver/result.h"
#include "solver/scenarios/param_spec.h"
#include "solver/simulation_options.h"

namespace demcal::solver {

using ParameterSet = std::map<std::string, ParamValue>;

struct ScalarResult {
  std::string name;  // "absorbed_energy"
  double value = 0.0;
  std::string unit;  // "J"
};

// A time series: column 0 is the abscissa (usually time), the others share its length.
struct SeriesResult {
  std::string name;                  // "striker_force"
  std::vector<std::string> columns;  // {"time", "force"}
  std::vector<std::string> units;    // {"s", "N"}
  std::vector<std::vector<double>> values;  // values[column][row]
};

struct ScenarioProvenance {
  long long particles = 0;
  long long rods = 0;
  double time_step = 0.0;       // [s]
  long long steps = 0;
  double simulated_time = 0.0;  // [s]
  double wall_time = 0.0;       // [s]
  double energy_balance_error = 0.0;  // |E_now - (E_0 + W_ext)| / max(E scale), see EnergyBook
  std::string stop_reason;      // "end_time", "stop_condition: specimen broken and striker clear", ...
  int threads = 1;
};

struct ScenarioOutput {
  std::vector<ScalarResult> scalars;
  std::vector<SeriesResult> series;
  ScenarioProvenance provenance;
};

// Why a run gave no result: refused parameters (before the run) or a failed run (divergence).
struct ScenarioError {
  enum class Kind { kRefusedParameters, kDiverged, kCancelled, kInternal } kind = Kind::kInternal;
  std::vector<std::string> parameters;  // the parameters involved, for kRefusedParameters
  std::string message;                  // names the parameters and the rule, or step/time/reason
};

using ScenarioResult = Result<ScenarioOutput, ScenarioError>;

class Simulation;

// Which steps a run captures as snapshot frames (issue 8). kEvery: every `n` steps; kFrames:
// `n` frames evenly spaced over the run's end time (the first at t = 0, the last at the end).
// Both capture the state before the first step and the state at the end of the run.
struct SnapshotSchedule {
  enum class Kind { kOff, kEvery, kFrames } kind = Kind::kOff;
  std::uint64_t n = 0;
  [[nodiscard]] bool on() const noexcept { return kind != Kind::kOff && n > 0; }
};

// The frame-capture seam: the shared step loop (scenario_support.h) calls capture() once per
// captured frame with the whole simulation (particles, rods, rigid bodies), never per particle
// or pair. The sink copies what it keeps; it must not change the simulation. A non-empty
// return stops the run with ScenarioError::kInternal "snapshots: <message>".
class FrameSink {
 public:
  virtual ~FrameSink() = default;
  virtual std::string capture(const Simulation& simulation) = 0;
};

// Checkpoints of a long run. A scenario whose Simulation can checkpoint (see StepLoop in
// scenario_support.h) saves the simulation and its own state (series sampled so far, phase)
// under `path` every `interval_s` of wall time, and when `path` holds a checkpoint at the
// start it resumes from it, so the result is bit-identical to an uninterrupted run. Other
// scenarios ignore it. The caller removes the files (path and path.*) when the point is done.
struct CheckpointSettings {
  std::string path;
  double interval_s = 300.0;
  std::function<void()> saved;  // called after each complete checkpoint; may be empty
};

// What the caller lends a run: progress reports (simulated time against end time), a way to ask
// it to stop, the threads it may use, where snapshot frames go (off unless both are set) and
// where to checkpoint.
struct RunContext {
  int threads = 1;
  // How the threads' rows are dealt out (SimulationOptions::row_balance): kMeasured follows
  // the threads' measured busy times, at the price of bit-for-bit reproducibility.
  RowBalance row_balance = RowBalance::kWork;
  std::function<void(double simulated_time, double end_time)> progress;  // may be empty
  const std::atomic<bool>* cancel = nullptr;  // when set and true, the run stops with kCancelled
  SnapshotSchedule snapshots;                 // default off
  FrameSink* frames = nullptr;                // not owned; null: no snapshots
  const CheckpointSettings* checkpoint = nullptr;  // nullptr or empty path: no checkpoints
};

class Scenario {
 public:
  virtual ~Scenario() = default;
  // Parameters with their defaults; presets override some defaults ("quick", "paper").
  [[nodiscard]] virtual const std::vector<ParamSpec>& parameters() const = 0;
  // Names of the presets and the values they set, applied before the study's own parameters.
  [[nodiscard]] virtual const std::map<std::string, ParameterSet>& presets() const = 0;
  // Result quantities it produces: name and unit (for validation of calibration targets).
  [[nodiscard]] virtual const std::vector<std::pair<std::string, std::string>>& results() const = 0;
  // Every refusal run() would make before its first step, for a complete set, without packing
  // a specimen or stepping: the scenario's parameter relations and geometry, the particle
  // limit, and the material, contact and time-step options the solver refuses. nullopt: run()
  // gets past its set-up. `demcal submit` asks it for every point of a study, so that a point
  // that would fail on its parameters is refused before anything is stored (issue 21). run()
  // makes the same checks through the same functions. Never throws.
  [[nodiscard]] virtual std::optional<ScenarioError> check(const ParameterSet& parameters) const = 0;
  // Runs with a complete set (every declared parameter present and in range; see
  // resolve_parameters). Never throws.
  virtual ScenarioResult run(const ParameterSet& parameters, const RunContext& context) const = 0;
};

// The declarations every concrete scenario holds: its constructor fills specs_, presets_ and
// results_ once, and the three accessors of the contract read them.
class DeclaredScenario : public Scenario {
 public:
  [[nodiscard]] const std::vector<ParamSpec>& parameters() const override { return specs_; }
  [[nodiscard]] const std::map<std::string, ParameterSet>& presets() const override { return presets_; }
  [[nodiscard]] const std::vector<std::pair<std::string, std::string>>& results() const override { return results_; }

 protected:
  std::vector<ParamSpec> specs_;
  std::map<std::string, ParameterSet> presets_;
  std::vector<std::pair<std::string, std::string>> results_;
};

// Defaults, then the preset's values, then `given`: a complete set, or the error naming an
// unknown parameter, an unknown preset, a wrong type or a value outside its range.
Result<ParameterSet, ScenarioError> resolve_parameters(const Scenario& scenario, const std::string& preset,
                                                       const ParameterSet& given);

}  // namespace demcal::solver
