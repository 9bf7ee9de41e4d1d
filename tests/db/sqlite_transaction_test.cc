#include "db/sqlite_transaction.h"

#include <gtest/gtest.h>
#include <sqlite3.h>

#include "db/sqlite_connection.h"
#include "db/sqlite_statement.h"

namespace demcal::db {
namespace {

SqliteConnection memory_db() {
  DbError error;
  std::optional<SqliteConnection> conn = SqliteConnection::open(":memory:", {}, &error);
  EXPECT_TRUE(conn) << error.message;
  EXPECT_TRUE(conn->exec("CREATE TABLE t (x INTEGER)", &error)) << error.message;
  return std::move(*conn);
}

std::int64_t count_rows(SqliteConnection& conn) {
  Result<Statement> s = Statement::prepare(conn.handle(), "SELECT count(*) FROM t");
  EXPECT_TRUE(s.ok());
  EXPECT_TRUE(s->step().value());
  return s->column_int(0);
}

TEST(Transaction, RollsBackWhenLeftWithoutCommit) {
  SqliteConnection conn = memory_db();
  {
    Result<Transaction> tx = Transaction::begin(conn, Transaction::Mode::immediate);
    ASSERT_TRUE(tx.ok());
    DbError error;
    ASSERT_TRUE(conn.exec("INSERT INTO t VALUES (1)", &error));
    EXPECT_EQ(count_rows(conn), 1);
  }
  EXPECT_EQ(count_rows(conn), 0);
  EXPECT_NE(sqlite3_get_autocommit(conn.handle()), 0);  // no transaction left open
}

TEST(Transaction, CommitKeepsTheRows) {
  SqliteConnection conn = memory_db();
  {
    Result<Transaction> tx = Transaction::begin(conn, Transaction::Mode::immediate);
    ASSERT_TRUE(tx.ok());
    DbError error;
    ASSERT_TRUE(conn.exec("INSERT INTO t VALUES (1)", &error));
    ASSERT_TRUE(tx->commit().ok());
  }
  EXPECT_EQ(count_rows(conn), 1);
}

TEST(Statement, ResetGuardLetsAKeptStatementRunAgainWithFreshBindings) {
  SqliteConnection conn = memory_db();
  Result<Statement> insert = Statement::prepare(conn.handle(), "INSERT INTO t VALUES (?1)");
  ASSERT_TRUE(insert.ok());
  for (int i = 0; i < 3; ++i) {
    StatementReset reset(*insert);
    insert->bind(1, i);
    ASSERT_TRUE(insert->run().ok());
  }
  {
    StatementReset reset(*insert);  // bindings were cleared: NULL is inserted
    ASSERT_TRUE(insert->run().ok());
  }
  Result<Statement> nulls = Statement::prepare(conn.handle(), "SELECT count(*) FROM t WHERE x IS NULL");
  ASSERT_TRUE(nulls->step().value());
  EXPECT_EQ(nulls->column_int(0), 1);
  EXPECT_EQ(count_rows(conn), 4);
}

TEST(Statement, BindToAMissingParameterIsReportedByStep) {
  SqliteConnection conn = memory_db();
  Result<Statement> s = Statement::prepare(conn.handle(), "SELECT ?1");
  ASSERT_TRUE(s.ok());
  s->bind(5, 1.0);
  Result<bool> row = s->step();
  ASSERT_FALSE(row.ok());
  EXPECT_NE(row.error().message.find("bind"), std::string::npos) << row.error().message;
}

TEST(Statement, PrepareErrorNamesTheSql) {
  SqliteConnection conn = memory_db();
  Result<Statement> s = Statement::prepare(conn.handle(), "SELEKT 1");
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.error().message.find("SELEKT 1"), std::string::npos) << s.error().message;
}

}  // namespace
}  // namespace demcal::db
