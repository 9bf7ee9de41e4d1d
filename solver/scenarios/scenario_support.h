#pragma once
// What the scenarios share: turning the flat parameters into SimulationOptions and a packed
// block, refusals that name their parameters, the step loop that honours the caller's
// cancel flag and progress callback and watches for divergence, and the provenance record.
// Internal to solver/scenarios/ (the runner sees scenario.h and scenario_registry.h only).
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "solver/scenarios/common_params.h"
#include "solver/scenarios/scenario.h"
#include "solver/simulation.h"

namespace demcal::solver {

// A refusal before the run, naming the parameters: "depth_of_cut, workpiece_height: ...".
[[nodiscard]] ScenarioError refuse(std::vector<std::string> names, const std::string& rule);
[[nodiscard]] ScenarioError refuse(const ParameterError& error);

// num(v), the short decimal form of a number for messages: solver/parameter_error.h.

// Re-resolves `given` against the scenario's declarations (defaults for what is missing,
// refusal of unknown or out-of-range names), so run() never trusts its caller blindly.
[[nodiscard]] Result<ParameterSet, ScenarioError> complete(const Scenario& scenario, const ParameterSet& given);

// Material, rods, contact, heat and time-step safety from the shared names; names the
// scenario did not declare keep SimulationOptions' defaults. With max_strain_radius > 0 the
// rods' rupture strain is max_strain scaled to particle_radius (rod_law.h); refused when the
// scaled strain does not exceed yield_strain. The threads and how their rows are dealt out
// are the caller's (RunContext), not the study's: they change results at round-off only.
[[nodiscard]] Result<SimulationOptions, ScenarioError> material_options(const ParamValues& v, int threads,
                                                                        RowBalance balance = RowBalance::kWork);

// An axis-aligned box of material [m] to fill with spheres.
struct Box {
  double x0 = 0, y0 = 0, z0 = 0;
  double x1 = 0, y1 = 0, z1 = 0;
};

struct PackedBlock {
  Particles particles;
  double packing_fraction = 0;   // solid share of the box the spheres stand for
  double lattice_constant = 0;   // fcc only [m], else 0
  std::string packing;           // "fcc" or "inflated"
  // Pairs closer than (1 + this) (r_i + r_j) get a rod. fcc spheres touch exactly; a random
  // packing frozen at a wall-pressure threshold leaves near-contacts a few percent apart, and
  // bonding only the touching ones gives under 6 rods per sphere: a floppy network.
  double gap_tolerance = 1e-3;
};

// The most particles one packed block may hold (some 2 GiB with its rods and neighbour
// lists); pack_box refuses a larger one by name before allocating.
inline constexpr std::size_t kMaxParticles = 2000000;
// The most steps one StepLoop runs (at a microsecond a step, some twelve days).
inline constexpr std::uint64_t kMaxSteps = 1000000000;

// The refusals pack_box makes before it allocates, so check() can make them without packing:
// more particles than kMaxParticles, an fcc box thinner than one lattice cell, an unknown
// packing.
[[nodiscard]] std::optional<ScenarioError> box_refusal(const ParamValues& v, const Box& box);

// What the solver would refuse about the material, rods, contacts and time step:
// material_options(), then the options' own validation (validate(SimulationOptions), as
// Simulation::create makes it), for check().
[[nodiscard]] std::optional<ScenarioError> material_refusal(const ParamValues& v);

// The start of every check(): re-resolves the set (complete()), then the scenario's own
// refusals `specimen` (its geometry; may be empty), the box it packs, and the material.
[[nodiscard]] std::optional<ScenarioError> check_before_run(
    const Scenario& scenario, const ParameterSet& given,
    const std::function<std::optional<ScenarioError>(const ParamValues&)>& specimen,
    const std::function<Box(const ParamValues&)>& box);

// Fills `box` with spheres of particle_radius by the chosen packing. fcc: the lattice from
// the box's lower corner (packing_fcc.h). Refuses what box_refusal() refuses.
[[nodiscard]] Result<PackedBlock, ScenarioError> pack_box(const ParamValues& v, const Box& box);

// Drives the solver for a scenario: after every step the scenario's own per-step work
// (sampling the striker's or the tool's loads, the particles now and then), and every
// `check_interval` steps the cancel flag, the progress callback, the divergence checks (as
// Simulation::run does) and the stop test.
//
// A scenario whose per-step work reads only the rigid bodies gives it as observe_step, and
// says through full_state_at (steps known in advance) and state_wanted (from the bodies'
// positions) at which steps after_step must see the whole state: the steps between go to the
// solver in one call (Simulation::advance with a recorder and a stop test), one parallel
// region instead of one per step, with the same results. With none of the three, after_step
// runs after every step, each step its own call.
struct LoopOutcome {
  bool ok = true;                  // false: diverged or cancelled (see error)
  ScenarioError error;             // when !ok
  std::string stop_reason;         // "end_time", "stop_condition: ..." when ok
  double wall_time = 0;            // [s]
};
class ScenarioCheckpoint;
class StepLoop {
 public:
  StepLoop(Simulation& sim, const RunContext& context, double end_time) : sim_(sim), context_(context), end_time_(end_time) {}
  std::uint64_t check_interval = 200;
  // Called after each step (e.g. to move a clamp or record a sample); stopping is stop_when's
  // job. With observe_step: only after the steps that full_state_at names or state_wanted
  // asks for.
  std::function<void()> after_step;
  // Simulation::StepRecorder: reads the bodies only (their loads of the step final); no
  // thread waits for it. Unset: nothing read every step.
  std::function<void(std::uint64_t step, double time)> observe_step;
  // Simulation::StepStopTest: from the bodies' positions of the step only (not their loads,
  // which come later), whether after_step must see this step; the threads wait for its
  // answer before their kicks. Unset: never (and nothing to wait for).
  std::function<bool(std::uint64_t step, double time)> state_wanted;
  // Whether after_step must see the state after step `step` (a step count, as
  // Simulation::steps() reads after it). Unset: no step but those state_wanted asks for.
  std::function<bool(std::uint64_t step)> full_state_at;
  // Tested every check_interval steps; a non-empty string stops the run with that reason.
  std::function<std::string()> stop_when;
  // When set (and enabled), checkpoints are taken at check steps once its interval has passed,
  // and a resumed run continues the loop's step count where it stopped.
  ScenarioCheckpoint* checkpoint = nullptr;
  LoopOutcome run();

 private:
  Simulation& sim_;
  const RunContext& context_;
  double end_time_;
};

// The provenance record of a finished run.
[[nodiscard]] ScenarioProvenance provenance_of(const Simulation& sim, const LoopOutcome& outcome);

// Builds a series from columns of equal length.
[[nodiscard]] SeriesResult make_series(std::string name, std::vector<std::string> columns,
                                       std::vector<std::string> units, std::vector<std::vector<double>> values);

// Union-find over the intact rods among `members` (all particles when empty): the sizes of the
// connected pieces, largest first.
[[nodiscard]] std::vector<std::size_t> piece_sizes(const Simulation& sim, const std::vector<std::uint8_t>& member);

}  // namespace demcal::solver
