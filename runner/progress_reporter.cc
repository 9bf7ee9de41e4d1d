#include "runner/progress_reporter.h"

#include <cmath>
#include <cstdio>
#include <string>

namespace demcal::runner {
namespace {

std::string format_duration(double s) {
  char buf[32];
  if (!std::isfinite(s) || s < 0) return "?";
  if (s < 90) {
    std::snprintf(buf, sizeof buf, "%.0f s", s);
  } else if (s < 5400) {
    std::snprintf(buf, sizeof buf, "%.0f min", s / 60);
  } else {
    std::snprintf(buf, sizeof buf, "%.1f h", s / 3600);
  }
  return buf;
}

double seconds_since(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}

}  // namespace

void ProgressReporter::report(const db::StateCounts& counts, const RunSummary& summary, int running,
                              const std::map<std::int64_t, PointProgress>& long_points, bool force) {
  if (!force && seconds_since(last_) < (options_.progress_bar ? 0.2 : options_.progress_interval_s)) return;
  const std::array<std::int64_t, 4> state{counts.done, counts.failed, counts.total(), running};
  if (running == 0 && state == last_state_ && !force) return;
  last_state_ = state;
  last_ = SteadyClock::now();
  const double elapsed = seconds_since(start_);
  const std::int64_t finished_here = summary.done + summary.failed + summary.cached;
  const double rate = elapsed > 0 ? static_cast<double>(finished_here) / elapsed : 0.0;
  const std::int64_t remaining = counts.queued + counts.running;
  char line[256];
  std::snprintf(line, sizeof line, "%lld/%lld done, %lld failed, %d running, %.2f points/s, ETA %s",
                static_cast<long long>(counts.done), static_cast<long long>(counts.total()),
                static_cast<long long>(counts.failed), running, rate,
                rate > 0 ? format_duration(static_cast<double>(remaining) / rate).c_str() : "?");
  std::string text = line;
  for (const auto& [id, p] : long_points) {
    if (p.end_time <= 0) continue;
    char part[96];
    std::snprintf(part, sizeof part, " | point %lld: t = %.3g of %.3g s", static_cast<long long>(id), p.simulated_time,
                  p.end_time);
    text += part;
  }
  if (options_.progress_bar) {
    const int width = 30;
    const double fraction = counts.total() > 0 ? static_cast<double>(counts.done + counts.failed + counts.cancelled) /
                                                     static_cast<double>(counts.total())
                                               : 0.0;
    const int filled = static_cast<int>(fraction * width);
    out_ << "\r[" << std::string(static_cast<std::size_t>(filled), '#')
         << std::string(static_cast<std::size_t>(width - filled), '.') << "] " << text << "\033[K" << std::flush;
    bar_drawn_ = true;
  } else {
    out_ << "progress: " << text << "\n" << std::flush;
  }
}

void ProgressReporter::finish() {
  if (bar_drawn_) out_ << "\n";
}

}  // namespace demcal::runner
