#pragma once
// Internal to db/: the state behind Store and the helpers its sources share. Not part of
// the public API (the runner includes store.h only).
#include <sqlite3.h>

#include <chrono>
#include <cstdint>
#include <optional>
#include <random>
#include <string>
#include <thread>
#include <type_traits>
#include <unordered_map>
#include <utility>

#include "db/sqlite_connection.h"
#include "db/sqlite_statement.h"
#include "db/sqlite_transaction.h"
#include "db/store.h"

namespace demcal::db {

// The columns of `points` in the order read_point() expects them.
inline constexpr const char* kPointColumns =
    "id, study_id, idx, scenario, parameters, config_hash, state, attempts, worker, lease_until, "
    "heartbeat_at, started_at, finished_at, error, cached_from, series_path, checkpoint_path, snapshots";

struct Store::Impl {
  Impl(SqliteConnection connection, StoreOptions store_options)
      : conn(std::move(connection)), options(std::move(store_options)) {}

  SqliteConnection conn;
  StoreOptions options;
  Clock clock;
  std::string path;
  std::string db_dir;       // absolute folder of the database file; "" for :memory:
  std::string results_dir;  // absolute
  std::string host;         // this host's name, for the dead-pid check
  long pid = 0;
  std::minstd_rand jitter;
  // Declared after conn so that the statements are finalized before the connection closes.
  std::unordered_map<std::string, Statement> statements;

  double now() const { return clock(); }

  // The statement for `sql`, prepared on first use and kept.
  Result<Statement*> stmt(const std::string& sql) {
    auto it = statements.find(sql);
    if (it != statements.end()) return &it->second;
    Result<Statement> prepared = Statement::prepare(conn.handle(), sql);
    if (!prepared) return prepared.error();
    return &statements.emplace(sql, std::move(prepared).value()).first->second;
  }

  // The kept statement for `sql` with `values` bound to ?1, ?2, ...; reset when the returned
  // handle goes out of scope. Bind a parameter that only some calls use on the handle itself.
  template <class... Values>
  Result<BoundStatement> bound(const std::string& sql, const Values&... values) {
    Result<Statement*> s = stmt(sql);
    if (!s) return s.error();
    BoundStatement use(**s);
    bind_all(**s, values...);
    return Result<BoundStatement>(std::move(use));
  }

  // The row `sql` selects with `id` bound to ?1, as `read` makes it of the statement; a
  // not_found "no <what> <id>" when there is none.
  template <class Read>
  auto row_by_id(const std::string& sql, std::int64_t id, const char* what, Read&& read)
      -> Result<std::decay_t<decltype(read(std::declval<const Statement&>()))>> {
    Result<BoundStatement> s = bound(sql, id);
    if (!s) return s.error();
    Result<bool> row = (*s)->step();
    if (!row) return row.error();
    if (!*row) return make_db_error(DbErrorKind::not_found, std::string("no ") + what + " " + std::to_string(id));
    return read(**s);
  }

  std::int64_t changes() const { return sqlite3_changes64(conn.handle()); }
  std::int64_t last_rowid() const { return sqlite3_last_insert_rowid(conn.handle()); }

  // Runs `body` (which opens its own transaction) again while it fails with a retryable
  // error (SQLITE_BUSY/LOCKED), sleeping 1 ms, 2 ms, ... up to 200 ms with jitter, for at most
  // options.busy_retry_s of real time (not the store's clock: the fake clock of tests stands
  // still).
  template <class F>
  auto retrying(F&& body) -> decltype(body()) {
    const auto start = std::chrono::steady_clock::now();
    double delay_s = 0.001;
    for (;;) {
      auto result = body();
      if (result.ok() || !result.error().retryable) return result;
      const double waited = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      if (waited > options.busy_retry_s) {
        DbError e = result.error();
        e.message = "database '" + path + "' stayed locked by other processes for " +
                    std::to_string(static_cast<int>(waited)) + " s: " + e.message;
        return e;
      }
      std::uniform_real_distribution<double> spread(0.5, 1.5);
      std::this_thread::sleep_for(std::chrono::duration<double>(delay_s * spread(jitter)));
      delay_s = std::min(delay_s * 2, 0.2);
    }
  }

  // Runs `body` in one BEGIN IMMEDIATE transaction (the write lock taken before the first
  // read), committed when body succeeds and rolled back when it fails; the whole again while it
  // fails retryably (retrying). body's statements are reset before the commit.
  template <class F>
  auto writing(F&& body) -> decltype(body()) {
    return retrying([&]() -> decltype(body()) {
      Result<Transaction> tx = Transaction::begin(conn, Transaction::Mode::immediate);
      if (!tx) return tx.error();
      auto result = body();
      if (!result) return result;
      if (Status committed = tx->commit(); !committed) return committed.error();
      return result;
    });
  }

  // Runs `body` in one deferred (read) transaction, so that its several reads see one snapshot
  // even while runners commit; retried as `writing`. Nothing to commit: it ends by rollback.
  template <class F>
  auto reading(F&& body) -> decltype(body()) {
    return retrying([&]() -> decltype(body()) {
      Result<Transaction> tx = Transaction::begin(conn, Transaction::Mode::deferred);
      if (!tx) return tx.error();
      return body();
    });
  }

  // Paths under the database's folder are stored relative to it, so a database moved with
  // its results folder still finds its files; the API deals in absolute paths.
  std::string to_stored_path(const std::string& absolute) const;
  std::string to_absolute_path(const std::string& stored) const;

  PointRow read_point(const Statement& s, int first_column = 0) const;
  // After an UPDATE guarded by "state = 'running' AND worker = ?" changed nothing: why.
  DbError lease_error(std::int64_t point_id, const WorkerId& worker, const char* action);
  // Marks a point that `worker` holds done, with its series file (stored form) and, for a copy
  // from the cache, the original it copies (else cached_from stays as it is); clears lease,
  // checkpoint and error. Returns the point's study. Inside the caller's transaction.
  Result<std::int64_t> mark_done(std::int64_t point_id, const WorkerId& worker, const std::string& stored_series_path,
                                 std::optional<std::int64_t> cached_from);
  Status require_study(std::int64_t study_id);

  // Inserts points (scenario defaults to the study's); records new parameter columns and
  // rebuilds the study's wide view if there were any. Inside the caller's transaction.
  Result<std::vector<std::int64_t>> insert_points(std::int64_t study_id, const std::string& study_scenario,
                                                  const std::vector<NewPoint>& points);
  // Recreates view study_<id>_results from study_columns. Inside the caller's transaction.
  Status rebuild_view(std::int64_t study_id);
  // Records result names of a point as columns of its study; rebuilds the view when new.
  Status record_result_columns(std::int64_t study_id, std::int64_t point_id);
  // Expired leases and leases of dead local processes back to queued. Inside a transaction.
  Result<std::int64_t> reclaim_locked(double now);
};

}  // namespace demcal::db
