#include "db/sqlite_connection.h"

#include <sqlite3.h>

#include <cstring>

namespace demcal::db {
namespace {

DbError make_error(sqlite3* db, int rc, const std::string& what) {
  const int primary = rc & 0xff;
  DbError e;
  e.code = primary;
  e.retryable = primary == SQLITE_BUSY || primary == SQLITE_LOCKED;
  e.message = what + ": " + (db != nullptr ? sqlite3_errmsg(db) : sqlite3_errstr(rc));
  // "disk I/O error" alone does not say that the disk is full: name the system's reason.
  if (db != nullptr && (primary == SQLITE_FULL || primary == SQLITE_IOERR) && sqlite3_system_errno(db) != 0) {
    e.message += std::string(": ") + std::strerror(sqlite3_system_errno(db));
  }
  if (primary == SQLITE_FULL || primary == SQLITE_IOERR) {
    e.message += " (is the disk full or the database folder not writable?)";
  }
  return e;
}

}  // namespace

void SqliteConnection::Closer::operator()(sqlite3* db) const noexcept { sqlite3_close_v2(db); }

std::optional<SqliteConnection> SqliteConnection::open(const std::string& path, const ConnectionOptions& options,
                                                       DbError* error) {
  sqlite3* raw = nullptr;
  const int flags = (options.read_only ? SQLITE_OPEN_READONLY : (SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE)) |
                    SQLITE_OPEN_NOMUTEX | SQLITE_OPEN_URI;
  const int rc = sqlite3_open_v2(path.c_str(), &raw, flags, nullptr);
  SqliteConnection conn(raw, path);  // owns raw even on failure, so it is closed
  if (rc != SQLITE_OK) {
    if (error != nullptr) *error = make_error(raw, rc, "cannot open database '" + path + "'");
    return std::nullopt;
  }
  sqlite3_busy_timeout(raw, options.busy_timeout_ms);
  sqlite3_extended_result_codes(raw, 1);
  if (!options.read_only && options.wal) {
    // WAL lets readers (status, results, query) run while a runner commits.
    if (!conn.exec("PRAGMA journal_mode=WAL; PRAGMA synchronous=NORMAL;", error)) return std::nullopt;
  }
  if (!conn.exec("PRAGMA foreign_keys=ON;", error)) return std::nullopt;
  return conn;
}

DbError SqliteConnection::error_for(int rc, const std::string& what) const {
  return make_error(db_.get(), rc, what + " in '" + path_ + "'");
}

bool SqliteConnection::exec(const std::string& sql, DbError* error) {
  char* message = nullptr;
  const int rc = sqlite3_exec(db_.get(), sql.c_str(), nullptr, nullptr, &message);
  if (rc != SQLITE_OK) {
    if (error != nullptr) {
      *error = make_error(db_.get(), rc, "in '" + path_ + "'");
      if (message != nullptr) error->message = "in '" + path_ + "': " + message + " (SQL: " + sql.substr(0, 120) + ")";
    }
    sqlite3_free(message);
    return false;
  }
  return true;
}

}  // namespace demcal::db
