#include "runner/inline_executor.h"

#include <chrono>
#include <utility>

#include "runner/process_pool.h"

namespace demcal::runner {

void InlineExecutor::start(PointJob job) {
  const auto t0 = std::chrono::steady_clock::now();
  solver::RunContext context;
  context.threads = job.threads;
  context.row_balance = job.row_balance;
  solver::CheckpointSettings checkpoint;
  if (!job.checkpoint_path.empty()) {
    checkpoint.path = job.checkpoint_path;
    checkpoint.interval_s = job.checkpoint_interval_s;
    context.checkpoint = &checkpoint;
  }
  PointCompletion c;
  c.point_id = job.point_id;
  c.result = run_job(registry_, job, context);
  c.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  finished_.push_back(std::move(c));
}

std::vector<PointCompletion> InlineExecutor::poll(double, std::vector<PointProgress>*) {
  return std::exchange(finished_, {});
}

std::vector<std::int64_t> InlineExecutor::kill_all() {
  std::vector<std::int64_t> ids;
  for (const auto& c : finished_) ids.push_back(c.point_id);
  finished_.clear();
  return ids;
}

}  // namespace demcal::runner
