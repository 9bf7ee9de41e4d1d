// run_with_mpi: MPI's start and end, the cores of each worker rank, and the split of roles
// (rank 0 runs the command with an MpiExecutor, the others serve points).
#include <mpi.h>
#include <sched.h>
#include <unistd.h>

#include <cstdlib>
#include <cstring>
#include <iostream>
#include <ostream>
#include <vector>

#include "runner/mpi/mpi_executor.h"
#include "runner/mpi/mpi_worker.h"
#include "runner/mpi_backend.h"
#include "runner/parallelism.h"

namespace demcal::runner {
namespace {

// The cores this worker rank may use: its share of the cores it can run on, shared with
// the other worker ranks on the same node that have the same affinity mask (no binding: all
// of the node's worker ranks; --bind-to core: none; --bind-to socket: those of the socket).
// Collective over MPI_COMM_WORLD (every rank calls it).
int cores_of_this_rank(int world_rank) {
  MPI_Comm node = MPI_COMM_NULL;
  MPI_Comm_split_type(MPI_COMM_WORLD, MPI_COMM_TYPE_SHARED, world_rank, MPI_INFO_NULL, &node);
  int node_size = 1;
  MPI_Comm_size(node, &node_size);
  struct Entry {
    int world_rank;
    cpu_set_t mask;
  };
  Entry mine{};
  mine.world_rank = world_rank;
  CPU_ZERO(&mine.mask);
  ::sched_getaffinity(0, sizeof mine.mask, &mine.mask);
  std::vector<Entry> all(static_cast<std::size_t>(node_size));
  MPI_Allgather(&mine, sizeof(Entry), MPI_BYTE, all.data(), sizeof(Entry), MPI_BYTE, node);
  MPI_Comm_free(&node);
  int sharing = 0;
  for (const Entry& e : all) {
    if (e.world_rank != 0 && CPU_EQUAL(&e.mask, &mine.mask)) ++sharing;
  }
  return std::max(1, available_cores() / std::max(1, sharing));
}

class Cluster final : public MpiCluster {
 public:
  Cluster(int world_size, const MpiSettings& settings, std::ostream& log)
      : world_size_(world_size), executor_(world_size, settings, log) {}
  int worker_ranks() const override { return world_size_ - 1; }
  Executor& executor(std::int64_t points) override {
    if (!configured_) executor_.configure(points);
    configured_ = true;
    return executor_;
  }
  std::string describe() const override { return executor_.describe(); }
  int lost_ranks() const { return executor_.lost_ranks(); }

 private:
  int world_size_;
  bool configured_ = false;
  mpi::MpiExecutor executor_;
};

}  // namespace

bool mpi_built() { return true; }

int run_with_mpi(const MpiSettings& settings, const solver::ScenarioRegistry& registry,
                 const std::function<int(MpiCluster&)>& rank0, std::ostream& log) {
  int initialized = 0;
  MPI_Initialized(&initialized);
  int provided = MPI_THREAD_SINGLE;
  if (initialized == 0) MPI_Init_thread(nullptr, nullptr, MPI_THREAD_SERIALIZED, &provided);
  else MPI_Query_thread(&provided);
  // An error of a send or receive returns to us (a lost peer is ours to handle), instead of
  // the default that aborts the whole job.
  MPI_Comm_set_errhandler(MPI_COMM_WORLD, MPI_ERRORS_RETURN);
  int rank = 0, size = 1;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  if (size < 2 || provided < MPI_THREAD_SERIALIZED) {
    if (rank == 0) {
      if (size < 2) {
        log << "demcal: --mpi needs at least 2 ranks (rank 0 keeps the database and the queue, the others run "
               "points), e.g. mpirun -np 3 demcal run --mpi\n";
      } else {
        log << "demcal: --mpi: this MPI library does not provide MPI_THREAD_SERIALIZED\n";
      }
    }
    MPI_Finalize();
    return 2;
  }
  const int cores = cores_of_this_rank(rank);
  int status = 0;
  if (rank == 0) {
    int lost = 0;
    {
      Cluster cluster(size, settings, log);  // its destructor tells the workers to stop
      status = rank0(cluster);
      lost = cluster.lost_ranks();
    }
    if (lost > 0) {
      // MPI_Finalize waits for every rank, the dead one too (OpenMPI 4.1 hangs there, as do
      // the surviving workers): the work is stored, so end the job instead.
      log << "demcal: " << lost << " worker rank(s) were lost: ending the MPI job with MPI_Abort (exit status "
          << status << "); the results are stored\n"
          << std::flush;
      std::cout << std::flush;
      MPI_Abort(MPI_COMM_WORLD, status);
      std::_Exit(status);
    }
  } else {
    mpi::Hello hello;
    hello.cores = cores;
    hello.pid = ::getpid();
    char host[256] = {0};
    ::gethostname(host, sizeof host - 1);
    hello.host = host;
    if (mpi::serve_points(registry, hello, settings.timeout_s, log) == mpi::WorkerEnd::kRankZeroSilent) {
      // Its peer is gone: MPI_Finalize could wait for it forever.
      log << std::flush;
      std::_Exit(3);
    }
  }
  MPI_Finalize();
  return status;
}

}  // namespace demcal::runner
