#pragma once
// The store: one SQLite database holding studies, their points (the job queue), results,
// provenance and calibrations. docs/schema.md documents the tables for users.
//
// Contract:
//  * Every write runs in one BEGIN IMMEDIATE transaction; it is all or nothing.
//  * SQLITE_BUSY / SQLITE_LOCKED are retried inside the store with backoff (up to
//    StoreOptions::busy_retry_s), so "database is locked" reaches a caller only after that.
//  * A point is claimed by at most one worker at a time, across threads and processes.
//    complete/fail/release/heartbeat succeed only for the worker that holds the lease;
//    otherwise they return DbErrorKind::lease_lost and change nothing.
//  * A Store object is one connection: use one per thread (it is movable, not thread-safe).
//  * A database whose schema is newer than this binary is refused (newer_schema) and its
//    file is not modified.
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "db/clock.h"
#include "db/result.h"
#include "db/rows.h"

namespace demcal::db {

struct StoreOptions {
  // How long SQLite itself waits for another connection's lock before reporting busy.
  int busy_timeout_ms = 5000;
  // Total time the store keeps retrying a busy transaction (after SQLite's own wait) before
  // returning the error; backoff starts at 1 ms and doubles up to 200 ms, with jitter.
  double busy_retry_s = 120;
  // Where series files and checkpoints go. Empty: "<db path>.results" beside the database
  // (for ":memory:", a folder under the system temp directory named after this process).
  std::string results_dir;
  // A point whose lease expired this many times is marked failed instead of requeued
  // (protects the queue from a point that kills its worker every time). 0: never.
  int max_attempts = 0;
  // The time source; empty means system_clock().
  Clock clock;
};

class Store {
 public:
  // Opens or creates the database at `path` (":memory:" for tests): WAL journal, busy
  // timeout, foreign keys on; applies pending migrations in one transaction.
  static Result<Store> open(const std::string& path, const StoreOptions& options = {});

  Store(Store&&) noexcept;
  Store& operator=(Store&&) noexcept;
  ~Store();

  const std::string& path() const noexcept;
  const std::string& results_dir() const noexcept;
  int schema_version() const noexcept;  // the version this binary writes

  // ---- studies and points ------------------------------------------------------------
  // Inserts the study and all its points in one transaction; nothing is written on failure
  // (e.g. a duplicate idx). Returns the study id and the point ids in input order.
  Result<SubmitReceipt> submit_study(const StudyRow& study, const std::vector<NewPoint>& points);
  // Appends points to an existing study (a calibration adds each evaluation's points).
  Result<std::vector<std::int64_t>> add_points(std::int64_t study_id, const std::vector<NewPoint>& points);

  Result<StudyRow> study(std::int64_t study_id);
  Result<std::vector<StudyRow>> list_studies();
  Result<PointRow> point(std::int64_t point_id);
  Result<std::vector<PointRow>> points_of(std::int64_t study_id);
  // Counts by state, of one study or (nullopt) of the whole database.
  Result<StateCounts> counts(std::optional<std::int64_t> study_id = std::nullopt);

  // ---- the queue -----------------------------------------------------------------------
  // Atomically takes the queued point of lowest (study id, idx), of `study_id` if given, and
  // leases it to `worker` until now + lease_s; first it takes back expired leases and leases
  // of dead processes on this host (see reclaim). nullopt: nothing queued.
  Result<std::optional<PointRow>> claim_next(const WorkerId& worker, double lease_s,
                                             std::optional<std::int64_t> study_id = std::nullopt);
  // Extends the lease to now + lease_s and records the heartbeat.
  Status heartbeat(std::int64_t point_id, const WorkerId& worker, double lease_s);
  // Marks the point done with its scalar results and provenance, in one transaction, naming
  // its series file (absolute path, already renamed into place; empty: none). Clears the
  // checkpoint path (the caller removes the checkpoint file after this returns).
  Status complete(std::int64_t point_id, const WorkerId& worker, const std::vector<ResultValue>& results,
                  const Provenance& provenance, const std::string& series_path);
  Status fail(std::int64_t point_id, const WorkerId& worker, const std::string& error);
  // Graceful stop: back to queued, the attempt given back.
  Status release(std::int64_t point_id, const WorkerId& worker);
  // Records where the point's latest checkpoint lies (absolute path), for a later holder.
  Status set_checkpoint(std::int64_t point_id, const WorkerId& worker, const std::string& checkpoint_path);
  // Running points whose lease has expired, or whose worker is on this host with a pid that
  // no longer exists, go back to queued (or to failed past max_attempts). Returns how many.
  Result<std::int64_t> reclaim();

