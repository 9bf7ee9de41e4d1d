#pragma once
// RAII owner of one sqlite3* with demcal's settings: WAL journal, a busy timeout, foreign
// keys on. Read-only connections are opened with SQLITE_OPEN_READONLY.
#include <memory>
#include <optional>
#include <string>

#include "db/db_error.h"

struct sqlite3;

namespace demcal::db {

struct ConnectionOptions {
  bool read_only = false;    // open with SQLITE_OPEN_READONLY; never creates the file
  int busy_timeout_ms = 30000;  // how long a writer waits for another's lock before SQLITE_BUSY
  // Switch a writable database to WAL journal on open. The store turns this off and switches
  // only after it has checked the schema version, because changing the journal mode writes
  // the file header, and a database from a newer demcal must be left byte-identical.
  bool wal = true;
};

class SqliteConnection {
 public:
  // Opens (creating unless read-only) the database at `path` (":memory:" for tests).
  static std::optional<SqliteConnection> open(const std::string& path, const ConnectionOptions& options,
                                              DbError* error);

  SqliteConnection(SqliteConnection&&) noexcept = default;
  SqliteConnection& operator=(SqliteConnection&&) noexcept = default;
  ~SqliteConnection() = default;

  sqlite3* handle() const noexcept { return db_.get(); }
  const std::string& path() const noexcept { return path_; }

  // Runs SQL that returns no rows (one or more statements).
  bool exec(const std::string& sql, DbError* error);

  // The error SQLite reports for `rc` on this connection, prefixed with `what`.
  DbError error_for(int rc, const std::string& what) const;

 private:
  struct Closer {
    void operator()(sqlite3* db) const noexcept;
  };
  SqliteConnection(sqlite3* db, std::string path) : db_(db), path_(std::move(path)) {}
  std::unique_ptr<sqlite3, Closer> db_;
  std::string path_;
};

}  // namespace demcal::db
