#include "db/sqlite_statement.h"

#include <sqlite3.h>

#include <cmath>
#include <cstring>
#include <limits>

namespace demcal::db {
namespace {

DbError statement_error(sqlite3* db, int rc, sqlite3_stmt* stmt) {
  const int primary = rc & 0xff;
  DbError e;
  e.code = primary;
  e.retryable = primary == SQLITE_BUSY || primary == SQLITE_LOCKED;
  e.message = std::string(db != nullptr ? sqlite3_errmsg(db) : sqlite3_errstr(rc));
  // "disk I/O error" alone does not say that the disk is full: name the system's reason.
  if (db != nullptr && (primary == SQLITE_FULL || primary == SQLITE_IOERR) && sqlite3_system_errno(db) != 0) {
    e.message += std::string(": ") + std::strerror(sqlite3_system_errno(db));
  }
  if (stmt != nullptr) {
    const char* sql = sqlite3_sql(stmt);
    if (sql != nullptr) e.message += " (SQL: " + std::string(sql).substr(0, 160) + ")";
  }
  return e;
}

}  // namespace

void Statement::Finalizer::operator()(sqlite3_stmt* stmt) const noexcept { sqlite3_finalize(stmt); }

Result<Statement> Statement::prepare(sqlite3* db, std::string_view sql) {
  sqlite3_stmt* raw = nullptr;
  const int rc = sqlite3_prepare_v3(db, sql.data(), static_cast<int>(sql.size()), SQLITE_PREPARE_PERSISTENT, &raw,
                                    nullptr);
  if (rc != SQLITE_OK) {
    sqlite3_finalize(raw);
    DbError e = statement_error(db, rc, nullptr);
    e.message += " (SQL: " + std::string(sql.substr(0, 160)) + ")";
    return e;
  }
  if (raw == nullptr) {
    return make_db_error(DbErrorKind::invalid_argument, "empty SQL statement");
  }
  return Statement(raw);
}

void Statement::bind(int index, std::int64_t value) noexcept {
  const int rc = sqlite3_bind_int64(stmt_.get(), index, value);
  if (rc != SQLITE_OK && bind_rc_ == 0) bind_rc_ = rc;
}

void Statement::bind(int index, double value) noexcept {
  const int rc = sqlite3_bind_double(stmt_.get(), index, value);
  if (rc != SQLITE_OK && bind_rc_ == 0) bind_rc_ = rc;
}

void Statement::bind(int index, std::string_view value) noexcept {
  const int rc = sqlite3_bind_text64(stmt_.get(), index, value.data(), value.size(), SQLITE_TRANSIENT, SQLITE_UTF8);
  if (rc != SQLITE_OK && bind_rc_ == 0) bind_rc_ = rc;
}

void Statement::bind_null(int index) noexcept {
  const int rc = sqlite3_bind_null(stmt_.get(), index);
  if (rc != SQLITE_OK && bind_rc_ == 0) bind_rc_ = rc;
}

void Statement::bind_text_or_null(int index, const std::string& value) noexcept {
  if (value.empty()) bind_null(index); else bind(index, value);
}

Result<bool> Statement::step() {
  sqlite3* db = sqlite3_db_handle(stmt_.get());
  if (bind_rc_ != 0) {
    DbError e = statement_error(nullptr, bind_rc_, stmt_.get());
    e.message = "cannot bind a parameter: " + e.message;
    return e;
  }
  const int rc = sqlite3_step(stmt_.get());
  if (rc == SQLITE_ROW) return true;
  if (rc == SQLITE_DONE) return false;
  return statement_error(db, rc, stmt_.get());
}

Status Statement::run() {
  for (;;) {
    Result<bool> row = step();
    if (!row) return row.error();
    if (!*row) return {};
  }
}

bool Statement::is_null(int column) const noexcept { return sqlite3_column_type(stmt_.get(), column) == SQLITE_NULL; }

std::int64_t Statement::column_int(int column) const noexcept { return sqlite3_column_int64(stmt_.get(), column); }

double Statement::column_double(int column) const noexcept {
  if (is_null(column)) return std::numeric_limits<double>::quiet_NaN();
  return sqlite3_column_double(stmt_.get(), column);
}

std::string Statement::column_text(int column) const {
  const unsigned char* text = sqlite3_column_text(stmt_.get(), column);
  if (text == nullptr) return {};
  return std::string(reinterpret_cast<const char*>(text), static_cast<std::size_t>(sqlite3_column_bytes(stmt_.get(), column)));
}

std::optional<double> Statement::column_optional_double(int column) const noexcept {
  if (is_null(column)) return std::nullopt;
  return sqlite3_column_double(stmt_.get(), column);
}

std::optional<std::int64_t> Statement::column_optional_int(int column) const noexcept {
  if (is_null(column)) return std::nullopt;
  return sqlite3_column_int64(stmt_.get(), column);
}

void Statement::reset() noexcept {
  sqlite3_reset(stmt_.get());
  sqlite3_clear_bindings(stmt_.get());
  bind_rc_ = 0;
}

}  // namespace demcal::db
