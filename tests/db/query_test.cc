#include "db/query.h"

#include <gtest/gtest.h>

#include "db/store.h"
#include "db_test_support.h"

namespace demcal::db {
namespace {

using testing::file_bytes;
using testing::TempDir;

// A database with one study and one finished point, closed (so its WAL is checkpointed).
class ReadOnlyQuery : public ::testing::Test {
 protected:
  void SetUp() override {
    path_ = dir_.file("demcal.db");
    Store store = testing::open_store(path_);
    ASSERT_TRUE(store.submit_study(testing::sample_study(), testing::sample_points(3)).ok());
    const WorkerId me = WorkerId::current();
    std::optional<PointRow> p = *store.claim_next(me, 60);
    ASSERT_TRUE(store.complete(p->id, me, {{"absorbed_energy", 6.99, "J"}}, testing::sample_provenance(), "").ok());
  }

  // Runs `sql`, expects it refused, and the database file unchanged.
  DbError expect_refused(const std::string& sql) {
    const std::string before = file_bytes(path_);
    Result<QueryResult> result = run_read_only_query(path_, sql);
    EXPECT_FALSE(result.ok()) << sql;
    EXPECT_EQ(file_bytes(path_), before) << sql;
    return result.ok() ? DbError{} : result.error();
  }

