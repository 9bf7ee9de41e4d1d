#pragma once
// Where points run. The job runner hands a PointJob to an Executor and collects
// PointCompletions; it never knows whether the point ran inline (tests), in a child process
// (the default: a crash of one point cannot take the others down) or on an MPI rank.
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "solver/scenarios/scenario.h"

namespace demcal::runner {

struct PointJob {
  std::int64_t point_id = 0;
  std::string scenario;
  solver::ParameterSet parameters;  // complete: resolve_parameters has run
  double timeout_s = 0.0;           // wall-clock limit of the run; 0: none
  int threads = 1;                  // OpenMP threads the solver may use
  // How those threads' rows are dealt out (solver::SimulationOptions::row_balance).
  solver::RowBalance row_balance = solver::RowBalance::kWork;
  // Snapshots (issue 8): when on and snapshot_path is set, the run writes its frames to that
  // HDF5 file (snapshot_capture.h); the runner later adds the series to it.
  solver::SnapshotSchedule snapshots;
  std::string snapshot_path;
  // Where the point's series file goes (the runner has made its folder); empty: the executor
  // returns the series in the result and the runner writes the file. When set, an executor
  // may write the file itself under a temporary name beside it (PointCompletion::series_file):
  // the runner renames it into place and commits the row after the rename.
  std::string series_path;
  bool sync_series = false;         // fdatasync the series file before reporting it
  // The point's checkpoint (a scenario whose Simulation can checkpoint saves it there every
  // checkpoint_interval_s of wall time, and resumes from it when it exists); empty: none.
  std::string checkpoint_path;
  double checkpoint_interval_s = 300.0;
};

struct PointCompletion {
  std::int64_t point_id = 0;
  // The scenario's output or error; a crash, a timeout or a lost worker arrive as
  // ScenarioError{kInternal} with a message that says which ("killed by signal 11 (SIGSEGV)").
  // An empty output until an executor fills it in (a Result has no empty state of its own).
  solver::ScenarioResult result = solver::ScenarioOutput{};
  double wall_time_s = 0.0;
  // The point did not run to an end through no fault of its own (the MPI rank running it was
  // lost): the runner puts it back in the queue instead of recording `result` as its error.
  bool retry = false;
  // The host the point ran on, for its provenance; empty: this host.
  std::string host{};
  // The series, already written by the worker to this temporary file (complete; synced if the
  // job asked); the result's series are then empty. Empty: the runner writes them.
  std::string series_file;
};

// The error of a point that something outside its scenario stopped: a crash, a timeout, a
// lost worker, a file the runner could not place.
inline solver::ScenarioError internal_error(std::string message) {
  solver::ScenarioError e;
  e.kind = solver::ScenarioError::Kind::kInternal;
  e.message = std::move(message);
  return e;
}

struct PointProgress {
  std::int64_t point_id = 0;
  double simulated_time = 0.0, end_time = 0.0;
  int checkpoints = 0;  // checkpoints the point has saved so far in this run
};

class Executor {
 public:
  virtual ~Executor() = default;
  // Points it can run at once; 0 when it has lost every worker it had (MPI) and cannot run any.
  [[nodiscard]] virtual int capacity() const = 0;
  [[nodiscard]] virtual int running() const = 0;
  // Starts the job; requires running() < capacity().
  virtual void start(PointJob job) = 0;
  // Waits up to timeout_s for at least one completion and returns all that are complete;
  // appends the latest progress of running points to *progress when given.
  virtual std::vector<PointCompletion> poll(double timeout_s, std::vector<PointProgress>* progress) = 0;
  // Stops every running point at once (second Ctrl-C); their completions are not reported.
  // Returns the ids of the points that were stopped.
  virtual std::vector<std::int64_t> kill_all() = 0;
};

}  // namespace demcal::runner
