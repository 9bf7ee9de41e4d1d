#pragma once
// RAII owner of one prepared sqlite3_stmt, with typed binds and column reads. Statements are
// prepared once and kept (see Store); a StatementReset guard (or a BoundStatement, which also
// binds) resets one and clears its bindings when the scope that used it ends, so a kept
// statement never holds a read lock.
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <type_traits>
#include <utility>

#include "db/result.h"

struct sqlite3;
struct sqlite3_stmt;

namespace demcal::db {

class Statement {
 public:
  // Prepares exactly the first statement of `sql` (kept across resets: SQLITE_PREPARE_PERSISTENT).
  static Result<Statement> prepare(sqlite3* db, std::string_view sql);

  Statement(Statement&&) noexcept = default;
  Statement& operator=(Statement&&) noexcept = default;
  ~Statement() = default;

  // Parameters are 1-based, as in SQLite. A failing bind is remembered and reported by step().
  void bind(int index, std::int64_t value) noexcept;
  void bind(int index, int value) noexcept { bind(index, static_cast<std::int64_t>(value)); }
  void bind(int index, double value) noexcept;     // NaN is stored as NULL (SQLite's rule)
  void bind(int index, std::string_view value) noexcept;  // copied (SQLITE_TRANSIENT)
  void bind(int index, const std::string& value) noexcept { bind(index, std::string_view(value)); }
  void bind(int index, const char* value) noexcept { bind(index, std::string_view(value)); }
  void bind_null(int index) noexcept;
  template <class T>
  void bind(int index, const std::optional<T>& value) noexcept {
    if (value) bind(index, *value); else bind_null(index);
  }
  // Binds NULL for an empty string: optional text columns are NULL, not ''.
  void bind_text_or_null(int index, const std::string& value) noexcept;

  // One step: true when a row is available, false when done, an error otherwise.
  Result<bool> step();
  // Steps to the end, discarding rows (for writes).
  Status run();

  bool is_null(int column) const noexcept;
  std::int64_t column_int(int column) const noexcept;
  double column_double(int column) const noexcept;  // NULL reads as NaN
  std::string column_text(int column) const;         // NULL reads as ""
  std::optional<double> column_optional_double(int column) const noexcept;
  std::optional<std::int64_t> column_optional_int(int column) const noexcept;

  void reset() noexcept;  // reset and clear bindings
  sqlite3_stmt* handle() const noexcept { return stmt_.get(); }

 private:
  struct Finalizer {
    void operator()(sqlite3_stmt* stmt) const noexcept;
  };
  explicit Statement(sqlite3_stmt* stmt) : stmt_(stmt) {}
  std::unique_ptr<sqlite3_stmt, Finalizer> stmt_;
  int bind_rc_ = 0;  // first failing bind's result code, 0 if none
};

// Resets a statement at scope exit (whatever path leaves the scope).
class StatementReset {
 public:
  explicit StatementReset(Statement& statement) noexcept : statement_(statement) {}
  StatementReset(const StatementReset&) = delete;
  StatementReset& operator=(const StatementReset&) = delete;
  ~StatementReset() { statement_.reset(); }

 private:
  Statement& statement_;
};

// A text parameter that binds NULL when empty (Statement::bind_text_or_null), for bind_all.
struct TextOrNull {
  const std::string& text;
};

// Binds `values` to ?1, ?2, ... in order (each through Statement::bind, TextOrNull through
// bind_text_or_null); a failing bind is reported by step(), as for single binds.
template <class... Values>
void bind_all(Statement& statement, const Values&... values) noexcept {
  [[maybe_unused]] int index = 0;
  [[maybe_unused]] auto bind_one = [&](const auto& value) noexcept {
    ++index;
    if constexpr (std::is_same_v<std::decay_t<decltype(value)>, TextOrNull>) {
      statement.bind_text_or_null(index, value.text);
    } else {
      statement.bind(index, value);
    }
  };
  (bind_one(values), ...);
}

// A kept statement in use by one scope, its parameters bound: a movable StatementReset, so a
// function can hand back a statement ready to step inside a Result and the caller's scope still
// resets it (a moved-from one resets nothing).
class BoundStatement {
 public:
  explicit BoundStatement(Statement& statement) noexcept : statement_(&statement) {}
  BoundStatement(BoundStatement&& other) noexcept : statement_(std::exchange(other.statement_, nullptr)) {}
  BoundStatement& operator=(BoundStatement&&) = delete;
  BoundStatement(const BoundStatement&) = delete;
  BoundStatement& operator=(const BoundStatement&) = delete;
  ~BoundStatement() {
    if (statement_ != nullptr) statement_->reset();
  }

  Statement& operator*() const noexcept { return *statement_; }
  Statement* operator->() const noexcept { return statement_; }

 private:
  Statement* statement_;
};

}  // namespace demcal::db
