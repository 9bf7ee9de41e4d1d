#pragma once
// The read-only query path of `demcal query "SQL"`: the database is opened with
// SQLITE_OPEN_READONLY, extension loading off, SQLITE_DBCONFIG_DEFENSIVE on, and an
// authorizer that allows only SELECT, reading columns, harmless functions and a whitelist of
// reading PRAGMAs. ATTACH, writes of any kind, temp objects, VACUUM INTO, load_extension,
// transactions and PRAGMAs that set something are denied; the file is never modified.
#include <cstdint>
#include <string>
#include <variant>
#include <vector>

#include "db/result.h"

namespace demcal::db {

// NULL, INTEGER, REAL or TEXT (a BLOB is shown as text "<blob N bytes>").
using QueryCell = std::variant<std::monostate, std::int64_t, double, std::string>;

struct QueryOptions {
  std::size_t max_rows = 1000000;  // more rows: refused with a message (kind invalid_argument)
  double timeout_s = 60;           // a statement running longer is interrupted
};

struct QueryResult {
  std::vector<std::string> columns;
  std::vector<std::vector<QueryCell>> rows;
};

// Runs exactly one statement (trailing ';' and whitespace allowed) read-only.
Result<QueryResult> run_read_only_query(const std::string& db_path, const std::string& sql,
                                        const QueryOptions& options = {});

// Text form of a cell for tables and CSV: "" for NULL, the shortest round-trip form for REAL.
std::string to_text(const QueryCell& cell);

}  // namespace demcal::db