  TempDir dir_;
  std::string path_;
};

TEST_F(ReadOnlyQuery, SelectReturnsColumnNamesAndTypedCells) {
  Result<QueryResult> r = run_read_only_query(
      path_, "SELECT p.id, p.state, r.value, r.unit, NULL AS empty_cell FROM points p "
             "JOIN results r ON r.point_id = p.id WHERE r.name = 'absorbed_energy';");
  ASSERT_TRUE(r.ok()) << r.error().message;
  EXPECT_EQ(r->columns, (std::vector<std::string>{"id", "state", "value", "unit", "empty_cell"}));
  ASSERT_EQ(r->rows.size(), 1u);
  EXPECT_EQ(std::get<std::int64_t>(r->rows[0][0]), 1);
  EXPECT_EQ(std::get<std::string>(r->rows[0][1]), "done");
  EXPECT_EQ(std::get<double>(r->rows[0][2]), 6.99);
  EXPECT_EQ(to_text(r->rows[0][2]), "6.99");
  EXPECT_EQ(to_text(r->rows[0][4]), "");
}

TEST_F(ReadOnlyQuery, ViewsJsonFunctionsAndRecursiveCtesAreAllowed) {
  EXPECT_TRUE(run_read_only_query(path_, "SELECT * FROM study_1_results").ok());
  Result<QueryResult> r = run_read_only_query(
      path_, "SELECT json_extract(parameters, '$.max_strain') FROM points ORDER BY idx LIMIT 1");
  ASSERT_TRUE(r.ok()) << r.error().message;
  EXPECT_EQ(to_text(r->rows[0][0]), "0.07");
  Result<QueryResult> cte =
      run_read_only_query(path_, "WITH RECURSIVE n(i) AS (SELECT 1 UNION ALL SELECT i + 1 FROM n WHERE i < 5) "
                                 "SELECT sum(i) FROM n");
  ASSERT_TRUE(cte.ok()) << cte.error().message;
  EXPECT_EQ(std::get<std::int64_t>(cte->rows[0][0]), 15);
}

TEST_F(ReadOnlyQuery, ReadingPragmasOfTheWhitelistAreAllowed) {
  Result<QueryResult> r = run_read_only_query(path_, "PRAGMA table_info(points)");
  ASSERT_TRUE(r.ok()) << r.error().message;
  EXPECT_GT(r->rows.size(), 10u);
  EXPECT_TRUE(run_read_only_query(path_, "PRAGMA user_version").ok());
  Result<QueryResult> tv = run_read_only_query(path_, "SELECT name FROM pragma_table_info('results')");
  ASSERT_TRUE(tv.ok()) << tv.error().message;
  EXPECT_EQ(tv->rows.size(), 4u);
}

TEST_F(ReadOnlyQuery, TableValuedJsonEachIsAllowed) {
  Result<QueryResult> r = run_read_only_query(
      path_, "SELECT p.idx, j.key FROM points p, json_each(p.parameters) j ORDER BY p.idx, j.key");
  ASSERT_TRUE(r.ok()) << r.error().message;
  EXPECT_EQ(r->rows.size(), 6u);
}

TEST_F(ReadOnlyQuery, AttachIsRefused) {
  const DbError e = expect_refused("ATTACH DATABASE '" + dir_.file("evil.db") + "' AS evil");
  EXPECT_EQ(e.kind, DbErrorKind::denied) << e.message;
  EXPECT_NE(e.message.find("ATTACH"), std::string::npos) << e.message;
  EXPECT_FALSE(std::filesystem::exists(dir_.file("evil.db")));
}

TEST_F(ReadOnlyQuery, WritableSchemaPragmaIsRefused) {
  const DbError e = expect_refused("PRAGMA writable_schema = ON");
  EXPECT_EQ(e.kind, DbErrorKind::denied) << e.message;
  EXPECT_NE(e.message.find("writable_schema"), std::string::npos) << e.message;
}

TEST_F(ReadOnlyQuery, PragmasThatSetSomethingAreRefused) {
  EXPECT_EQ(expect_refused("PRAGMA user_version = 99").kind, DbErrorKind::denied);
  EXPECT_EQ(expect_refused("PRAGMA journal_mode = DELETE").kind, DbErrorKind::denied);
  EXPECT_EQ(expect_refused("PRAGMA foreign_keys = OFF").kind, DbErrorKind::denied);
}

TEST_F(ReadOnlyQuery, LoadExtensionIsRefused) {
  const DbError e = expect_refused("SELECT load_extension('/tmp/libevil.so')");
  EXPECT_EQ(e.kind, DbErrorKind::denied) << e.message;
  EXPECT_NE(e.message.find("load_extension"), std::string::npos) << e.message;
}

TEST_F(ReadOnlyQuery, VacuumIntoIsRefused) {
  const std::string copy = dir_.file("copy.db");
  const DbError e = expect_refused("VACUUM INTO '" + copy + "'");
  EXPECT_EQ(e.kind, DbErrorKind::denied) << e.message;
  EXPECT_FALSE(std::filesystem::exists(copy));
}

TEST_F(ReadOnlyQuery, TempTriggersTablesAndViewsAreRefused) {
  EXPECT_EQ(expect_refused("CREATE TEMP TRIGGER t AFTER INSERT ON points BEGIN SELECT 1; END").kind,
            DbErrorKind::denied);
  EXPECT_EQ(expect_refused("CREATE TEMP TABLE t (x)").kind, DbErrorKind::denied);
  EXPECT_EQ(expect_refused("CREATE TEMP VIEW v AS SELECT 1").kind, DbErrorKind::denied);
}

TEST_F(ReadOnlyQuery, WritesOfEveryKindAreRefused) {
  for (const char* sql : {"INSERT INTO results VALUES (1, 'x', 1.0, 'm')", "UPDATE points SET state = 'queued'",
                          "DELETE FROM points", "DROP TABLE results", "DROP VIEW study_1_results",
                          "CREATE TABLE t (x)", "ALTER TABLE points ADD COLUMN y", "REPLACE INTO results VALUES (1, 'x', 1, 'm')",
                          "BEGIN IMMEDIATE", "VACUUM", "REINDEX", "ANALYZE"}) {
    const DbError e = expect_refused(sql);
    EXPECT_EQ(e.kind, DbErrorKind::denied) << sql << ": " << e.message;
  }
}

TEST_F(ReadOnlyQuery, UpdatingTheSchemaTableIsRefused) {
  // SQLite refuses these itself (the authorizer lets sqlite_schema UPDATE checks through
  // for table-valued functions): still refused, file unchanged.
  for (const char* sql : {"UPDATE sqlite_master SET sql = '' WHERE name = 'points'",
                          "UPDATE sqlite_schema SET name = 'x'"}) {
    const DbError e = expect_refused(sql);
    EXPECT_NE(e.message.find("may not be modified"), std::string::npos) << sql << ": " << e.message;
  }
}

TEST_F(ReadOnlyQuery, SecondStatementAfterASelectIsRefusedNotRun) {
  const DbError e = expect_refused("SELECT 1; DELETE FROM points");
  EXPECT_EQ(e.kind, DbErrorKind::invalid_argument);
  EXPECT_NE(e.message.find("one statement"), std::string::npos) << e.message;
  Store store = testing::open_store(path_);
  EXPECT_EQ(store.counts()->total(), 3);
}

TEST_F(ReadOnlyQuery, RowLimitAndTimeoutStopARunawayQuery) {
  QueryOptions options;
  options.max_rows = 10;
  Result<QueryResult> many = run_read_only_query(
      path_, "WITH RECURSIVE n(i) AS (SELECT 1 UNION ALL SELECT i + 1 FROM n) SELECT i FROM n", options);
  ASSERT_FALSE(many.ok());
  EXPECT_NE(many.error().message.find("more than 10 rows"), std::string::npos) << many.error().message;
  options.max_rows = 1000;
  options.timeout_s = 0.2;
  Result<QueryResult> slow = run_read_only_query(
      path_, "WITH RECURSIVE n(i) AS (SELECT 1 UNION ALL SELECT i + 1 FROM n) SELECT count(*) FROM n", options);
  ASSERT_FALSE(slow.ok());
  EXPECT_NE(slow.error().message.find("longer than"), std::string::npos) << slow.error().message;
}

TEST_F(ReadOnlyQuery, MissingDatabaseIsAnErrorAndIsNotCreated) {
  const std::string missing = dir_.file("missing.db");
  EXPECT_FALSE(run_read_only_query(missing, "SELECT 1").ok());
  EXPECT_FALSE(std::filesystem::exists(missing));
}

TEST_F(ReadOnlyQuery, OtherRoutesToAWriteAreRefused) {
  // Checkpoints and optimize write the main file; query_only = 0 and temp_store would lift a
  // guard; savepoints and a CTE in front of a write, a virtual table in temp, a schema-qualified
  // writable_schema and the CLI-only file functions.
  for (const char* sql : {"PRAGMA wal_checkpoint(TRUNCATE)", "PRAGMA optimize", "PRAGMA query_only = 0",
                          "PRAGMA temp_store = MEMORY", "PRAGMA main.writable_schema = 1", "PRAGMA incremental_vacuum",
                          "SAVEPOINT s", "WITH x AS (SELECT 1) INSERT INTO results SELECT 1, 'x', 1.0, 'm' FROM x",
                          "CREATE VIRTUAL TABLE temp.v USING fts5(x)", "SELECT writefile('" "x.bin" "', 'y')",
                          "SELECT readfile('/etc/passwd')", "DETACH DATABASE temp", "PRAGMA temp.journal_mode = OFF",
                          "INSERT INTO temp.sqlite_master VALUES ('table', 't', 't', 0, 'CREATE TABLE t(x)')"}) {
    const DbError e = expect_refused(sql);
    EXPECT_TRUE(e.kind == DbErrorKind::denied || e.kind == DbErrorKind::sqlite) << sql << ": " << e.message;
    EXPECT_FALSE(e.message.empty()) << sql;
  }
  EXPECT_FALSE(std::filesystem::exists("x.bin"));
}

TEST_F(ReadOnlyQuery, DatabaseStaysIntactAfterAllAttempts) {
  for (const char* sql : {"ATTACH ':memory:' AS m", "PRAGMA writable_schema = 1", "SELECT load_extension('x')",
                          "CREATE TEMP TRIGGER x AFTER DELETE ON points BEGIN SELECT 1; END"}) {
    expect_refused(sql);
  }
  Store store = testing::open_store(path_);
  EXPECT_EQ(*store.integrity_check(), "ok");
}

}  // namespace
}  // namespace demcal::db
