#pragma once
// An executor that runs each point at once in the calling process: for tests, and for a
// caller that wants no child processes (no crash isolation: a segfault takes the caller down).
#include <vector>

#include "runner/executor.h"
#include "solver/scenarios/scenario_registry.h"

namespace demcal::runner {

class InlineExecutor final : public Executor {
 public:
  explicit InlineExecutor(const solver::ScenarioRegistry& registry) : registry_(registry) {}
  [[nodiscard]] int capacity() const override { return 1; }
  [[nodiscard]] int running() const override { return static_cast<int>(finished_.size()); }
  void start(PointJob job) override;
  std::vector<PointCompletion> poll(double timeout_s, std::vector<PointProgress>* progress) override;
  std::vector<std::int64_t> kill_all() override;

 private:
  const solver::ScenarioRegistry& registry_;
  std::vector<PointCompletion> finished_;
};

}  // namespace demcal::runner
