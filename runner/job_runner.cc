#include "runner/job_runner.h"

#include <signal.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <ostream>
#include <thread>

#include "demcal_version.h"
#include "db/series_file.h"
#include "runner/scenario_catalog.h"

namespace demcal::runner {
namespace {

std::atomic<int> g_stop_requests{0};

extern "C" void on_stop_signal(int) { g_stop_requests.fetch_add(1); }

using SteadyClock = std::chrono::steady_clock;

double seconds_since(SteadyClock::time_point t) {
  return std::chrono::duration<double>(SteadyClock::now() - t).count();
}

std::vector<db::Series> to_db_series(const std::vector<solver::SeriesResult>& series) {
  std::vector<db::Series> out;
  for (const auto& s : series) {
    db::Series d;
    d.name = s.name;
    for (std::size_t c = 0; c < s.columns.size(); ++c) {
      d.columns.push_back({s.columns[c], c < s.units.size() ? s.units[c] : "", s.values.at(c)});
    }
    out.push_back(std::move(d));
  }
  return out;
}

db::Provenance to_db_provenance(const solver::ScenarioProvenance& p, const std::string& settings_json,
                                double wall_time_s) {
  db::Provenance d;
  d.demcal_version = DEMCAL_VERSION;
  d.git_commit = DEMCAL_GIT_COMMIT;
  d.solver_settings_json = settings_json;
  d.host = db::WorkerId::current().host;
  d.wall_time_s = p.wall_time > 0 ? p.wall_time : wall_time_s;
  d.particle_count = p.particles;
  d.rod_count = p.rods;
  d.dt = p.time_step;
  d.steps = p.steps;
  d.energy_error = p.energy_balance_error;
  d.stop_reason = p.stop_reason;
  return d;
}

std::string format_duration(double s) {
  char buf[32];
  if (!std::isfinite(s) || s < 0) return "?";
  if (s < 90) std::snprintf(buf, sizeof buf, "%.0f s", s);
  else if (s < 5400) std::snprintf(buf, sizeof buf, "%.0f min", s / 60);
  else std::snprintf(buf, sizeof buf, "%.1f h", s / 3600);
  return buf;
}

class ProgressReporter {
 public:
  ProgressReporter(std::ostream& out, const RunOptions& options) : out_(out), options_(options) {}

