#include "db/sqlite_connection.h"

#include <gtest/gtest.h>
#include <sqlite3.h>

#include <filesystem>

namespace demcal::db {
namespace {

std::string query_text(sqlite3* db, const char* sql) {
  sqlite3_stmt* stmt = nullptr;
  EXPECT_EQ(sqlite3_prepare_v2(db, sql, -1, &stmt, nullptr), SQLITE_OK);
  std::string out;
  if (sqlite3_step(stmt) == SQLITE_ROW) out = reinterpret_cast<const char*>(sqlite3_column_text(stmt, 0));
  sqlite3_finalize(stmt);
  return out;
}

TEST(SqliteConnection, OpensFileInWalModeWithForeignKeys) {
  const auto path = std::filesystem::temp_directory_path() / "demcal_conn_test.db";
  std::filesystem::remove(path);
  DbError error;
  auto conn = SqliteConnection::open(path.string(), {}, &error);
  ASSERT_TRUE(conn) << error.message;
  EXPECT_EQ(query_text(conn->handle(), "PRAGMA journal_mode"), "wal");
  EXPECT_EQ(query_text(conn->handle(), "PRAGMA foreign_keys"), "1");
  conn.reset();
  std::filesystem::remove(path);
}

TEST(SqliteConnection, ReadOnlyOpenOfMissingFileFailsAndCreatesNothing) {
  const auto path = std::filesystem::temp_directory_path() / "demcal_conn_missing.db";
  std::filesystem::remove(path);
  DbError error;
  ConnectionOptions options;
  options.read_only = true;
  EXPECT_FALSE(SqliteConnection::open(path.string(), options, &error));
  EXPECT_NE(error.message.find(path.string()), std::string::npos) << error.message;
  EXPECT_FALSE(std::filesystem::exists(path));
}

TEST(SqliteConnection, ExecReportsTheFailingSql) {
  DbError error;
  auto conn = SqliteConnection::open(":memory:", {}, &error);
  ASSERT_TRUE(conn);
  EXPECT_FALSE(conn->exec("SELEC 1", &error));
  EXPECT_NE(error.message.find("SELEC 1"), std::string::npos) << error.message;
  EXPECT_EQ(error.code, SQLITE_ERROR);
}

}  // namespace
}  // namespace demcal::db
