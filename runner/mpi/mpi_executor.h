#pragma once
// The executor on rank 0 (issue 7): points go to worker ranks, one per free slot, the rank
// with the most free slots first, so a rank gets its next point as soon as it returns one
// (uneven point costs balance themselves). A worker that sends nothing for the timeout is
// taken as lost: its points come back with `retry` set (the runner puts them back in the
// queue) and it gets no more; if it speaks again it is told to stop.
//
// All MPI calls of rank 0 happen on one thread of the executor's own (MPI_THREAD_SERIALIZED),
// so heartbeats, liveness checks and receiving go on while the runner's thread is busy in
// the database; start/poll/kill_all only queue messages and take what has arrived.
#include <cstdint>
#include <iosfwd>
#include <memory>
#include <string>

#include "runner/executor.h"
#include "runner/mpi_backend.h"

namespace demcal::runner::mpi {

class MpiExecutor final : public Executor {
 public:
  // Starts the communication thread; the worker ranks are 1 .. world_size - 1. Lost and
  // returning ranks are reported on `log`, from the caller's thread (in poll).
  MpiExecutor(int world_size, const MpiSettings& settings, std::ostream& log);
  // Tells every worker rank to stop and waits (at most 5 s) until the messages are out.
  ~MpiExecutor() override;
  MpiExecutor(const MpiExecutor&) = delete;
  MpiExecutor& operator=(const MpiExecutor&) = delete;

  // Waits until every worker said hello (at most the timeout; a silent one is lost), splits
  // each rank's cores for `points` waiting points (0: unknown) and sends the configuration.
  void configure(std::int64_t points);
  [[nodiscard]] std::string describe() const;
  // How many worker ranks were taken as lost.
  [[nodiscard]] int lost_ranks() const;

  [[nodiscard]] int capacity() const override;
  [[nodiscard]] int running() const override;
  void start(PointJob job) override;
  std::vector<PointCompletion> poll(double timeout_s, std::vector<PointProgress>* progress) override;
  std::vector<std::int64_t> kill_all() override;

  struct Impl;

 private:
  std::unique_ptr<Impl> impl_;
};

}  // namespace demcal::runner::mpi
