#pragma once
// A transaction that rolls back unless committed (SQLiteCpp's rule): leaving the scope by an
// early return or an error undoes everything since begin(). Writers use BEGIN IMMEDIATE, so
// the write lock is taken (or waited for, under the busy timeout) before the first read,
// and a transaction never fails half-way on a lock upgrade.
#include "db/result.h"

namespace demcal::db {

class SqliteConnection;

class Transaction {
 public:
  enum class Mode { deferred, immediate };

  static Result<Transaction> begin(SqliteConnection& connection, Mode mode);

  Transaction(Transaction&& other) noexcept : connection_(other.connection_), active_(other.active_) {
    other.active_ = false;
  }
  Transaction& operator=(Transaction&&) = delete;
  Transaction(const Transaction&) = delete;
  ~Transaction();  // rolls back if still active; noexcept

  Status commit();

 private:
  explicit Transaction(SqliteConnection& connection) : connection_(&connection), active_(true) {}
  SqliteConnection* connection_;
  bool active_;
};

}  // namespace demcal::db
