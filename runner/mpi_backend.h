#pragma once
// demcal's MPI back end (issue 7) as the commands see it. No mpi.h here: the commands build
// the same with and without MPI (DEMCAL_MPI), and only runner/mpi/ talks MPI.
//
// Rank 0 runs the command (it alone opens the database and owns the queue); every other rank
// is a worker that receives a point's resolved parameters, runs it in a child process of its
// own (as ProcessPool does: a crash of the point is that point's error, not the rank's end) and
// sends back its scalars, provenance and series. docs/scaling.md says how to choose ranks.
#include <cstdint>
#include <functional>
#include <iosfwd>
#include <string>

#include "runner/executor.h"
#include "solver/scenarios/scenario_registry.h"

namespace demcal::runner {

// True when this demcal was built with MPI.
bool mpi_built();

struct MpiSettings {
  // A worker rank that sends nothing for this long is taken as lost: its points go back to
  // the queue and it gets no more. A worker that hears nothing from rank 0 for this long
  // stops. Both sides send a heartbeat every timeout / 8 (at most every 2 s).
  double timeout_s = 60.0;
  int jobs = 0;     // points run at once per worker rank; 0: choose (runner/parallelism.h)
  int threads = 0;  // solver threads per point; 0: choose
};

// What rank 0's part of a command gets.
class MpiCluster {
 public:
  virtual ~MpiCluster() = default;
  [[nodiscard]] virtual int worker_ranks() const = 0;
  // The executor over the worker ranks; call it once. `points` (0: unknown) is how many points
  // wait, for the split of each rank's cores into points at once x threads (choose_split).
  // Waits (up to the timeout) until every worker has said which cores it has.
  virtual Executor& executor(std::int64_t points) = 0;
  // One line per worker rank: rank, host, pid, cores, points at once x threads.
  [[nodiscard]] virtual std::string describe() const = 0;
};

// Initialises MPI. On rank 0 calls `rank0` and returns its exit status, after telling the
// workers to stop; on every other rank serves points until rank 0 says stop, and returns 0.
// Fewer than 2 ranks, or a demcal built without MPI: says why on `log` and returns 2.
int run_with_mpi(const MpiSettings& settings, const solver::ScenarioRegistry& registry,
                 const std::function<int(MpiCluster&)>& rank0, std::ostream& log);

}  // namespace demcal::runner
