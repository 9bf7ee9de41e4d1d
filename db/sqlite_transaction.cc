#include "db/sqlite_transaction.h"

#include <sqlite3.h>

#include "db/sqlite_connection.h"

namespace demcal::db {

Result<Transaction> Transaction::begin(SqliteConnection& connection, Mode mode) {
  const char* sql = mode == Mode::immediate ? "BEGIN IMMEDIATE" : "BEGIN DEFERRED";
  const int rc = sqlite3_exec(connection.handle(), sql, nullptr, nullptr, nullptr);
  if (rc != SQLITE_OK) return connection.error_for(rc, "cannot begin a transaction");
  return Transaction(connection);
}

Transaction::~Transaction() {
  // After a failed COMMIT (e.g. SQLITE_BUSY) the transaction is still open: roll it back.
  if (active_ && sqlite3_get_autocommit(connection_->handle()) == 0) {
    sqlite3_exec(connection_->handle(), "ROLLBACK", nullptr, nullptr, nullptr);
  }
}

Status Transaction::commit() {
  const int rc = sqlite3_exec(connection_->handle(), "COMMIT", nullptr, nullptr, nullptr);
  if (rc != SQLITE_OK) return connection_->error_for(rc, "cannot commit");
  active_ = false;
  return {};
}

}  // namespace demcal::db