  // Failed points of the study (and cancelled ones too if asked) back to queued.
  Result<std::int64_t> retry_failed(std::int64_t study_id, bool include_cancelled = false);
  // Queued and running points of the study become cancelled (a running worker finds out at
  // its next heartbeat/complete: lease_lost). Returns how many.
  Result<std::int64_t> cancel(std::int64_t study_id);

  // ---- cache ---------------------------------------------------------------------------
  // A done point, in any study, with this config hash (the original, not a copy); nullopt
  // if none.
  Result<std::optional<PointRow>> find_cached(const std::string& config_hash);
  // The same for a point that wants snapshots: only an original whose snapshots column equals
  // `snapshots` qualifies (its series file holds those frames); empty: as above.
  Result<std::optional<PointRow>> find_cached(const std::string& config_hash, const std::string& snapshots);
  // Completes the leased point `point_id` from `source_point_id`: copies its results,
  // provenance and series path, and records cached_from (the original's id).
  Status complete_from_cache(std::int64_t point_id, const WorkerId& worker, std::int64_t source_point_id);

  // ---- reading results ---------------------------------------------------------------
  // One row per point of the study, ordered by idx.
  Result<std::vector<PointResults>> study_results(std::int64_t study_id);
  // The distinct result names of the study, sorted (the wide view's columns).
  Result<std::vector<std::string>> result_names(std::int64_t study_id);
  Result<PointDetail> show_point(std::int64_t point_id);

  // ---- files beside the database -------------------------------------------------------
  // <results_dir>/study-<id>/point-<id>.h5 and .ckpt; creates the study folder.
  Result<std::string> series_path_for(std::int64_t study_id, std::int64_t point_id);
  Result<std::string> checkpoint_path_for(std::int64_t study_id, std::int64_t point_id);

  // ---- calibrations --------------------------------------------------------------------
  Result<std::int64_t> create_calibration(const CalibrationRow& calibration);
  // Iteration numbers are unique per calibration; adding one twice is refused.
  Status add_evaluation(const EvaluationRow& evaluation);
  Status finish_calibration(std::int64_t calibration_id, CalibrationState state,
                            const std::string& best_parameters_json, std::optional<double> best_objective,
                            const std::string& stop_reason);
  // Updates the best-so-far while running (the driver calls it when it improves).
  Status update_calibration_best(std::int64_t calibration_id, const std::string& best_parameters_json,
                                 double best_objective);
  // A multi-fidelity calibration's space mapping (calibrations.space_mapping, JSON text).
  Status set_calibration_space_mapping(std::int64_t calibration_id, const std::string& space_mapping_json);
  Result<CalibrationRow> calibration(std::int64_t calibration_id);
  Result<std::vector<CalibrationRow>> list_calibrations();
  // Evaluations ordered by iteration.
  Result<std::vector<EvaluationRow>> calibration_history(std::int64_t calibration_id);

  // ---- maintenance ---------------------------------------------------------------------
  // Runs PRAGMA integrity_check; returns "ok" or SQLite's report.
  Result<std::string> integrity_check();

  struct Impl;

 private:
  explicit Store(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace demcal::db
