#pragma once
// The db library's error value: what went wrong (kind), SQLite's result code when SQLite
// reported it, whether trying again can help, and a message that names the file and the rule.
#include <string>

namespace demcal::db {

enum class DbErrorKind {
  sqlite,          // SQLite refused a statement: `code` holds its primary result code
  not_found,       // no study / point / calibration with that id
  lease_lost,      // the point is no longer leased to this worker (expired, reclaimed, cancelled)
  newer_schema,    // the database was written by a newer demcal; it was not modified
  invalid_argument,// the caller passed something the store refuses (empty name, bad lease...)
  denied,          // the read-only query path refused a statement
  io,              // a file or folder could not be created, written, renamed or synced
  corrupt,         // a series file is truncated, corrupt or lacks what it should hold
};

struct DbError {
  int code = 0;            // SQLite primary result code, or 0 for errors of demcal's own
  bool retryable = false;  // true for SQLITE_BUSY / SQLITE_LOCKED
  std::string message;
  DbErrorKind kind = DbErrorKind::sqlite;
};

// An error of demcal's own (code 0, not retryable).
inline DbError make_db_error(DbErrorKind kind, std::string message) {
  DbError e;
  e.kind = kind;
  e.message = std::move(message);
  return e;
}

}  // namespace demcal::db
