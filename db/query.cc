#include "db/query.h"

#include <sqlite3.h>

#include <array>
#include <charconv>
#include <chrono>
#include <cstring>

#include "db/sqlite_connection.h"
#include "db/sqlite_statement.h"

namespace demcal::db {
namespace {

// PRAGMAs that only read and reveal nothing beyond the schema; any PRAGMA given a value
// ("= x") is denied except those that take a table or index name as argument.
constexpr std::array<const char*, 12> kReadPragmas = {
    "table_info", "table_xinfo", "table_list", "index_list", "index_info", "index_xinfo",
    "foreign_key_list", "user_version", "schema_version", "application_id", "quick_check", "integrity_check"};
constexpr std::array<const char*, 7> kPragmasWithNameArgument = {
    "table_info", "table_xinfo", "table_list", "index_list", "index_info", "index_xinfo", "foreign_key_list"};
// Functions that could touch the outside world even on a read-only connection.
constexpr std::array<const char*, 5> kDeniedFunctions = {"load_extension", "readfile", "writefile", "edit",
                                                         "fts3_tokenizer"};

template <std::size_t N>
bool contains(const std::array<const char*, N>& list, const char* name) {
  if (name == nullptr) return false;
  for (const char* entry : list) {
    if (sqlite3_stricmp(entry, name) == 0) return true;
  }
  return false;
}

struct Guard {
  std::string denied;  // what the authorizer refused first, for the message
  std::chrono::steady_clock::time_point deadline;
  bool timed_out = false;
};

const char* action_name(int action) {
  switch (action) {
    case SQLITE_ATTACH: return "ATTACH";
    case SQLITE_DETACH: return "DETACH";
    case SQLITE_INSERT: return "INSERT";
    case SQLITE_UPDATE: return "UPDATE";
    case SQLITE_DELETE: return "DELETE";
    case SQLITE_TRANSACTION: return "a transaction statement";
    case SQLITE_SAVEPOINT: return "SAVEPOINT";
    case SQLITE_ANALYZE: return "ANALYZE";
    case SQLITE_REINDEX: return "REINDEX";
    case SQLITE_ALTER_TABLE: return "ALTER TABLE";
    case SQLITE_CREATE_TEMP_TABLE: return "CREATE TEMP TABLE";
    case SQLITE_CREATE_TEMP_TRIGGER: return "CREATE TEMP TRIGGER";
    case SQLITE_CREATE_TEMP_VIEW: return "CREATE TEMP VIEW";
    case SQLITE_CREATE_TEMP_INDEX: return "CREATE TEMP INDEX";
    case SQLITE_CREATE_VTABLE: return "CREATE VIRTUAL TABLE";
    default: return "a statement that is not a plain SELECT";
  }
}

int authorize(void* user, int action, const char* arg1, const char* arg2, const char*, const char*) {
  auto* guard = static_cast<Guard*>(user);
  auto deny = [&](std::string what) {
    if (guard->denied.empty()) guard->denied = std::move(what);
    return SQLITE_DENY;
  };
  switch (action) {
    case SQLITE_SELECT:
    case SQLITE_READ:
    case SQLITE_RECURSIVE:
      return SQLITE_OK;
    case SQLITE_UPDATE:
      // SQLite itself asks for UPDATE on sqlite_schema's columns when a SELECT uses a
      // table-valued function (json_each, pragma_table_info). Allowing it opens nothing: a
      // real UPDATE of the schema still fails on stmt_readonly, DEFENSIVE and the read-only
      // file (tested).
      if (arg1 != nullptr && (sqlite3_stricmp(arg1, "sqlite_master") == 0 ||
                              sqlite3_stricmp(arg1, "sqlite_schema") == 0)) {
        return SQLITE_OK;
      }
      return deny(action_name(action));
    case SQLITE_FUNCTION:  // arg2 is the function's name
      if (contains(kDeniedFunctions, arg2)) return deny(std::string("the function ") + arg2 + "()");
      return SQLITE_OK;
    case SQLITE_PRAGMA:  // arg1 the pragma, arg2 its value or argument
      if (contains(kReadPragmas, arg1) && (arg2 == nullptr || contains(kPragmasWithNameArgument, arg1))) {
        return SQLITE_OK;
      }
      return deny(std::string("PRAGMA ") + (arg1 != nullptr ? arg1 : "") + (arg2 != nullptr ? " = ..." : ""));
    default:
      return deny(action_name(action));
  }
}

int check_deadline(void* user) {
  auto* guard = static_cast<Guard*>(user);
  if (std::chrono::steady_clock::now() > guard->deadline) {
    guard->timed_out = true;
    return 1;  // interrupts the statement
  }
  return 0;
}

bool only_separators(const char* text) {
  for (; *text != '\0'; ++text) {
    if (*text != ';' && *text != ' ' && *text != '\t' && *text != '\n' && *text != '\r') return false;
  }
  return true;
}

DbError denied(std::string message) { return make_db_error(DbErrorKind::denied, std::move(message)); }

}  // namespace

std::string to_text(const QueryCell& cell) {
  if (std::holds_alternative<std::monostate>(cell)) return {};
  if (const auto* i = std::get_if<std::int64_t>(&cell)) return std::to_string(*i);
  if (const auto* d = std::get_if<double>(&cell)) {
    std::array<char, 32> buffer{};
    auto [end, ec] = std::to_chars(buffer.data(), buffer.data() + buffer.size(), *d);
    return ec == std::errc() ? std::string(buffer.data(), end) : std::string("nan");
  }
  return std::get<std::string>(cell);
}

Result<QueryResult> run_read_only_query(const std::string& db_path, const std::string& sql,
                                        const QueryOptions& options) {
  ConnectionOptions connection_options;
  connection_options.read_only = true;
  DbError error;
  std::optional<SqliteConnection> connection = SqliteConnection::open(db_path, connection_options, &error);
  if (!connection) return error;
  sqlite3* db = connection->handle();

  // Belt and braces: the file is opened read-only, and on top of that nothing may load code,
  // attach another file, touch the schema or create temp objects (which a read-only
  // connection would otherwise allow).
  sqlite3_db_config(db, SQLITE_DBCONFIG_ENABLE_LOAD_EXTENSION, 0, nullptr);
  sqlite3_db_config(db, SQLITE_DBCONFIG_DEFENSIVE, 1, nullptr);
  sqlite3_db_config(db, SQLITE_DBCONFIG_TRUSTED_SCHEMA, 0, nullptr);
  sqlite3_limit(db, SQLITE_LIMIT_ATTACHED, 0);
  Guard guard;
  guard.deadline = std::chrono::steady_clock::now() +
                   std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                       std::chrono::duration<double>(options.timeout_s));
  sqlite3_set_authorizer(db, authorize, &guard);
  sqlite3_progress_handler(db, 10000, check_deadline, &guard);

