#pragma once
// RAII owner of one prepared sqlite3_stmt, with typed binds and column reads. Statements are
// prepared once and kept (see Store); a StatementReset guard resets one and clears its
// bindings when the scope that used it ends, so a kept statement never holds a read lock.
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <string_view>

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

}  // namespace demcal::db
