#pragma once
// Checkpoints of a scenario's run (RunContext::checkpoint): the Simulation's own checkpoint
// plus the scenario's state (series sampled so far, phase flags) and the step loop's counter,
// so that a run resumed from it ends bit-identical to an uninterrupted one. Generic: any
// scenario whose Simulation can checkpoint uses it in three lines:
//
//   ScenarioCheckpoint checkpoint(context);
//   checkpoint.save_state = [&](std::ostream& o) { ... };   // its own variables
//   checkpoint.load_state = [&](std::istream& i) { ...; return ok; };
//   checkpoint.resume(sim);          // after set-up that reads the initial state
//   StepLoop loop(*sim, context, end_time); loop.checkpoint = &checkpoint;
//
// Files: `path` holds the scenario state and names the simulation file beside it,
// `path.sim-<step>`; both are written to a temporary name and renamed, the state file last,
// so a kill at any moment leaves the previous consistent pair (or none).
#include <chrono>
#include <cstdint>
#include <functional>
#include <istream>
#include <memory>
#include <optional>
#include <ostream>
#include <string>

#include "solver/checkpoint_error.h"
#include "solver/scenarios/scenario.h"
#include "solver/simulation.h"

namespace demcal::solver {

class ScenarioCheckpoint {
 public:
  explicit ScenarioCheckpoint(const RunContext& context);

  std::function<void(std::ostream&)> save_state;
  // Reads what save_state wrote; returns false on a short or inconsistent read (then the run
  // starts over: load_state must leave the scenario's variables as they were, or reset).
  std::function<bool(std::istream&)> load_state;

  [[nodiscard]] bool enabled() const noexcept { return !path_.empty(); }
  // When a checkpoint exists and reads back, replaces `sim` by the resumed run (the fresh
  // one's options) and restores the scenario's state; true then. False: no (usable)
  // checkpoint, `sim` untouched.
  bool resume(std::unique_ptr<Simulation>& sim);
  [[nodiscard]] bool resumed() const noexcept { return resumed_; }
  [[nodiscard]] std::uint64_t loop_count() const noexcept { return loop_count_; }

  // For StepLoop: whether the interval has passed since the last checkpoint (or the start).
  [[nodiscard]] bool due() const;
  // Writes a checkpoint now; nullopt on success. After a failure it stops trying and the run
  // goes on without checkpoints (a checkpoint is insurance, not part of the result). All four
  // built-in scenarios opt in (rigid bodies are part of the Simulation's checkpoint).
  std::optional<CheckpointError> save(const Simulation& sim, std::uint64_t loop_count);

 private:
  const RunContext& context_;
  std::string path_;
  double interval_s_ = 300.0;
  std::string last_sim_file_;
  bool resumed_ = false, refused_ = false;
  std::uint64_t loop_count_ = 0;
  std::chrono::steady_clock::time_point last_;
};

// Removes a run's checkpoint files: `path`, its temporaries and its `path.sim-*` files.
void remove_checkpoint_files(const std::string& path);

}  // namespace demcal::solver
