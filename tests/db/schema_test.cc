#include "db/schema.h"

#include <gtest/gtest.h>
#include <sqlite3.h>

#include "db/sqlite_connection.h"
#include "db/store.h"
#include "db_test_support.h"

namespace demcal::db {
namespace {

using testing::file_bytes;
using testing::TempDir;

int pragma_int(const std::string& path, const char* pragma) {
  sqlite3* db = nullptr;
  sqlite3_open_v2(path.c_str(), &db, SQLITE_OPEN_READONLY, nullptr);
  sqlite3_stmt* stmt = nullptr;
  sqlite3_prepare_v2(db, pragma, -1, &stmt, nullptr);
  const int value = sqlite3_step(stmt) == SQLITE_ROW ? sqlite3_column_int(stmt, 0) : -1;
  sqlite3_finalize(stmt);
  sqlite3_close(db);
  return value;
}

void make_raw_database(const std::string& path, const std::string& sql) {
  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open(path.c_str(), &db), SQLITE_OK);
  ASSERT_EQ(sqlite3_exec(db, sql.c_str(), nullptr, nullptr, nullptr), SQLITE_OK) << sqlite3_errmsg(db);
  sqlite3_close(db);
}

TEST(Schema, EmptyFileMigratesToTheLatestVersionInWalMode) {
  TempDir dir;
  const std::string path = dir.file("demcal.db");
  {
    Store store = testing::open_store(path);
    EXPECT_EQ(store.schema_version(), latest_schema_version());
    Result<std::string> check = store.integrity_check();
    ASSERT_TRUE(check.ok());
    EXPECT_EQ(*check, "ok");
  }
  EXPECT_EQ(pragma_int(path, "PRAGMA user_version"), latest_schema_version());
  EXPECT_EQ(pragma_int(path, "PRAGMA application_id"), kApplicationId);
  EXPECT_EQ(pragma_int(path, "SELECT count(*) FROM sqlite_schema WHERE name IN ('studies', 'points', 'results', "
                             "'provenance', 'calibrations', 'calibration_evaluations')"),
            6);
}

TEST(Schema, MigrationVersionsAreConsecutiveFromOne) {
  int expected = 1;
  for (const Migration& m : migrations()) EXPECT_EQ(m.version, expected++) << m.description;
}

TEST(Schema, VersionOneDatabaseIsMigratedKeepingItsRows) {
  TempDir dir;
  const std::string path = dir.file("v1.db");
  {
    DbError error;
    std::optional<SqliteConnection> conn = SqliteConnection::open(path, {}, &error);
    ASSERT_TRUE(conn) << error.message;
    Status migrated = migrate(*conn, 1);
    ASSERT_TRUE(migrated.ok()) << migrated.error().message;
    ASSERT_TRUE(conn->exec(
        "INSERT INTO studies (name, scenario, file_name, submitted_text, canonical_json, kind, submitted_by, "
        "submitted_at, host) VALUES ('old', 'charpy', 'old.json', '{}', '{}', 'sweep', 'u', 1, 'h')",
        &error))
        << error.message;
  }
  EXPECT_EQ(pragma_int(path, "PRAGMA user_version"), 1);
  Store store = testing::open_store(path);
  Result<std::vector<StudyRow>> studies = store.list_studies();
  ASSERT_TRUE(studies.ok());
  ASSERT_EQ(studies->size(), 1u);
  EXPECT_EQ((*studies)[0].name, "old");
  // Version 2's tables exist now.
  CalibrationRow c;
  c.study_id = (*studies)[0].id;
  c.algorithm = "LN_BOBYQA";
  c.settings_json = "{}";
  EXPECT_TRUE(store.create_calibration(c).ok());
  EXPECT_EQ(pragma_int(path, "PRAGMA user_version"), latest_schema_version());
}

TEST(Schema, VersionThreeEvaluationsAreMigratedToStartZero) {
  TempDir dir;
  const std::string path = dir.file("v3.db");
  {
    DbError error;
    std::optional<SqliteConnection> conn = SqliteConnection::open(path, {}, &error);
    ASSERT_TRUE(conn) << error.message;
    Status migrated = migrate(*conn, 3);
    ASSERT_TRUE(migrated.ok()) << migrated.error().message;
    ASSERT_TRUE(conn->exec(
        "INSERT INTO studies (name, scenario, file_name, submitted_text, canonical_json, kind, submitted_by, "
        "submitted_at, host) VALUES ('old', 'charpy', 'old.json', '{}', '{}', 'calibration', 'u', 1, 'h');"
        "INSERT INTO calibrations (study_id, algorithm, settings, seed, state, created_at) "
        "VALUES (1, 'LN_BOBYQA', '{}', 1, 'done', 1);"
        "INSERT INTO calibration_evaluations (calibration_id, iteration, parameters, objective, residuals, "
        "point_ids, created_at) VALUES (1, 0, '{\"max_strain\":0.08}', 2.5, '[]', '[]', 1)",
        &error))
        << error.message;
  }
  EXPECT_EQ(pragma_int(path, "PRAGMA user_version"), 3);
  Store store = testing::open_store(path);
  EXPECT_EQ(pragma_int(path, "PRAGMA user_version"), latest_schema_version());
  auto history = store.calibration_history(1);
  ASSERT_TRUE(history.ok()) << history.error().message;
  ASSERT_EQ(history->size(), 1u);
  EXPECT_EQ((*history)[0].start, 0) << "an older evaluation belongs to the one start it had";
  EXPECT_EQ((*history)[0].objective, 2.5);
  // New rows keep their start.
  EvaluationRow e;
  e.calibration_id = 1;
  e.iteration = 1;
  e.start = 3;
  e.parameters_json = "{}";
  e.residuals_json = "[]";
  ASSERT_TRUE(store.add_evaluation(e).ok());
  history = store.calibration_history(1);
  ASSERT_TRUE(history.ok());
  ASSERT_EQ(history->size(), 2u);
  EXPECT_EQ((*history)[1].start, 3);
}

TEST(Schema, VersionFourEvaluationsAreMigratedToExpensiveOptimisationSteps) {
  TempDir dir;
  const std::string path = dir.file("v4.db");
  {
    DbError error;
    std::optional<SqliteConnection> conn = SqliteConnection::open(path, {}, &error);
    ASSERT_TRUE(conn) << error.message;
    Status migrated = migrate(*conn, 4);
    ASSERT_TRUE(migrated.ok()) << migrated.error().message;
    ASSERT_TRUE(conn->exec(
        "INSERT INTO studies (name, scenario, file_name, submitted_text, canonical_json, kind, submitted_by, "
        "submitted_at, host) VALUES ('old', 'charpy', 'old.json', '{}', '{}', 'calibration', 'u', 1, 'h');"
        "INSERT INTO calibrations (study_id, algorithm, settings, seed, state, created_at) "
        "VALUES (1, 'LN_BOBYQA', '{}', 1, 'done', 1);"
        "INSERT INTO calibration_evaluations (calibration_id, iteration, parameters, objective, residuals, "
        "point_ids, created_at, start) VALUES (1, 0, '{\"max_strain\":0.08}', 2.5, '[]', '[]', 1, 0)",
        &error))
        << error.message;
  }
  Store store = testing::open_store(path);
  EXPECT_EQ(pragma_int(path, "PRAGMA user_version"), latest_schema_version());
  auto history = store.calibration_history(1);
  ASSERT_TRUE(history.ok()) << history.error().message;
  ASSERT_EQ(history->size(), 1u);
  EXPECT_EQ((*history)[0].fidelity, "expensive") << "a single-fidelity evaluation ran the study's own configuration";
  EXPECT_EQ((*history)[0].role, "optimisation");
  auto calibration = store.calibration(1);
  ASSERT_TRUE(calibration.ok());
  EXPECT_EQ(calibration->space_mapping_json, "");
  // New rows keep their fidelity and role; a role the schema does not know is refused.
  EvaluationRow e;
  e.calibration_id = 1;
  e.iteration = 1;
  e.parameters_json = "{}";
  e.residuals_json = "[]";
  e.fidelity = "cheap";
  e.role = "extraction";
  ASSERT_TRUE(store.add_evaluation(e).ok());
  e.iteration = 2;
  e.role = "guess";
  EXPECT_FALSE(store.add_evaluation(e).ok());
  ASSERT_TRUE(store.set_calibration_space_mapping(1, "{\"broyden\":[[1]]}").ok());
  EXPECT_EQ(store.calibration(1)->space_mapping_json, "{\"broyden\":[[1]]}");
  history = store.calibration_history(1);
  ASSERT_TRUE(history.ok());
  ASSERT_EQ(history->size(), 2u);
  EXPECT_EQ((*history)[1].fidelity, "cheap");
  EXPECT_EQ((*history)[1].role, "extraction");
}

TEST(Schema, NewerSchemaVersionIsRefusedAndTheFileIsNotModified) {
  TempDir dir;
  const std::string path = dir.file("future.db");
  {
    Store store = testing::open_store(path);
    ASSERT_TRUE(store.submit_study(testing::sample_study(), testing::sample_points(3)).ok());
  }
  make_raw_database(path, "PRAGMA user_version = " + std::to_string(latest_schema_version() + 1));
  // The rollback-journal form too: opening must not even switch the journal mode.
  make_raw_database(path, "PRAGMA journal_mode = DELETE");
  const std::string before = file_bytes(path);
  Result<Store> store = Store::open(path);
  ASSERT_FALSE(store.ok());
  EXPECT_EQ(store.error().kind, DbErrorKind::newer_schema);
  EXPECT_NE(store.error().message.find("newer than this demcal"), std::string::npos) << store.error().message;
  EXPECT_NE(store.error().message.find(path), std::string::npos) << store.error().message;
  EXPECT_EQ(file_bytes(path), before);
  EXPECT_FALSE(std::filesystem::exists(path + "-wal"));
}

TEST(Schema, DatabaseOfAnotherApplicationIsRefusedUntouched) {
  TempDir dir;
  const std::string path = dir.file("other.db");
  make_raw_database(path, "CREATE TABLE invoices (id INTEGER PRIMARY KEY, amount REAL)");
  const std::string before = file_bytes(path);
  Result<Store> store = Store::open(path);
  ASSERT_FALSE(store.ok());
  EXPECT_EQ(store.error().kind, DbErrorKind::invalid_argument);
  EXPECT_NE(store.error().message.find("not a demcal database"), std::string::npos) << store.error().message;
  EXPECT_EQ(file_bytes(path), before);
}

TEST(Schema, FileThatIsNotADatabaseIsAnErrorNotACrash) {
  TempDir dir;
  const std::string path = dir.file("garbage.db");
  { std::ofstream(path) << std::string(4096, 'x'); }
  const std::string before = file_bytes(path);
  Result<Store> store = Store::open(path);
  ASSERT_FALSE(store.ok());
  EXPECT_EQ(store.error().code, SQLITE_NOTADB) << store.error().message;
  EXPECT_EQ(file_bytes(path), before);
}

}  // namespace
}  // namespace demcal::db
