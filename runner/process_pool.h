#pragma once
// The default executor: each point runs in a child process of its own (fork), which sends its
// progress and its result back over a pipe and exits. A point that segfaults, aborts or runs out
// of memory kills only its child; the pool reports it as that point's error and goes on.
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
