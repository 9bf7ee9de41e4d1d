#pragma once
// The progress lines (or the redrawn bar) of a queue run: points done, failed and running,
// the rate and an ETA, and how far each long point has got in simulated time.
#include <array>
#include <chrono>
#include <cstdint>
#include <map>
#include <ostream>

#include "db/store.h"
#include "runner/executor.h"
#include "runner/job_runner.h"

namespace demcal::runner {

class ProgressReporter {
 public:
  ProgressReporter(std::ostream& out, const RunOptions& options) : out_(out), options_(options) {}

  // At most every progress_interval_s (0.2 s for the bar) unless `force`; an idle runner
  // (`work` waiting for submissions) reports once, not every interval.
  void report(const db::StateCounts& counts, const RunSummary& summary, int running,
              const std::map<std::int64_t, PointProgress>& long_points, bool force);
  // Ends the bar's line, so what follows starts on a line of its own.
  void finish();

 private:
  using SteadyClock = std::chrono::steady_clock;
  std::ostream& out_;
  const RunOptions& options_;
  SteadyClock::time_point start_ = SteadyClock::now();
  SteadyClock::time_point last_ = SteadyClock::now() - std::chrono::hours(1);
  bool bar_drawn_ = false;
  std::array<std::int64_t, 4> last_state_{-1, -1, -1, -1};
};

}  // namespace demcal::runner
