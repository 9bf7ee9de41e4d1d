#pragma once
// The default executor: points run in long-lived worker child processes (fork), at most
// `slots` of them, each running one point at a time from jobs the pool sends over a socket
// pair; a worker sends back progress, checkpoint notices, its series file (written under a
// temporary name, so the flushes of several workers overlap) and the result, then waits for
// the next job. A point that segfaults, aborts or runs out of memory kills only its worker:
// the pool reports it as that point's error and starts a fresh worker for the next point. A
// point past its timeout has its worker killed the same way.
#include <memory>

#include "runner/executor.h"
#include "solver/scenarios/scenario_registry.h"

namespace demcal::runner {

class ProcessPool final : public Executor {
 public:
  // `registry` must outlive the pool; `slots` is the number of points run at once.
  ProcessPool(const solver::ScenarioRegistry& registry, int slots);
  ~ProcessPool() override;  // kills and reaps children still running
  ProcessPool(const ProcessPool&) = delete;
  ProcessPool& operator=(const ProcessPool&) = delete;

  [[nodiscard]] int capacity() const override;
  [[nodiscard]] int running() const override;
  void start(PointJob job) override;
  std::vector<PointCompletion> poll(double timeout_s, std::vector<PointProgress>* progress) override;
  std::vector<std::int64_t> kill_all() override;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// Runs one job in this process (what a child does, and what the inline executor does).
solver::ScenarioResult run_job(const solver::ScenarioRegistry& registry, const PointJob& job,
                               const solver::RunContext& context);

}  // namespace demcal::runner
