#include "runner/job_runner.h"

#include <signal.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <filesystem>
#include <map>
#include <ostream>
#include <thread>

#include "db/series_file.h"
#include "db/snapshot_file.h"
#include "runner/point_files.h"
#include "runner/point_translation.h"
#include "runner/progress_reporter.h"
#include "runner/snapshot_capture.h"

namespace demcal::runner {
namespace {

std::atomic<int> g_stop_requests{0};

extern "C" void on_stop_signal(int) { g_stop_requests.fetch_add(1); }

using SteadyClock = std::chrono::steady_clock;

double seconds_since(SteadyClock::time_point t) {
  return std::chrono::duration<double>(SteadyClock::now() - t).count();
}

// One run_queue call: the points this runner holds, and the steps of its loop (claim, start,
// record a completion, heartbeat, stop), each a method, so the loop in run() reads as the
// order of those steps.
class QueueRun {
 public:
  QueueRun(db::Store& store, Executor& executor, const solver::ScenarioRegistry& registry, const RunOptions& options,
           std::ostream& progress_out)
      : store_(store),
        executor_(executor),
        registry_(registry),
        options_(options),
        out_(progress_out),
        worker_(db::WorkerId::current()),
        stop_requests_(options.stop_requests != nullptr ? *options.stop_requests : g_stop_requests),
        reporter_(progress_out, options) {}

  RunSummary run();

 private:
  // A point this runner has started and not yet recorded.
  struct Running {
    db::PointRow row;
    SteadyClock::time_point last_heartbeat;
    std::string snapshot_path;    // the child's snapshot file, "" without snapshots
    std::string checkpoint_path;  // where the point checkpoints (removed once it is done)
    bool checkpoint_recorded = false;
  };

  int stops() const { return stop_requests_.load(); }

  // claim: takes one queued point and starts it (or completes it from the cache, or records
  // why it cannot run); false when nothing is queued or the store failed.
  bool claim_and_start();
  // start: the point's job (files, checkpoint, resolved parameters) handed to the executor.
  void start(const db::PointRow& row, const solver::ScenarioEntry& entry);
  // record completion: the point's series files and results stored, or its failure, or it
  // goes back to the queue.
  void record_completion(PointCompletion& c);
  // The series file (and XDMF of its snapshots) in place; false when the point was failed or
  // put back instead (the reason recorded). `series_path` stays empty for a point with none.
  bool store_series(const db::PointRow& row, PointCompletion& c, const solver::ScenarioOutput& output,
                    const std::string& snapshot_path, bool has_snapshots, std::string* series_path);
  // The first checkpoint of each point recorded in its row, for whoever takes it over.
  void record_progress(const std::vector<PointProgress>& progress);
  // heartbeat: the leases of running points renewed every heartbeat_s.
  void heartbeat();
  // With nothing running: reports, reclaims dead workers' leases and waits for work; false
  // when the run is over (the queue drained and no point leased to a live worker).
  bool wait_for_work();
  // stop: the first request announced once (no new claims, running points finish).
  void announce_stop();
  // stop: a second request kills the running points and puts them back in the queue.
  void stop_running_points();

  void fail_point(const db::PointRow& row, const std::string& error);
  // Back in the queue for another worker, with a warning when the store refuses.
  bool put_back(std::int64_t point_id);
  // A results folder that cannot take the file (unwritable, disk full) is not the point's
  // fault: the runner stops with the reason and puts the point back, so a later run resumes
  // once the folder is fixed.
  void stop_on_results_folder(std::int64_t point_id, const std::string& what);

