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

// A table of one column of each kind bind_all passes, beside memory_db's t.
SqliteConnection typed_db() {
  SqliteConnection conn = memory_db();
  DbError error;
  EXPECT_TRUE(conn.exec("CREATE TABLE u (i INTEGER, x REAL, s TEXT, o TEXT)", &error)) << error.message;
  return conn;
}

TEST(BindAll, BindsEachValueToItsParameterInOrderAndTextOrNullEmptyAsNull) {
  SqliteConnection conn = typed_db();
  Result<Statement> insert = Statement::prepare(conn.handle(), "INSERT INTO u VALUES (?1, ?2, ?3, ?4)");
  ASSERT_TRUE(insert.ok());
  const std::string empty;
  const std::string text = "abc";
  bind_all(*insert, std::int64_t{7}, 2.5, text, TextOrNull{empty});
  ASSERT_TRUE(insert->run().ok());
  insert->reset();
  bind_all(*insert, 8, std::optional<double>(), "lit", TextOrNull{text});
  ASSERT_TRUE(insert->run().ok());

  Result<Statement> rows = Statement::prepare(conn.handle(), "SELECT i, x, s, o FROM u ORDER BY i");
  ASSERT_TRUE(rows->step().value());
  EXPECT_EQ(rows->column_int(0), 7);
  EXPECT_EQ(rows->column_double(1), 2.5);
  EXPECT_EQ(rows->column_text(2), "abc");
  EXPECT_TRUE(rows->is_null(3));  // optional text columns are NULL, not ''
  ASSERT_TRUE(rows->step().value());
  EXPECT_EQ(rows->column_int(0), 8);
  EXPECT_TRUE(rows->is_null(1));  // an empty optional binds NULL
  EXPECT_EQ(rows->column_text(2), "lit");
  EXPECT_EQ(rows->column_text(3), "abc");
}

TEST(BoundStatement, ResetsItsStatementWhenTheLastOwnerLeavesTheScope) {
  SqliteConnection conn = memory_db();
  DbError error;
  ASSERT_TRUE(conn.exec("INSERT INTO t VALUES (1), (2)", &error)) << error.message;
  Result<Statement> select = Statement::prepare(conn.handle(), "SELECT x FROM t WHERE x >= ?1 ORDER BY x");
  ASSERT_TRUE(select.ok());
  {
    BoundStatement first(*select);
    bind_all(*first, 1);
    ASSERT_TRUE(first->step().value());
    BoundStatement moved(std::move(first));  // the moved-from handle resets nothing
    EXPECT_NE(sqlite3_stmt_busy(select->handle()), 0);
    EXPECT_EQ(moved->column_int(0), 1);
  }
  EXPECT_EQ(sqlite3_stmt_busy(select->handle()), 0);  // reset: it holds no read lock
  // The bindings went with the reset: NULL compares to nothing.
  EXPECT_FALSE(select->step().value());
}

TEST(Statement, PrepareErrorNamesTheSql) {
  SqliteConnection conn = memory_db();
  Result<Statement> s = Statement::prepare(conn.handle(), "SELEKT 1");
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.error().message.find("SELEKT 1"), std::string::npos) << s.error().message;
}

}  // namespace
}  // namespace demcal::db
