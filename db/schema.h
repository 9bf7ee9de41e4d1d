#pragma once
// The schema as a numbered list of forward migrations (docs/schema.md describes the result).
// Migration i takes a database from user_version i-1 to i. open() applies the pending ones in
// one BEGIN IMMEDIATE transaction; a database whose user_version is above the newest one
// this binary knows is refused and left untouched.
#include <string>
#include <vector>

#include "db/result.h"

namespace demcal::db {

class SqliteConnection;

struct Migration {
  int version;              // user_version after it ran
  const char* description;
  const char* sql;
};

// All migrations, in order; the last one's version is the schema this binary writes.
const std::vector<Migration>& migrations();
int latest_schema_version();

// demcal's PRAGMA application_id ("demc"), set by migration 1; a database with another
// non-zero application_id is refused.
constexpr int kApplicationId = 0x64656d63;

// Reads user_version (no write). Fails on a file that is not a database.
Result<int> read_schema_version(SqliteConnection& connection);

// Refuses (newer_schema / invalid_argument) a database newer than this binary or not
// demcal's; reads only, writes nothing.
Status check_compatible(SqliteConnection& connection);

// Refuses (newer_schema / invalid_argument, nothing written) a database that is newer than
// this binary or is not demcal's; otherwise brings it to `target` (default: latest).
// Re-checks the version inside the write transaction, so two processes opening an old
// database at once migrate it once.
Status migrate(SqliteConnection& connection, int target = -1);

}  // namespace demcal::db