  db::Store& store_;
  Executor& executor_;
  const solver::ScenarioRegistry& registry_;
  const RunOptions& options_;
  std::ostream& out_;
  const db::WorkerId worker_;
  const std::atomic<int>& stop_requests_;
  ProgressReporter reporter_;
  RunSummary summary_;
  std::map<std::int64_t, Running> running_;
  std::map<std::int64_t, PointProgress> long_points_;
  bool announced_stop_ = false;
  SteadyClock::time_point last_reclaim_ = SteadyClock::now() - std::chrono::hours(1);
};

void QueueRun::fail_point(const db::PointRow& row, const std::string& error) {
  if (auto s = store_.fail(row.id, worker_, error); !s) {
    out_ << "warning: could not record failure of point " << row.id << ": " << s.error().message << "\n";
  }
  ++summary_.failed;
  out_ << "point " << row.id << " (study " << row.study_id << ", #" << row.idx << ") failed: " << error << "\n";
}

bool QueueRun::put_back(std::int64_t point_id) {
  if (auto s = store_.release(point_id, worker_); !s) {
    out_ << "warning: could not put point " << point_id << " back: " << s.error().message << "\n";
    return false;
  }
  return true;
}

void QueueRun::stop_on_results_folder(std::int64_t point_id, const std::string& what) {
  summary_.fatal_error = "cannot store the series file of point " + std::to_string(point_id) + ": " + what;
  put_back(point_id);
}

bool QueueRun::claim_and_start() {
  auto claim = store_.claim_next(worker_, options_.lease_s, options_.study_id);
  if (!claim) {
    summary_.fatal_error = claim.error().message;
    return false;
  }
  if (!claim->has_value()) return false;
  const db::PointRow row = **claim;
  const solver::ScenarioEntry* entry = registry_.find(row.scenario);
  if (entry == nullptr) {
    fail_point(row, "unknown scenario '" + row.scenario + "' (this demcal does not have it)");
    return true;
  }
  // A point that wants snapshots takes only a cached original with the same schedule (its
  // file holds the frames); else it runs, though its results would be the cached ones.
  if (options_.use_cache) {
    auto cached = store_.find_cached(row.config_hash, row.snapshots);
    if (cached && cached->has_value() && (*cached)->id != row.id) {
      if (auto s = store_.complete_from_cache(row.id, worker_, (*cached)->id); s) {
        ++summary_.cached;
        return true;
      }
    }
  }
  start(row, *entry);
  return summary_.fatal_error.empty();
}

void QueueRun::start(const db::PointRow& row, const solver::ScenarioEntry& entry) {
  PointJob job;
  job.point_id = row.id;
  job.scenario = row.scenario;
  job.timeout_s = options_.timeout_s;
  job.threads = options_.threads_per_point;
  job.row_balance = options_.row_balance;
  job.sync_series = options_.sync_series;
  job.checkpoint_interval_s = options_.checkpoint_interval_s;
  auto series_place = store_.series_path_for(row.study_id, row.id);
  if (!series_place) {
    // As for a series file that cannot be stored: stop with the reason, the point put back.
    stop_on_results_folder(row.id, series_place.error().message);
    return;
  }
  if (!row.snapshots.empty()) {
    auto schedule = parse_snapshot_schedule(row.snapshots);
    if (!schedule) {
      fail_point(row, "snapshots: '" + row.snapshots + "' is neither every=N nor frames=N");
      return;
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
  } else if (auto path = store_.checkpoint_path_for(row.study_id, row.id)) {
    job.checkpoint_path = *path;
  }
  std::string error;
  if (!parse_parameters_json(row.parameters_json, &job.parameters, &error)) {
    fail_point(row, error);
    return;
  }
  const std::unique_ptr<solver::Scenario> scenario = entry.factory();
  auto resolved = solver::resolve_parameters(*scenario, "", job.parameters);
  if (!resolved.ok()) {
    fail_point(row, resolved.error().message);
    return;
  }
  job.parameters = std::move(resolved).value();
  const std::string snapshot_path = job.snapshot_path;
  const std::string job_checkpoint = job.checkpoint_path;
  executor_.start(std::move(job));
  running_[row.id] = Running{row, SteadyClock::now(), snapshot_path, job_checkpoint, false};
}

void QueueRun::record_completion(PointCompletion& c) {
  auto it = running_.find(c.point_id);
  if (it == running_.end()) return;
  const db::PointRow row = it->second.row;
  const std::string snapshot_path = it->second.snapshot_path;
  const std::string checkpoint_path = it->second.checkpoint_path;
  running_.erase(it);
  long_points_.erase(c.point_id);
  std::error_code no_throw;
  const bool has_snapshots = !snapshot_path.empty() && std::filesystem::exists(snapshot_path, no_throw);
  if (c.retry) {
    // Lost with its worker (an MPI rank that died): back to the queue for another worker.
    if (has_snapshots) std::filesystem::remove(snapshot_path, no_throw);
    const std::string why = !c.result.ok()
                                ? c.result.error().message
                                : std::string("its worker was lost");
    if (put_back(row.id)) out_ << "point " << row.id << " goes back to the queue: " << why << "\n";
    return;
  }
  if (!c.result.ok()) {
    if (has_snapshots) std::filesystem::remove(snapshot_path, no_throw);
    if (!c.series_file.empty()) std::filesystem::remove(c.series_file, no_throw);
    fail_point(row, c.result.error().message);
    // A failed point starts over when retried: its checkpoint may be what failed it.
    remove_point_checkpoint(checkpoint_path);
    return;
  }
  auto& output = c.result.value();
  std::string series_path;
  if (!store_series(row, c, output, snapshot_path, has_snapshots, &series_path)) return;
  auto status =
      store_.complete(row.id, worker_, to_db_results(output.scalars),
                      to_db_provenance(output.provenance, row.parameters_json, c.wall_time_s, c.host), series_path);
  if (!status) {
    if (status.error().kind == db::DbErrorKind::lease_lost) {
      out_ << "point " << row.id << ": result discarded, the point was cancelled or taken over ("
           << status.error().message << ")\n";
    } else {
      summary_.fatal_error = status.error().message;
      (void)store_.release(row.id, worker_);  // back in the queue if the store still takes it
    }
    if (!series_path.empty()) {
      std::error_code ec;
      std::filesystem::remove(series_path, ec);
      std::filesystem::remove(std::filesystem::path(series_path).replace_extension(".xdmf"), ec);
    }
    return;
  }
  remove_point_checkpoint(checkpoint_path);
  ++summary_.done;
}

bool QueueRun::store_series(const db::PointRow& row, PointCompletion& c, const solver::ScenarioOutput& output,
                            const std::string& snapshot_path, bool has_snapshots, std::string* series_path) {
  if (c.series_file.empty() && output.series.empty() && !has_snapshots) return true;
  std::error_code no_throw;
  // A series the writer refuses is the point's fault; a folder that cannot take it is not.
  auto path = store_.series_path_for(row.study_id, row.id);
  if (!path) {
    if (has_snapshots) std::filesystem::remove(snapshot_path, no_throw);
    stop_on_results_folder(row.id, path.error().message);
    return false;
  }
  // Renamed into place only when complete; the row that names it is committed after.
  if (!c.series_file.empty()) {
    if (auto s = install_series_file(c.series_file, *path, options_.sync_series); !s) {
      std::filesystem::remove(c.series_file, no_throw);
      if (s.error().kind == db::DbErrorKind::io) {
        stop_on_results_folder(row.id, s.error().message);
      } else {
        fail_point(row, "cannot install its series file: " + s.error().message);
      }
      return false;
    }
  } else {
    db::SeriesWriteOptions write_options;
    write_options.sync_file = write_options.sync_directory = options_.sync_series;
    if (has_snapshots) write_options.base_file = snapshot_path;
    if (auto s = db::write_series_file(*path, to_db_series(output.series), write_options); !s) {
      if (has_snapshots) std::filesystem::remove(snapshot_path, no_throw);
      if (s.error().kind == db::DbErrorKind::io) {
        stop_on_results_folder(row.id, s.error().message);
      } else {
        fail_point(row, "cannot write its series file: " + s.error().message);
      }
      return false;
    }
  }
  *series_path = *path;
  if (has_snapshots) {
    if (auto x = db::write_xdmf(*path, std::filesystem::path(*path).replace_extension(".xdmf").string()); !x) {
      fail_point(row, "cannot write its XDMF file: " + x.error().message);
      return false;
    }
  }
  return true;
}

void QueueRun::record_progress(const std::vector<PointProgress>& progress) {
  for (const PointProgress& p : progress) {
    long_points_[p.point_id] = p;
    auto it = running_.find(p.point_id);
    if (p.checkpoints > 0 && it != running_.end() && !it->second.checkpoint_recorded) {
      it->second.checkpoint_recorded = true;
      if (auto s = store_.set_checkpoint(p.point_id, worker_, it->second.checkpoint_path); !s) {
        out_ << "warning: could not record the checkpoint of point " << p.point_id << ": " << s.error().message << "\n";
      }
    }
  }
}

void QueueRun::heartbeat() {
  for (auto& [id, r] : running_) {
    if (seconds_since(r.last_heartbeat) < options_.heartbeat_s) continue;
    r.last_heartbeat = SteadyClock::now();
    if (auto s = store_.heartbeat(id, worker_, options_.lease_s); !s) {
      out_ << "warning: heartbeat of point " << id << " failed: " << s.error().message << "\n";
    }
  }
}

bool QueueRun::wait_for_work() {
  auto counts = store_.counts(options_.study_id);
  if (!counts) {
    summary_.fatal_error = counts.error().message;
    return false;
  }
  reporter_.report(*counts, summary_, 0, long_points_, false);
  if (counts->queued > 0) return true;  // claimed by others in between, or became queued
  if (!options_.keep_waiting && counts->running == 0) return false;
  // Points leased to other workers (or nothing at all, for `work`): wait, and take back the
  // leases of workers that died.
  if (seconds_since(last_reclaim_) >= options_.idle_poll_s) {
    if (auto r = store_.reclaim(); !r) summary_.fatal_error = r.error().message;
    last_reclaim_ = SteadyClock::now();
  }
  std::this_thread::sleep_for(std::chrono::duration<double>(options_.idle_poll_s));
  return true;
}

void QueueRun::announce_stop() {
  if (announced_stop_) return;
  announced_stop_ = true;
  summary_.interrupted = true;
  out_ << "\nstopping: no new points; waiting for " << executor_.running()
       << " running point(s) to finish (Ctrl-C again stops them and puts them back)\n";
}

void QueueRun::stop_running_points() {
  for (std::int64_t id : executor_.kill_all()) {
    put_back(id);
    if (auto r = running_.find(id); r != running_.end() && !r->second.snapshot_path.empty()) {
      std::error_code ec;
      std::filesystem::remove(r->second.snapshot_path, ec);
    }
    running_.erase(id);
  }
}

RunSummary QueueRun::run() {
  // Series temporaries of writers of this host that died mid-write (a killed runner's workers).
  if (auto removed = db::remove_stale_series_temporaries(store_.results_dir()); !removed) {
    out_ << "warning: " << removed.error().message << "\n";
  }
  while (summary_.fatal_error.empty()) {
    const bool stopping = stops() > 0;
    if (stopping) announce_stop();
    if (stops() > 1 && executor_.running() > 0) {
      stop_running_points();
      break;
    }
    if (executor_.capacity() == 0) {
      summary_.fatal_error = "no worker is left to run points (every MPI worker rank was lost)";
      break;
    }
    if (!stopping) {
      while (executor_.running() < executor_.capacity() && claim_and_start()) {
      }
      if (!summary_.fatal_error.empty()) break;
    }
    if (executor_.running() == 0) {
      if (stopping || !wait_for_work()) break;
      continue;
    }
    std::vector<PointProgress> progress;
    auto completions = executor_.poll(0.5, &progress);
    record_progress(progress);
    for (PointCompletion& c : completions) record_completion(c);
    heartbeat();
    if (auto counts = store_.counts(options_.study_id)) {
      reporter_.report(*counts, summary_, executor_.running(), long_points_,
                       !completions.empty() && options_.progress_bar);
    }
  }
  if (!summary_.fatal_error.empty()) {
    // The store failed (disk full, say): what runs cannot be stored, so stop it and put it back.
    for (std::int64_t id : executor_.kill_all()) (void)store_.release(id, worker_);
  }
  reporter_.finish();
  return summary_;
}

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
  return QueueRun(store, executor, registry, options, progress_out).run();
}

}  // namespace demcal::runner
