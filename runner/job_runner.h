#pragma once
// Drains the queue: claims points, runs them on an Executor, stores what comes back, keeps
// the leases alive, and stops gracefully. Used by `demcal run` (until the study is finished)
// and `demcal work` (and then waits for more).
#include <atomic>
#include <cstdint>
#include <iosfwd>
#include <optional>
#include <string>

#include "db/store.h"
#include "runner/executor.h"
#include "solver/scenarios/scenario_registry.h"

namespace demcal::runner {

struct RunOptions {
  std::optional<std::int64_t> study_id;  // only this study's points; nullopt: any
  bool keep_waiting = false;    // `work`: when the queue is empty, wait for new submissions
  bool use_cache = true;        // false (--no-cache): run even if the same config is done
  double timeout_s = 0.0;       // per point wall-clock limit; 0: none
  double lease_s = 120.0;       // a claim lasts this long without a heartbeat
  double heartbeat_s = 10.0;    // how often running points' leases are renewed
  double idle_poll_s = 1.0;     // how often an idle runner looks for work (or for others' points)
  int threads_per_point = 1;
  // kMeasured (--balance measured): a point's threads deal their rows by measured busy time;
  // faster on several threads per point, reproducible to round-off rather than to the bit.
  solver::RowBalance row_balance = solver::RowBalance::kWork;
  // A point running longer than this (wall time) checkpoints itself beside the database, and
  // a point taken over resumes from its last checkpoint (scenarios that can checkpoint).
  double checkpoint_interval_s = 300.0;
  // Flush each series file (fdatasync, then the folder after the rename) before its row is
  // committed: survives a power loss, at one or two disk flushes per point. Off, a finished
  // result still survives kill -9 of the runner (docs/architecture.md, "Durability").
  bool sync_series = false;
  bool progress_bar = false;    // a redrawn bar (stderr is a terminal) instead of plain lines
  double progress_interval_s = 2.0;  // plain progress lines at most this often
  // Stop requests: 1 = finish running points and stop, 2 = stop them now and put them back.
  // nullptr: the counter the SIGINT/SIGTERM handlers of install_stop_handlers() increment.
  const std::atomic<int>* stop_requests = nullptr;
};

struct RunSummary {
  std::int64_t done = 0;    // points this runner completed by running them
  std::int64_t failed = 0;  // points this runner recorded as failed
  std::int64_t cached = 0;  // points completed from the cache
  bool interrupted = false; // stopped by Ctrl-C / SIGTERM
  std::string fatal_error;  // the store failed: the runner stopped (points were put back)
};

// Runs until the queue (of the study) is empty and no point of it is leased to a live worker,
// or until interrupted: the first SIGINT/SIGTERM stops claiming and lets running points
// finish, a second one stops them and puts them back in the queue.
RunSummary run_queue(db::Store& store, Executor& executor, const solver::ScenarioRegistry& registry,
                     const RunOptions& options, std::ostream& progress);

// Installs the SIGINT/SIGTERM handlers whose counter run_queue watches by default.
void install_stop_handlers();

}  // namespace demcal::runner
