#include "runner/job_runner.h"

#include <signal.h>
#include <unistd.h>

#include <array>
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
#include "db/snapshot_file.h"
#include "runner/point_files.h"
#include "runner/scenario_catalog.h"
#include "runner/snapshot_capture.h"

namespace demcal::runner {
namespace {

std::atomic<int> g_stop_requests{0};

extern "C" void on_stop_signal(int) { g_stop_requests.fetch_add(1); }

using SteadyClock = std::chrono::steady_clock;

double seconds_since(SteadyClock::time_point t) {
  return std::chrono::duration<double>(SteadyClock::now() - t).count();
}

db::Provenance to_db_provenance(const solver::ScenarioProvenance& p, const std::string& settings_json,
                                double wall_time_s, const std::string& host) {
  db::Provenance d;
  d.demcal_version = DEMCAL_VERSION;
  d.git_commit = DEMCAL_GIT_COMMIT;
  d.solver_settings_json = settings_json;
  d.host = host.empty() ? db::WorkerId::current().host : host;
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
    // An idle runner (`work` waiting for submissions) reports once, not every interval.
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
  std::array<std::int64_t, 4> last_state_{-1, -1, -1, -1};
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
    std::string snapshot_path;  // the child's snapshot file, "" without snapshots
    std::string checkpoint_path;  // where the point checkpoints (removed once it is done)
    bool checkpoint_recorded = false;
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
    // A point that wants snapshots takes only a cached original with the same schedule (its
    // file holds the frames); else it runs, though its results would be the cached ones.
    if (options.use_cache) {
      auto cached = store.find_cached(row.config_hash, row.snapshots);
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
    job.sync_series = options.sync_series;
    job.checkpoint_interval_s = options.checkpoint_interval_s;
    auto series_place = store.series_path_for(row.study_id, row.id);
    if (!series_place) {
      // A results folder that cannot be made (read-only, full) is not the point's fault: stop
      // with the reason and put the point back, as for a series file that cannot be stored.
      summary.fatal_error = "cannot store the series file of point " + std::to_string(row.id) + ": " +
                            series_place.error().message;
      if (auto s = store.release(row.id, worker); !s) {
        progress_out << "warning: could not put point " << row.id << " back: " << s.error().message << "\n";
      }
      return false;
    }
    if (!row.snapshots.empty()) {
      auto schedule = parse_snapshot_schedule(row.snapshots);
      if (!schedule) {
        fail_point(row, "snapshots: '" + row.snapshots + "' is neither every=N nor frames=N");
        return true;
      }
      job.snapshots = *schedule;
      // Named for this (the parent) process, so remove_stale_series_temporaries keeps it while
      // this runner lives, and removes it once this runner is gone. The series then go into
      // that file by the runner (series_path stays empty), not into a worker's own file.
      job.snapshot_path = *series_place + ".tmp-" + std::to_string(::getpid()) + "-snap";
    } else {
      job.series_path = *series_place;
    }
    // A point taken over resumes from the checkpoint its former holder recorded.
    if (!row.checkpoint_path.empty()) {
      job.checkpoint_path = row.checkpoint_path;
    } else if (auto path = store.checkpoint_path_for(row.study_id, row.id)) {
      job.checkpoint_path = *path;
    }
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
    const std::string snapshot_path = job.snapshot_path;
    const std::string job_checkpoint = job.checkpoint_path;
    executor.start(std::move(job));
    running[row.id] = Running{row, SteadyClock::now(), snapshot_path, job_checkpoint, false};
    return true;
  };

  auto store_completion = [&](PointCompletion& c) {
    auto it = running.find(c.point_id);
    if (it == running.end()) return;
    const db::PointRow row = it->second.row;
    const std::string snapshot_path = it->second.snapshot_path;
    const std::string checkpoint_path = it->second.checkpoint_path;
    running.erase(it);
    long_points.erase(c.point_id);
    std::error_code no_throw;
    const bool has_snapshots = !snapshot_path.empty() && std::filesystem::exists(snapshot_path, no_throw);
    if (c.retry) {
      // Lost with its worker (an MPI rank that died): back to the queue for another worker.
      if (has_snapshots) std::filesystem::remove(snapshot_path, no_throw);
      const std::string why = std::holds_alternative<solver::ScenarioError>(c.result)
                                  ? std::get<solver::ScenarioError>(c.result).message
                                  : std::string("its worker was lost");
      if (auto s = store.release(row.id, worker); !s) {
        progress_out << "warning: could not put point " << row.id << " back: " << s.error().message << "\n";
      } else {
        progress_out << "point " << row.id << " goes back to the queue: " << why << "\n";
      }
      return;
    }
    if (auto* error = std::get_if<solver::ScenarioError>(&c.result)) {
      if (has_snapshots) std::filesystem::remove(snapshot_path, no_throw);
      if (!c.series_file.empty()) std::filesystem::remove(c.series_file, no_throw);
      fail_point(row, error->message);
      // A failed point starts over when retried: its checkpoint may be what failed it.
      remove_point_checkpoint(checkpoint_path);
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
    if (!c.series_file.empty() || !output.series.empty() || has_snapshots) {
      auto path = store.series_path_for(row.study_id, row.id);
      if (!path) {
        if (has_snapshots) std::filesystem::remove(snapshot_path, no_throw);
        stop_on_folder(path.error().message);
        return;
      }
      // Renamed into place only when complete; the row that names it is committed after.
      if (!c.series_file.empty()) {
        if (auto s = install_series_file(c.series_file, *path, options.sync_series); !s) {
          std::filesystem::remove(c.series_file, no_throw);
          if (s.error().kind == db::DbErrorKind::io) {
            stop_on_folder(s.error().message);
          } else {
            fail_point(row, "cannot install its series file: " + s.error().message);
          }
          return;
        }
      } else {
        db::SeriesWriteOptions write_options;
        write_options.sync_file = write_options.sync_directory = options.sync_series;
        if (has_snapshots) write_options.base_file = snapshot_path;
        if (auto s = db::write_series_file(*path, to_db_series(output.series), write_options); !s) {
          if (has_snapshots) std::filesystem::remove(snapshot_path, no_throw);
          if (s.error().kind == db::DbErrorKind::io) {
            stop_on_folder(s.error().message);
          } else {
            fail_point(row, "cannot write its series file: " + s.error().message);
          }
          return;
        }
      }
      series_path = *path;
      if (has_snapshots) {
        if (auto x = db::write_xdmf(*path, std::filesystem::path(*path).replace_extension(".xdmf").string()); !x) {
          fail_point(row, "cannot write its XDMF file: " + x.error().message);
          return;
        }
      }
    }
    std::vector<db::ResultValue> results;
    for (const auto& s : output.scalars) results.push_back({s.name, s.value, s.unit});
    auto status = store.complete(row.id, worker, results,
                                 to_db_provenance(output.provenance, row.parameters_json, c.wall_time_s, c.host), series_path);
    if (!status) {
      if (status.error().kind == db::DbErrorKind::lease_lost) {
        progress_out << "point " << row.id << ": result discarded, the point was cancelled or taken over ("
                     << status.error().message << ")\n";
      } else {
        summary.fatal_error = status.error().message;
        (void)store.release(row.id, worker);  // back in the queue if the store still takes it
      }
      if (!series_path.empty()) {
        std::error_code ec;
        std::filesystem::remove(series_path, ec);
        std::filesystem::remove(std::filesystem::path(series_path).replace_extension(".xdmf"), ec);
      }
      return;
    }
    remove_point_checkpoint(checkpoint_path);
    ++summary.done;
  };

  // Series temporaries of writers of this host that died mid-write (a killed runner's workers).
  if (auto removed = db::remove_stale_series_temporaries(store.results_dir()); !removed) {
    progress_out << "warning: " << removed.error().message << "\n";
  }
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
        if (auto r = running.find(id); r != running.end() && !r->second.snapshot_path.empty()) {
          std::error_code ec;
          std::filesystem::remove(r->second.snapshot_path, ec);
        }
        running.erase(id);
      }
      break;
    }
    if (executor.capacity() == 0) {
      summary.fatal_error = "no worker is left to run points (every MPI worker rank was lost)";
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
    for (const PointProgress& p : progress) {
      long_points[p.point_id] = p;
      // The first checkpoint of a point is recorded in its row, for whoever takes it over.
      auto it = running.find(p.point_id);
      if (p.checkpoints > 0 && it != running.end() && !it->second.checkpoint_recorded) {
        it->second.checkpoint_recorded = true;
        if (auto s = store.set_checkpoint(p.point_id, worker, it->second.checkpoint_path); !s) {
          progress_out << "warning: could not record the checkpoint of point " << p.point_id << ": "
                       << s.error().message << "\n";
        }
      }
    }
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
