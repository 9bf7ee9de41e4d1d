#pragma once
// The db library's error value: SQLite's result code, whether trying again can help
// (SQLITE_BUSY / SQLITE_LOCKED), and a message that names the file and the statement.
#include <string>

namespace demcal::db {

struct DbError {
  int code = 0;            // SQLite primary result code, or 0 for errors of demcal's own
  bool retryable = false;  // true for SQLITE_BUSY / SQLITE_LOCKED
  std::string message;
};

}  // namespace demcal::db