  sqlite3_stmt* raw = nullptr;
  const char* tail = nullptr;
  const int rc = sqlite3_prepare_v2(db, sql.c_str(), static_cast<int>(sql.size()), &raw, &tail);
  // Owned at once, so every return below finalizes it.
  std::unique_ptr<sqlite3_stmt, int (*)(sqlite3_stmt*)> stmt(raw, sqlite3_finalize);
  if (rc != SQLITE_OK) {
    if (!guard.denied.empty()) {
      return denied("demcal query is read-only: " + guard.denied + " is not allowed");
    }
    return connection->error_for(rc, "cannot prepare the query");
  }
  if (stmt == nullptr) return make_db_error(DbErrorKind::invalid_argument, "the query is empty");
  if (tail != nullptr && !only_separators(tail)) {
    return make_db_error(DbErrorKind::invalid_argument, "demcal query runs one statement at a time; remove: '" +
                                                            std::string(tail).substr(0, 80) + "'");
  }
  if (sqlite3_stmt_readonly(stmt.get()) == 0) {
    return denied("demcal query is read-only: the statement would write");
  }

  QueryResult result;
  const int n = sqlite3_column_count(stmt.get());
  for (int c = 0; c < n; ++c) {
    const char* name = sqlite3_column_name(stmt.get(), c);
    result.columns.emplace_back(name != nullptr ? name : "");
  }
  for (;;) {
    const int step = sqlite3_step(stmt.get());
    if (step == SQLITE_DONE) break;
    if (step != SQLITE_ROW) {
      if (guard.timed_out) {
        return make_db_error(DbErrorKind::invalid_argument,
                             "the query ran longer than " + std::to_string(options.timeout_s) + " s and was stopped");
      }
      if (!guard.denied.empty()) return denied("demcal query is read-only: " + guard.denied + " is not allowed");
      return connection->error_for(step, "query failed");
    }
    if (result.rows.size() >= options.max_rows) {
      return make_db_error(DbErrorKind::invalid_argument, "the query returns more than " +
                                                              std::to_string(options.max_rows) +
                                                              " rows: add a LIMIT or a WHERE clause");
    }
    std::vector<QueryCell> row;
    row.reserve(static_cast<std::size_t>(n));
    for (int c = 0; c < n; ++c) {
      switch (sqlite3_column_type(stmt.get(), c)) {
        case SQLITE_INTEGER: row.emplace_back(static_cast<std::int64_t>(sqlite3_column_int64(stmt.get(), c))); break;
        case SQLITE_FLOAT: row.emplace_back(sqlite3_column_double(stmt.get(), c)); break;
        case SQLITE_TEXT: {
          const auto* text = reinterpret_cast<const char*>(sqlite3_column_text(stmt.get(), c));
          row.emplace_back(std::string(text, static_cast<std::size_t>(sqlite3_column_bytes(stmt.get(), c))));
          break;
        }
        case SQLITE_BLOB:
          row.emplace_back("<blob " + std::to_string(sqlite3_column_bytes(stmt.get(), c)) + " bytes>");
          break;
        default: row.emplace_back(std::monostate{}); break;
      }
    }
    result.rows.push_back(std::move(row));
  }
  return result;
}

}  // namespace demcal::db