  void report(const db::StateCounts& counts, const RunSummary& summary, int running,
              const std::map<std::int64_t, PointProgress>& long_points, bool force) {
    if (!force && seconds_since(last_) < (options_.progress_bar ? 0.2 : options_.progress_interval_s)) return;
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
      std::snprintf(part, sizeof part, " | point %lld: t = %.3g of %.3g s", static_cast<long long>(id),
                    p.simulated_time, p.end_time);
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
  void finish() {
    if (bar_drawn_) out_ << "\n";
  }

 private:
  std::ostream& out_;
  const RunOptions& options_;
  SteadyClock::time_point start_ = SteadyClock::now();
  SteadyClock::time_point last_ = SteadyClock::now() - std::chrono::hours(1);
  bool bar_drawn_ = false;
};

}  // namespace

void install_stop_handlers() {
  struct sigaction action {};
  action.sa_handler = on_stop_signal;
  sigemptyset(&action.sa_mask);
  action.sa_flags = 0;  // no SA_RESTART: a wait in poll() ends at once
  sigaction(SIGINT, &action, nullptr);
  sigaction(SIGTERM, &action, nullptr);
}

RunSummary run_queue(db::Store& store, Executor& executor, const solver::ScenarioRegistry& registry,
                     const RunOptions& options, std::ostream& progress_out) {
  RunSummary summary;
  const db::WorkerId worker = db::WorkerId::current();
  struct Running {
    db::PointRow row;
    SteadyClock::time_point last_heartbeat;
  };
  std::map<std::int64_t, Running> running;
  std::map<std::int64_t, PointProgress> long_points;
  ProgressReporter reporter(progress_out, options);
  const std::atomic<int>& stop_requests = options.stop_requests != nullptr ? *options.stop_requests : g_stop_requests;
  auto stops = [&] { return stop_requests.load(); };

  auto fail_point = [&](const db::PointRow& row, const std::string& error) {
    if (auto s = store.fail(row.id, worker, error); !s) {
      progress_out << "warning: could not record failure of point " << row.id << ": " << s.error().message << "\n";
    }
    ++summary.failed;
    progress_out << "point " << row.id << " (study " << row.study_id << ", #" << row.idx << ") failed: " << error
                 << "\n";
  };

  // Claims one point and starts it; false when nothing is queued (or the store failed).
  auto claim_and_start = [&]() -> bool {
    auto claim = store.claim_next(worker, options.lease_s, options.study_id);
    if (!claim) {
      summary.fatal_error = claim.error().message;
      return false;
    }
    if (!claim->has_value()) return false;
    const db::PointRow row = **claim;
    const solver::ScenarioEntry* entry = registry.find(row.scenario);
    if (entry == nullptr) {
      fail_point(row, "unknown scenario '" + row.scenario + "' (this demcal does not have it)");
      return true;
    }
    if (options.use_cache) {
      auto cached = store.find_cached(row.config_hash);
      if (cached && cached->has_value() && (*cached)->id != row.id) {
        if (auto s = store.complete_from_cache(row.id, worker, (*cached)->id); s) {
          ++summary.cached;
          return true;
        }
      }
    }
    PointJob job;
    job.point_id = row.id;
    job.scenario = row.scenario;
    job.timeout_s = options.timeout_s;
    job.threads = options.threads_per_point;
    std::string error;
    if (!parse_parameters_json(row.parameters_json, &job.parameters, &error)) {
      fail_point(row, error);
      return true;
    }
    const std::unique_ptr<solver::Scenario> scenario = entry->factory();
    auto resolved = solver::resolve_parameters(*scenario, "", job.parameters);
    if (const auto* e = std::get_if<solver::ScenarioError>(&resolved)) {
      fail_point(row, e->message);
      return true;
    }
    job.parameters = std::get<solver::ParameterSet>(std::move(resolved));
    executor.start(std::move(job));
    running[row.id] = Running{row, SteadyClock::now()};
    return true;
  };

  auto store_completion = [&](PointCompletion& c) {
    auto it = running.find(c.point_id);
    if (it == running.end()) return;
    const db::PointRow row = it->second.row;
    running.erase(it);
    long_points.erase(c.point_id);
    if (auto* error = std::get_if<solver::ScenarioError>(&c.result)) {
      fail_point(row, error->message);
      return;
    }
    auto& output = std::get<solver::ScenarioOutput>(c.result);
    std::string series_path;
    // A results folder that cannot take the file (unwritable, disk full) is not the point's
    // fault: the runner stops with the reason and puts the point back, so a later run
    // resumes once the folder is fixed. A series the writer refuses is the point's fault.
    auto stop_on_folder = [&](const std::string& what) {
      summary.fatal_error = "cannot store the series file of point " + std::to_string(row.id) + ": " + what;
      if (auto s = store.release(row.id, worker); !s) {
        progress_out << "warning: could not put point " << row.id << " back: " << s.error().message << "\n";
      }
    };
    if (!output.series.empty()) {
      auto path = store.series_path_for(row.study_id, row.id);
      if (!path) {
        stop_on_folder(path.error().message);
        return;
      }
      if (auto s = db::write_series_file(*path, to_db_series(output.series)); !s) {
        if (s.error().kind == db::DbErrorKind::io) {
          stop_on_folder(s.error().message);
        } else {
          fail_point(row, "cannot write its series file: " + s.error().message);
        }
        return;
      }
      series_path = *path;
    }
    std::vector<db::ResultValue> results;
    for (const auto& s : output.scalars) results.push_back({s.name, s.value, s.unit});
    auto status = store.complete(row.id, worker, results,
                                 to_db_provenance(output.provenance, row.parameters_json, c.wall_time_s), series_path);
    if (!status) {
      if (status.error().kind == db::DbErrorKind::lease_lost) {
        progress_out << "point " << row.id << ": result discarded, the point was cancelled or taken over ("
                     << status.error().message << ")\n";
      } else {
        summary.fatal_error = status.error().message;
        (void)store.release(row.id, worker);  // back in the queue if the store still takes it
      }
      if (!series_path.empty()) std::filesystem::remove(series_path);
      return;
    }
    if (!row.checkpoint_path.empty()) std::filesystem::remove(row.checkpoint_path);
    ++summary.done;
  };

  bool announced_stop = false;
  auto last_reclaim = SteadyClock::now() - std::chrono::hours(1);
  while (summary.fatal_error.empty()) {
    const bool stopping = stops() > 0;
    if (stopping && !announced_stop) {
      announced_stop = true;
      summary.interrupted = true;
      progress_out << "\nstopping: no new points; waiting for " << executor.running()
                   << " running point(s) to finish (Ctrl-C again stops them and puts them back)\n";
    }
    if (stops() > 1 && executor.running() > 0) {
      for (std::int64_t id : executor.kill_all()) {
        if (auto s = store.release(id, worker); !s) {
          progress_out << "warning: could not put point " << id << " back: " << s.error().message << "\n";
        }
        running.erase(id);
      }
      break;
    }
    if (!stopping) {
      while (executor.running() < executor.capacity() && claim_and_start()) {
      }
      if (!summary.fatal_error.empty()) break;
    }
    if (executor.running() == 0) {
      if (stopping) break;
      auto counts = store.counts(options.study_id);
      if (!counts) {
        summary.fatal_error = counts.error().message;
        break;
      }
      reporter.report(*counts, summary, 0, long_points, false);
      if (counts->queued > 0) continue;  // claimed by others in between, or became queued
      if (!options.keep_waiting && counts->running == 0) break;
      // Points leased to other workers (or nothing at all, for `work`): wait, and take back
      // the leases of workers that died.
      if (seconds_since(last_reclaim) >= options.idle_poll_s) {
        if (auto r = store.reclaim(); !r) summary.fatal_error = r.error().message;
        last_reclaim = SteadyClock::now();
      }
      std::this_thread::sleep_for(std::chrono::duration<double>(options.idle_poll_s));
      continue;
    }
    std::vector<PointProgress> progress;
    auto completions = executor.poll(0.5, &progress);
    for (const PointProgress& p : progress) long_points[p.point_id] = p;
    for (PointCompletion& c : completions) store_completion(c);
    for (auto& [id, r] : running) {
      if (seconds_since(r.last_heartbeat) < options.heartbeat_s) continue;
      r.last_heartbeat = SteadyClock::now();
      if (auto s = store.heartbeat(id, worker, options.lease_s); !s) {
        progress_out << "warning: heartbeat of point " << id << " failed: " << s.error().message << "\n";
      }
    }
    if (auto counts = store.counts(options.study_id)) {
      reporter.report(*counts, summary, executor.running(), long_points, !completions.empty() && options.progress_bar);
    }
  }
  if (!summary.fatal_error.empty()) {
    // The store failed (disk full, say): what runs cannot be stored, so stop it and put it back.
    for (std::int64_t id : executor.kill_all()) (void)store.release(id, worker);
  }
  reporter.finish();
  return summary;
}

}  // namespace demcal::runner
