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

 private:
  struct Closer {
    void operator()(sqlite3* db) const noexcept;
  };
  SqliteConnection(sqlite3* db, std::string path) : db_(db), path_(std::move(path)) {}
  std::unique_ptr<sqlite3, Closer> db_;
  std::string path_;
};

}  // namespace demcal::db
