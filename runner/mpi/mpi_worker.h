#pragma once
// A worker rank: says hello (its cores), then runs the points rank 0 sends, each in a child
// process of a ProcessPool (so a point that crashes or exceeds --timeout is that point's
// error), and sends back each completion; heartbeats carry the progress of running points.
#include <iosfwd>

#include "runner/mpi/mpi_protocol.h"
#include "solver/scenarios/scenario_registry.h"

namespace demcal::runner::mpi {

enum class WorkerEnd { kStopped, kRankZeroSilent };

// Serves until rank 0 sends kStop (kStopped), or sends nothing for timeout_s (kRankZeroSilent:
// rank 0 is gone; the running points were killed).
WorkerEnd serve_points(const solver::ScenarioRegistry& registry, const Hello& hello, double timeout_s,
                       std::ostream& log);

// How often both sides send a heartbeat for a given timeout.
double heartbeat_interval(double timeout_s);

}  // namespace demcal::runner::mpi
