// Store: opening, studies and points, and the queue (claim, lease, heartbeat, complete,
// fail, release, reclaim, retry, cancel, cache). Reading results: store_read.cc;
// calibrations: store_calibration.cc.
#include "db/store.h"

#include <signal.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cmath>
#include <filesystem>

#include "db/schema.h"
#include "db/store_impl.h"

namespace demcal::db {
namespace {

namespace fs = std::filesystem;

bool is_memory_path(const std::string& path) { return path.empty() || path == ":memory:"; }

Status require_lease(double lease_s) {
  if (!std::isfinite(lease_s) || lease_s <= 0) {
    return make_db_error(DbErrorKind::invalid_argument,
                         "lease = " + std::to_string(lease_s) + " s: must be a positive number of seconds");
  }
  return {};
}

// True when `worker` is a process of this host that no longer exists.
bool is_dead_local_process(const std::string& worker_text, const std::string& host, long self_pid) {
  std::optional<WorkerId> worker = WorkerId::parse(worker_text);
  if (!worker || worker->host != host || worker->pid == self_pid) return false;
  return kill(static_cast<pid_t>(worker->pid), 0) == -1 && errno == ESRCH;
}

}  // namespace

Store::Store(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
Store::Store(Store&&) noexcept = default;
Store& Store::operator=(Store&&) noexcept = default;
Store::~Store() = default;

const std::string& Store::path() const noexcept { return impl_->path; }
const std::string& Store::results_dir() const noexcept { return impl_->results_dir; }
int Store::schema_version() const noexcept { return latest_schema_version(); }

Result<Store> Store::open(const std::string& path, const StoreOptions& options) {
  ConnectionOptions connection_options;
  connection_options.busy_timeout_ms = options.busy_timeout_ms;
  connection_options.wal = false;  // only after the version check: see ConnectionOptions::wal
  DbError error;
  std::optional<SqliteConnection> connection =
      SqliteConnection::open(is_memory_path(path) ? std::string(":memory:") : path, connection_options, &error);
  if (!connection) return error;

  auto impl = std::make_unique<Impl>(std::move(*connection), options);
  impl->clock = options.clock ? options.clock : system_clock();
  impl->path = is_memory_path(path) ? std::string(":memory:") : path;
  const WorkerId self = WorkerId::current();
  impl->host = self.host;
  impl->pid = self.pid;
  impl->jitter.seed(static_cast<unsigned>(self.pid) * 2654435761u +
                    static_cast<unsigned>(reinterpret_cast<std::uintptr_t>(impl.get())));

  // Refuse a newer or foreign database before anything can write to it.
  const Status compatible = impl->retrying([&] { return check_compatible(impl->conn); });
  if (!compatible) return compatible.error();

  const Status opened = impl->retrying([&]() -> Status {
    DbError e;
    if (!is_memory_path(path) && !impl->conn.exec("PRAGMA journal_mode=WAL; PRAGMA synchronous=NORMAL;", &e)) {
      return e;
    }
    return migrate(impl->conn);
  });
  if (!opened) return opened.error();

  std::error_code ec;
  if (is_memory_path(path)) {
    static std::atomic<int> counter{0};
    impl->results_dir = (fs::temp_directory_path(ec) /
                         ("demcal-memory-" + std::to_string(self.pid) + "-" + std::to_string(counter++) + ".results"))
                            .string();
  } else {
    const fs::path absolute = fs::absolute(fs::path(path), ec);
    impl->db_dir = absolute.parent_path().lexically_normal().string();
    impl->results_dir = absolute.lexically_normal().string() + ".results";
  }
  if (!options.results_dir.empty()) {
    impl->results_dir = fs::absolute(fs::path(options.results_dir), ec).lexically_normal().string();
  }
  return Store(std::move(impl));
}

// ---- paths ----------------------------------------------------------------------------

std::string Store::Impl::to_stored_path(const std::string& absolute) const {
  if (db_dir.empty() || absolute.empty()) return absolute;
  const std::string prefix = db_dir.back() == '/' ? db_dir : db_dir + "/";
  if (absolute.compare(0, prefix.size(), prefix) == 0) return absolute.substr(prefix.size());
  return absolute;
}

std::string Store::Impl::to_absolute_path(const std::string& stored) const {
  if (stored.empty() || stored.front() == '/' || db_dir.empty()) return stored;
  return (fs::path(db_dir) / stored).string();
}

namespace {
Result<std::string> file_in_study_dir(const std::string& results_dir, std::int64_t study_id, std::int64_t point_id,
                                      const char* extension) {
  if (study_id <= 0 || point_id <= 0) {
    return make_db_error(DbErrorKind::invalid_argument, "study and point ids must be positive");
  }
  // Folder and file names come from ids only: nothing a user typed becomes a path.
  const fs::path dir = fs::path(results_dir) / ("study-" + std::to_string(study_id));
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) {
    return make_db_error(DbErrorKind::io, "cannot create results folder '" + dir.string() + "': " + ec.message());
  }
  return (dir / ("point-" + std::to_string(point_id) + extension)).string();
}
}  // namespace

Result<std::string> Store::series_path_for(std::int64_t study_id, std::int64_t point_id) {
  return file_in_study_dir(impl_->results_dir, study_id, point_id, ".h5");
}

Result<std::string> Store::checkpoint_path_for(std::int64_t study_id, std::int64_t point_id) {
  return file_in_study_dir(impl_->results_dir, study_id, point_id, ".ckpt");
}

// ---- helpers --------------------------------------------------------------------------

PointRow Store::Impl::read_point(const Statement& s, int c) const {
  PointRow p;
  p.id = s.column_int(c + 0);
  p.study_id = s.column_int(c + 1);
  p.idx = s.column_int(c + 2);
  p.scenario = s.column_text(c + 3);
  p.parameters_json = s.column_text(c + 4);
  p.config_hash = s.column_text(c + 5);
  p.state = point_state_from_string(s.column_text(c + 6)).value_or(PointState::queued);
  p.attempts = static_cast<int>(s.column_int(c + 7));
  p.worker = s.column_text(c + 8);
  p.lease_until = s.column_optional_double(c + 9);
  p.heartbeat_at = s.column_optional_double(c + 10);
  p.started_at = s.column_optional_double(c + 11);
  p.finished_at = s.column_optional_double(c + 12);
  p.error = s.column_text(c + 13);
  p.cached_from = s.column_optional_int(c + 14);
  p.series_path = to_absolute_path(s.column_text(c + 15));
  p.checkpoint_path = to_absolute_path(s.column_text(c + 16));
  p.snapshots = s.column_text(c + 17);
  return p;
}

DbError Store::Impl::lease_error(std::int64_t point_id, const WorkerId& worker, const char* action) {
  Result<BoundStatement> s = bound("SELECT state, worker FROM points WHERE id = ?1", point_id);
  if (!s) return s.error();
  Result<bool> row = (*s)->step();
  if (!row) return row.error();
  if (!*row) return make_db_error(DbErrorKind::not_found, "no point " + std::to_string(point_id));
  return make_db_error(DbErrorKind::lease_lost,
                       std::string("cannot ") + action + " point " + std::to_string(point_id) +
                           ": it is not leased to " + worker.to_string() + " (state " + (*s)->column_text(0) +
                           ", worker " + ((*s)->is_null(1) ? std::string("none") : (*s)->column_text(1)) + ")");
}

Status Store::Impl::require_study(std::int64_t study_id) {
  Result<bool> exists =
      row_by_id("SELECT 1 FROM studies WHERE id = ?1", study_id, "study", [](const Statement&) { return true; });
  if (!exists) return exists.error();
  return {};
}

namespace {
// SQL quoting for the generated view (names come from users): `text` between `quote`s, each
// quote inside doubled; ' makes a text literal, " an identifier.
std::string sql_quoted(const std::string& text, char quote) {
  std::string out(1, quote);
  for (char c : text) {
    if (c == quote) out += quote;
    out += c;
  }
  return out + quote;
}
std::string quote_literal(const std::string& text) { return sql_quoted(text, '\''); }
std::string quote_identifier(const std::string& text) { return sql_quoted(text, '"'); }
}  // namespace

Status Store::Impl::rebuild_view(std::int64_t study_id) {
  // SQLite cannot pivot a long table dynamically: the view is regenerated with one column
  // per parameter and per result name whenever a new name appears for the study.
  std::string select = "SELECT p.id AS point_id, p.idx AS idx, p.state AS state";
  {
    Result<BoundStatement> s =
        bound("SELECT kind, name FROM study_columns WHERE study_id = ?1 ORDER BY kind = 'result', name", study_id);
    if (!s) return s.error();
    for (;;) {
      Result<bool> row = (*s)->step();
      if (!row) return row.error();
      if (!*row) break;
      const std::string kind = (*s)->column_text(0);
      const std::string name = (*s)->column_text(1);
      if (kind == "parameter") {
        select += ", (SELECT j.value FROM json_each(p.parameters) j WHERE j.key = " + quote_literal(name) + ") AS " +
                  quote_identifier(name);
      } else {
        select += ", (SELECT r.value FROM results r WHERE r.point_id = p.id AND r.name = " + quote_literal(name) +
                  ") AS " + quote_identifier(name);
      }
    }
  }
  const std::string view = "study_" + std::to_string(study_id) + "_results";
  DbError e;
  if (!conn.exec("DROP VIEW IF EXISTS " + view + "; CREATE VIEW " + view + " AS " + select +
                     " FROM points p WHERE p.study_id = " + std::to_string(study_id) + ";",
                 &e)) {
    return e;
  }
  return {};
}

Status Store::Impl::record_result_columns(std::int64_t study_id, std::int64_t point_id) {
  Result<BoundStatement> s = bound(
      "INSERT OR IGNORE INTO study_columns (study_id, kind, name, unit) "
      "SELECT ?1, 'result', name, unit FROM results WHERE point_id = ?2",
      study_id, point_id);
  if (!s) return s.error();
  if (Status ran = (*s)->run(); !ran) return ran;
  if (changes() > 0) return rebuild_view(study_id);
  return {};
}

Result<std::vector<std::int64_t>> Store::Impl::insert_points(std::int64_t study_id, const std::string& study_scenario,
                                                             const std::vector<NewPoint>& points) {
  std::vector<std::int64_t> ids;
  ids.reserve(points.size());
  for (const NewPoint& p : points) {
    Result<BoundStatement> insert = bound(
        "INSERT INTO points (study_id, idx, scenario, parameters, config_hash, snapshots) "
        "VALUES (?1, ?2, ?3, ?4, ?5, ?6)",
        study_id, p.idx, p.scenario.empty() ? study_scenario : p.scenario, p.parameters_json, p.config_hash,
        TextOrNull{p.snapshots});
    if (!insert) return insert.error();
    if (Status ran = (*insert)->run(); !ran) {
      DbError e = ran.error();
      e.message = "cannot insert point idx " + std::to_string(p.idx) + " of study " + std::to_string(study_id) +
                  " (parameters must be a JSON object, idx unique in the study): " + e.message;
      return e;
    }
    ids.push_back(last_rowid());
  }
  if (ids.empty()) return ids;
  Result<BoundStatement> columns = bound(
      "INSERT OR IGNORE INTO study_columns (study_id, kind, name) "
      "SELECT DISTINCT ?1, 'parameter', j.key FROM points p, json_each(p.parameters) j "
      "WHERE p.study_id = ?1 AND p.id BETWEEN ?2 AND ?3",
      study_id, ids.front(), ids.back());
  if (!columns) return columns.error();
  if (Status ran = (*columns)->run(); !ran) return ran.error();
  if (changes() > 0) {
    if (Status rebuilt = rebuild_view(study_id); !rebuilt) return rebuilt.error();
  }
  return ids;
}

// ---- studies and points ---------------------------------------------------------------

Result<SubmitReceipt> Store::submit_study(const StudyRow& study, const std::vector<NewPoint>& points) {
  if (study.name.empty()) return make_db_error(DbErrorKind::invalid_argument, "study name: must not be empty");
  return impl_->writing([&]() -> Result<SubmitReceipt> {
    SubmitReceipt receipt;
    {
      Result<BoundStatement> s = impl_->bound(
          "INSERT INTO studies (name, scenario, file_name, submitted_text, canonical_json, kind, submitted_by, "
          "submitted_at, host) VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9)",
          study.name, study.scenario, study.file_name, study.submitted_text, study.canonical_json,
          to_string(study.kind), study.submitted_by, study.submitted_at != 0 ? study.submitted_at : impl_->now(),
          study.host);
      if (!s) return s.error();
      if (Status ran = (*s)->run(); !ran) return ran.error();
      receipt.study_id = impl_->last_rowid();
    }
    if (Status view = impl_->rebuild_view(receipt.study_id); !view) return view.error();
    Result<std::vector<std::int64_t>> ids = impl_->insert_points(receipt.study_id, study.scenario, points);
    if (!ids) return ids.error();
    receipt.point_ids = std::move(ids).value();
    return receipt;
  });
}

Result<std::vector<std::int64_t>> Store::add_points(std::int64_t study_id, const std::vector<NewPoint>& points) {
  return impl_->writing([&]() -> Result<std::vector<std::int64_t>> {
    Result<std::string> scenario = impl_->row_by_id("SELECT scenario FROM studies WHERE id = ?1", study_id, "study",
                                                    [](const Statement& s) { return s.column_text(0); });
    if (!scenario) return scenario.error();
    return impl_->insert_points(study_id, *scenario, points);
  });
}

// ---- the queue ------------------------------------------------------------------------

Result<std::int64_t> Store::Impl::reclaim_locked(double now_s) {
  // max_attempts > 0: a point whose lease ran out that often is failed rather than requeued.
  constexpr const char* kTakeBack =
      "UPDATE points SET "
      "  state = CASE WHEN ?2 > 0 AND attempts >= ?2 THEN 'failed' ELSE 'queued' END, "
      "  error = CASE WHEN ?2 > 0 AND attempts >= ?2 "
      "          THEN 'abandoned: its worker vanished ' || attempts || ' times (max_attempts)' ELSE NULL END, "
      "  finished_at = CASE WHEN ?2 > 0 AND attempts >= ?2 THEN ?1 ELSE NULL END, "
      "  lease_until = NULL ";
  std::int64_t taken = 0;
  {
    Result<BoundStatement> expired =
        bound(std::string(kTakeBack) + "WHERE state = 'running' AND lease_until < ?1", now_s, options.max_attempts);
    if (!expired) return expired.error();
    if (Status ran = (*expired)->run(); !ran) return ran.error();
    taken += changes();
  }
  // Same host, pid gone: no need to wait for the lease to run out.
  std::vector<std::int64_t> dead;
  {
    Result<BoundStatement> running = bound("SELECT id, worker FROM points WHERE state = 'running'");
    if (!running) return running.error();
    for (;;) {
      Result<bool> row = (*running)->step();
      if (!row) return row.error();
      if (!*row) break;
      if (is_dead_local_process((*running)->column_text(1), host, pid)) dead.push_back((*running)->column_int(0));
    }
  }
  for (std::int64_t id : dead) {
    Result<BoundStatement> by_id =
        bound(std::string(kTakeBack) + "WHERE state = 'running' AND id = ?3", now_s, options.max_attempts, id);
    if (!by_id) return by_id.error();
    if (Status ran = (*by_id)->run(); !ran) return ran.error();
    taken += changes();
  }
  return taken;
}

Result<std::int64_t> Store::reclaim() {
  return impl_->writing([&]() -> Result<std::int64_t> { return impl_->reclaim_locked(impl_->now()); });
}

Result<std::optional<PointRow>> Store::claim_next(const WorkerId& worker, double lease_s,
                                                  std::optional<std::int64_t> study_id) {
  if (Status ok = require_lease(lease_s); !ok) return ok.error();
  const std::string set =
      std::string("UPDATE points SET state = 'running', worker = ?1, attempts = attempts + 1, lease_until = ?2, "
                  "heartbeat_at = ?3, started_at = ?3, finished_at = NULL, error = NULL WHERE id = "
                  "(SELECT id FROM points WHERE state = 'queued'") +
      (study_id ? " AND study_id = ?4" : "") + " ORDER BY study_id, idx LIMIT 1) RETURNING " + kPointColumns;
  return impl_->writing([&]() -> Result<std::optional<PointRow>> {
    const double now_s = impl_->now();
    if (Result<std::int64_t> taken = impl_->reclaim_locked(now_s); !taken) return taken.error();
    Result<BoundStatement> s = impl_->bound(set, worker.to_string(), now_s + lease_s, now_s);
    if (!s) return s.error();
    if (study_id) (*s)->bind(4, *study_id);
    std::optional<PointRow> claimed;
    Result<bool> row = (*s)->step();
    if (!row) return row.error();
    if (*row) claimed = impl_->read_point(**s);
    if (Status rest = (*s)->run(); !rest) return rest.error();  // RETURNING finishes on the last step
    return claimed;
  });
}

namespace {
// The guard every holder-only update carries.
constexpr const char* kHeld = " WHERE id = ?1 AND state = 'running' AND worker = ?2";
}  // namespace

Status Store::heartbeat(std::int64_t point_id, const WorkerId& worker, double lease_s) {
  if (Status ok = require_lease(lease_s); !ok) return ok;
  return impl_->writing([&]() -> Status {
    Result<BoundStatement> s =
        impl_->bound(std::string("UPDATE points SET heartbeat_at = ?3, lease_until = ?3 + ?4") + kHeld, point_id,
                     worker.to_string(), impl_->now(), lease_s);
    if (!s) return s.error();
    if (Status ran = (*s)->run(); !ran) return ran;
    if (impl_->changes() == 0) return impl_->lease_error(point_id, worker, "heartbeat");
    return {};
  });
}

Result<std::int64_t> Store::Impl::mark_done(std::int64_t point_id, const WorkerId& worker,
                                            const std::string& stored_series_path,
                                            std::optional<std::int64_t> cached_from) {
  Result<BoundStatement> done =
      bound(std::string("UPDATE points SET state = 'done', finished_at = ?3, lease_until = NULL, series_path = ?4, "
                        "checkpoint_path = NULL, error = NULL, cached_from = coalesce(?5, cached_from)") +
                kHeld + " RETURNING study_id",
            point_id, worker.to_string(), now(), TextOrNull{stored_series_path}, cached_from);
  if (!done) return done.error();
  Result<bool> row = (*done)->step();
  if (!row) return row.error();
  if (!*row) return lease_error(point_id, worker, "complete");
  const std::int64_t study_id = (*done)->column_int(0);
  if (Status rest = (*done)->run(); !rest) return rest.error();  // RETURNING finishes on the last step
  return study_id;
}

Status Store::complete(std::int64_t point_id, const WorkerId& worker, const std::vector<ResultValue>& results,
                       const Provenance& provenance, const std::string& series_path) {
  return impl_->writing([&]() -> Status {
    Result<std::int64_t> study_id =
        impl_->mark_done(point_id, worker, impl_->to_stored_path(series_path), std::nullopt);
    if (!study_id) return study_id.error();
    for (const ResultValue& r : results) {
      Result<BoundStatement> insert =
          impl_->bound("INSERT OR REPLACE INTO results (point_id, name, value, unit) VALUES (?1, ?2, ?3, ?4)", point_id,
                       r.name, r.value, r.unit);
      if (!insert) return insert.error();
      if (Status ran = (*insert)->run(); !ran) {
        DbError e = ran.error();
        e.message = "cannot store result '" + r.name + "' of point " + std::to_string(point_id) + ": " + e.message;
        return e;
      }
    }
    {
      Result<BoundStatement> prov = impl_->bound(
          "INSERT OR REPLACE INTO provenance (point_id, demcal_version, git_commit, solver_settings, host, "
          "wall_time_s, particle_count, rod_count, dt, steps, energy_error, stop_reason) "
          "VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9, ?10, ?11, ?12)",
          point_id, provenance.demcal_version, provenance.git_commit, provenance.solver_settings_json, provenance.host,
          provenance.wall_time_s, provenance.particle_count, provenance.rod_count, provenance.dt, provenance.steps,
          provenance.energy_error, provenance.stop_reason);
      if (!prov) return prov.error();
      if (Status ran = (*prov)->run(); !ran) return ran;
    }
    return impl_->record_result_columns(*study_id, point_id);
  });
}

Status Store::fail(std::int64_t point_id, const WorkerId& worker, const std::string& error) {
  return impl_->writing([&]() -> Status {
    Result<BoundStatement> s = impl_->bound(
        std::string("UPDATE points SET state = 'failed', error = ?3, finished_at = ?4, lease_until = NULL") + kHeld,
        point_id, worker.to_string(), error.empty() ? std::string("failed (no message)") : error, impl_->now());
    if (!s) return s.error();
    if (Status ran = (*s)->run(); !ran) return ran;
    if (impl_->changes() == 0) return impl_->lease_error(point_id, worker, "fail");
    return {};
  });
}

Status Store::release(std::int64_t point_id, const WorkerId& worker) {
  return impl_->writing([&]() -> Status {
    Result<BoundStatement> s =
        impl_->bound(std::string("UPDATE points SET state = 'queued', lease_until = NULL, started_at = NULL, "
                                 "heartbeat_at = NULL, attempts = max(attempts - 1, 0)") +
                         kHeld,
                     point_id, worker.to_string());
    if (!s) return s.error();
    if (Status ran = (*s)->run(); !ran) return ran;
    if (impl_->changes() == 0) return impl_->lease_error(point_id, worker, "release");
    return {};
  });
}

Status Store::set_checkpoint(std::int64_t point_id, const WorkerId& worker, const std::string& checkpoint_path) {
  return impl_->writing([&]() -> Status {
    Result<BoundStatement> s = impl_->bound(std::string("UPDATE points SET checkpoint_path = ?3") + kHeld, point_id,
                                            worker.to_string(), TextOrNull{impl_->to_stored_path(checkpoint_path)});
    if (!s) return s.error();
    if (Status ran = (*s)->run(); !ran) return ran;
    if (impl_->changes() == 0) return impl_->lease_error(point_id, worker, "checkpoint");
    return {};
  });
}

Result<std::int64_t> Store::retry_failed(std::int64_t study_id, bool include_cancelled) {
  return impl_->writing([&]() -> Result<std::int64_t> {
    if (Status exists = impl_->require_study(study_id); !exists) return exists.error();
    Result<BoundStatement> s = impl_->bound(
        "UPDATE points SET state = 'queued', error = NULL, finished_at = NULL, lease_until = NULL "
        "WHERE study_id = ?1 AND (state = 'failed' OR (?2 AND state = 'cancelled'))",
        study_id, include_cancelled ? 1 : 0);
    if (!s) return s.error();
    if (Status ran = (*s)->run(); !ran) return ran.error();
    return impl_->changes();
  });
}

Result<std::int64_t> Store::cancel(std::int64_t study_id) {
  return impl_->writing([&]() -> Result<std::int64_t> {
    if (Status exists = impl_->require_study(study_id); !exists) return exists.error();
    Result<BoundStatement> s = impl_->bound(
        "UPDATE points SET state = 'cancelled', lease_until = NULL, finished_at = ?2 "
        "WHERE study_id = ?1 AND state IN ('queued', 'running')",
        study_id, impl_->now());
    if (!s) return s.error();
    if (Status ran = (*s)->run(); !ran) return ran.error();
    return impl_->changes();
  });
}

// ---- cache ----------------------------------------------------------------------------

Result<std::optional<PointRow>> Store::find_cached(const std::string& config_hash) {
  return find_cached(config_hash, std::string());
}

Result<std::optional<PointRow>> Store::find_cached(const std::string& config_hash, const std::string& snapshots) {
  return impl_->retrying([&]() -> Result<std::optional<PointRow>> {
    // The earliest done point is the original (copies come later and point at it).
    Result<BoundStatement> s =
        snapshots.empty()
            ? impl_->bound(std::string("SELECT ") + kPointColumns +
                               " FROM points WHERE config_hash = ?1 AND state = 'done' ORDER BY id LIMIT 1",
                           config_hash)
            : impl_->bound(std::string("SELECT ") + kPointColumns +
                               " FROM points WHERE config_hash = ?1 AND state = 'done' AND cached_from IS NULL "
                               "AND snapshots = ?2 ORDER BY id LIMIT 1",
                           config_hash, snapshots);
    if (!s) return s.error();
    Result<bool> row = (*s)->step();
    if (!row) return row.error();
    if (!*row) return std::optional<PointRow>();
    return std::optional<PointRow>(impl_->read_point(**s));
  });
}

Status Store::complete_from_cache(std::int64_t point_id, const WorkerId& worker, std::int64_t source_point_id) {
  return impl_->writing([&]() -> Status {
    std::int64_t original = 0;
    std::string series;
    {
      Result<BoundStatement> src = impl_->bound(
          "SELECT s.state, s.config_hash, coalesce(s.cached_from, s.id), s.series_path, p.config_hash "
          "FROM points s, points p WHERE s.id = ?1 AND p.id = ?2",
          source_point_id, point_id);
      if (!src) return src.error();
      Result<bool> row = (*src)->step();
      if (!row) return row.error();
      if (!*row) {
        return make_db_error(DbErrorKind::not_found, "no point " + std::to_string(source_point_id) + " or " +
                                                         std::to_string(point_id));
      }
      if ((*src)->column_text(0) != "done") {
        return make_db_error(DbErrorKind::invalid_argument,
                             "cache source point " + std::to_string(source_point_id) + " is not done");
      }
      if ((*src)->column_text(1) != (*src)->column_text(4)) {
        return make_db_error(DbErrorKind::invalid_argument,
                             "cache source point " + std::to_string(source_point_id) +
                                 " has another config hash than point " + std::to_string(point_id));
      }
      original = (*src)->column_int(2);
      series = (*src)->column_text(3);
    }
    // The source's series path is already in stored (relative) form.
    Result<std::int64_t> study_id = impl_->mark_done(point_id, worker, series, original);
    if (!study_id) return study_id.error();
    for (const char* sql :
         {"INSERT OR REPLACE INTO results (point_id, name, value, unit) "
          "SELECT ?1, name, value, unit FROM results WHERE point_id = ?2",
          "INSERT OR REPLACE INTO provenance (point_id, demcal_version, git_commit, solver_settings, host, "
          "wall_time_s, particle_count, rod_count, dt, steps, energy_error, stop_reason) "
          "SELECT ?1, demcal_version, git_commit, solver_settings, host, wall_time_s, particle_count, rod_count, "
          "dt, steps, energy_error, stop_reason FROM provenance WHERE point_id = ?2"}) {
      Result<BoundStatement> copy = impl_->bound(sql, point_id, original);
      if (!copy) return copy.error();
      if (Status ran = (*copy)->run(); !ran) return ran;
    }
    return impl_->record_result_columns(*study_id, point_id);
  });
}

}  // namespace demcal::db
