#include "db/schema.h"

#include <sqlite3.h>

#include "db/sqlite_connection.h"
#include "db/sqlite_statement.h"
#include "db/sqlite_transaction.h"

namespace demcal::db {
namespace {

// Version 1: studies, their points (the queue), scalar results, provenance.
// Times are REAL seconds since the Unix epoch, so lease arithmetic is plain subtraction;
// users read them with datetime(x, 'unixepoch').
constexpr const char* kV1 = R"sql(
CREATE TABLE studies (
  id             INTEGER PRIMARY KEY,
  name           TEXT NOT NULL CHECK (name <> ''),
  scenario       TEXT NOT NULL,
  file_name      TEXT NOT NULL,
  submitted_text TEXT NOT NULL,
  canonical_json TEXT NOT NULL,
  kind           TEXT NOT NULL CHECK (kind IN ('sweep', 'calibration')),
  submitted_by   TEXT NOT NULL,
  submitted_at   REAL NOT NULL,
  host           TEXT NOT NULL
);
CREATE TABLE points (
  id              INTEGER PRIMARY KEY,
  study_id        INTEGER NOT NULL REFERENCES studies(id) ON DELETE CASCADE,
  idx             INTEGER NOT NULL,
  scenario        TEXT NOT NULL,
  parameters      TEXT NOT NULL CHECK (json_valid(parameters) AND json_type(parameters) = 'object'),
  config_hash     TEXT NOT NULL,
  state           TEXT NOT NULL DEFAULT 'queued'
                  CHECK (state IN ('queued', 'running', 'done', 'failed', 'cancelled')),
  attempts        INTEGER NOT NULL DEFAULT 0,
  worker          TEXT,
  lease_until     REAL,
  heartbeat_at    REAL,
  started_at      REAL,
  finished_at     REAL,
  error           TEXT,
  cached_from     INTEGER REFERENCES points(id),
  series_path     TEXT,
  checkpoint_path TEXT,
  UNIQUE (study_id, idx)
);
-- The claim reads "the queued point of lowest (study_id, idx)": this index answers it
-- without a scan, and also serves counts by state. (study_id, idx) is indexed by UNIQUE.
CREATE INDEX points_state ON points(state, study_id, idx);
CREATE INDEX points_config_hash ON points(config_hash, state);
CREATE TABLE results (
  point_id INTEGER NOT NULL REFERENCES points(id) ON DELETE CASCADE,
  name     TEXT NOT NULL CHECK (name <> ''),
  value    REAL,
  unit     TEXT NOT NULL,
  PRIMARY KEY (point_id, name)
) WITHOUT ROWID;
CREATE TABLE provenance (
  point_id        INTEGER PRIMARY KEY REFERENCES points(id) ON DELETE CASCADE,
  demcal_version  TEXT NOT NULL,
  git_commit      TEXT NOT NULL,
  solver_settings TEXT NOT NULL,
  host            TEXT NOT NULL,
  wall_time_s     REAL,
  particle_count  INTEGER,
  rod_count       INTEGER,
  dt              REAL,
  steps           INTEGER,
  energy_error    REAL,
  stop_reason     TEXT
);
-- The columns of each study's wide view study_<id>_results: parameter names (from the
-- points' JSON) and result names with their unit, recorded as they first appear.
CREATE TABLE study_columns (
  study_id INTEGER NOT NULL REFERENCES studies(id) ON DELETE CASCADE,
  kind     TEXT NOT NULL CHECK (kind IN ('parameter', 'result')),
  name     TEXT NOT NULL,
  unit     TEXT NOT NULL DEFAULT '',
  PRIMARY KEY (study_id, kind, name)
) WITHOUT ROWID;
)sql";

// Version 2: calibrations and one row per objective evaluation.
constexpr const char* kV2 = R"sql(
CREATE TABLE calibrations (
  id              INTEGER PRIMARY KEY,
  study_id        INTEGER NOT NULL REFERENCES studies(id) ON DELETE CASCADE,
  algorithm       TEXT NOT NULL,
  settings        TEXT NOT NULL,
  seed            INTEGER NOT NULL,
  state           TEXT NOT NULL CHECK (state IN ('running', 'done', 'failed', 'stopped')),
  best_parameters TEXT,
  best_objective  REAL,
  stop_reason     TEXT,
  created_at      REAL NOT NULL,
  finished_at     REAL
);
CREATE INDEX calibrations_study ON calibrations(study_id);
CREATE TABLE calibration_evaluations (
  calibration_id INTEGER NOT NULL REFERENCES calibrations(id) ON DELETE CASCADE,
  iteration      INTEGER NOT NULL CHECK (iteration >= 0),
  parameters     TEXT NOT NULL,
  objective      REAL,
  residuals      TEXT NOT NULL,
  point_ids      TEXT NOT NULL CHECK (json_valid(point_ids)),
  created_at     REAL NOT NULL,
  PRIMARY KEY (calibration_id, iteration)
) WITHOUT ROWID;
)sql";

// Version 3: a point's snapshot schedule (issue 8): "every=N" or "frames=N", NULL = none. An
// output option, not part of config_hash.
constexpr const char* kV3 = R"sql(
ALTER TABLE points ADD COLUMN snapshots TEXT;
)sql";

// Version 4: the start of a multi-start calibration each evaluation belongs to (issue 7);
// the evaluations of older databases, single-start ones, belong to start 0.
constexpr const char* kV4 = R"sql(
ALTER TABLE calibration_evaluations ADD COLUMN start INTEGER NOT NULL DEFAULT 0 CHECK (start >= 0);
)sql";

// Version 5: multi-fidelity calibration (issue 20). Each evaluation's fidelity (`expensive`:
// the study's own configuration, `cheap`: calibrate.cheap_fidelity laid over it) and its
// role in the driver (`optimisation`: a single-fidelity NLopt step, `noise`: a noise
// replicate, `coarse`: the coarse search on the cheap model, `expensive`: a space-mapping
// step on the study's model, `extraction`: a parameter-extraction run on the cheap model);
// older rows are single-fidelity optimisation steps. The calibration's space mapping (its
// coarse optimum, Broyden matrix and the extracted parameters at the best point), as JSON.
constexpr const char* kV5 = R"sql(
ALTER TABLE calibration_evaluations ADD COLUMN fidelity TEXT NOT NULL DEFAULT 'expensive'
  CHECK (fidelity IN ('expensive', 'cheap'));
ALTER TABLE calibration_evaluations ADD COLUMN role TEXT NOT NULL DEFAULT 'optimisation'
  CHECK (role IN ('optimisation', 'noise', 'coarse', 'expensive', 'extraction'));
ALTER TABLE calibrations ADD COLUMN space_mapping TEXT;
)sql";

Result<int> read_int_pragma(SqliteConnection& connection, const char* sql) {
  Result<Statement> stmt = Statement::prepare(connection.handle(), sql);
  if (!stmt) return stmt.error();
  Result<bool> row = stmt->step();
  if (!row) {
    DbError e = row.error();
    e.message = "cannot read the schema version of '" + connection.path() + "': " + e.message;
    return e;
  }
  return *row ? static_cast<int>(stmt->column_int(0)) : 0;
}

// Refuses what this binary must not touch; nothing is written here.
Status check_openable(SqliteConnection& connection, int version) {
  const int latest = latest_schema_version();
  if (version > latest) {
    return make_db_error(DbErrorKind::newer_schema,
                         "database '" + connection.path() + "' has schema version " + std::to_string(version) +
                             ", newer than this demcal supports (" + std::to_string(latest) +
                             "): use a newer demcal; the file was not modified");
  }
  Result<int> app = read_int_pragma(connection, "PRAGMA application_id");
  if (!app) return app.error();
  if (*app != 0 && *app != kApplicationId) {
    return make_db_error(DbErrorKind::invalid_argument,
                         "database '" + connection.path() + "' belongs to another application (application_id " +
                             std::to_string(*app) + "); the file was not modified");
  }
  if (version == 0) {
    Result<int> tables = read_int_pragma(connection, "SELECT count(*) FROM sqlite_schema WHERE type = 'table'");
    if (!tables) return tables.error();
    if (*tables > 0) {
      return make_db_error(DbErrorKind::invalid_argument,
                           "database '" + connection.path() +
                               "' has tables but no demcal schema version (user_version 0): not a demcal "
                               "database; the file was not modified");
    }
  }
  return {};
}

}  // namespace

const std::vector<Migration>& migrations() {
  static const std::vector<Migration> list = {
      {1, "studies, points, results, provenance, study_columns", kV1},
      {2, "calibrations, calibration_evaluations", kV2},
      {3, "points.snapshots", kV3},
      {4, "calibration_evaluations.start", kV4},
      {5, "calibration_evaluations.fidelity and role, calibrations.space_mapping", kV5},
  };
  return list;
}

int latest_schema_version() { return migrations().back().version; }

Result<int> read_schema_version(SqliteConnection& connection) {
  return read_int_pragma(connection, "PRAGMA user_version");
}

Status check_compatible(SqliteConnection& connection) {
  Result<int> version = read_schema_version(connection);
  if (!version) return version.error();
  return check_openable(connection, *version);
}

Status migrate(SqliteConnection& connection, int target) {
  if (target < 0) target = latest_schema_version();
  // A read-only look first: a newer or foreign database must not even see BEGIN IMMEDIATE
  // (which would create a WAL file's content or a hot journal).
  Result<int> before = read_schema_version(connection);
  if (!before) return before.error();
  if (Status ok = check_openable(connection, *before); !ok) return ok;
  if (*before >= target) return {};

  Result<Transaction> tx = Transaction::begin(connection, Transaction::Mode::immediate);
  if (!tx) return tx.error();
  // Another process may have migrated between the look and the lock.
  Result<int> version = read_schema_version(connection);
  if (!version) return version.error();
  if (Status ok = check_openable(connection, *version); !ok) return ok;
  if (*version == 0) {
    DbError error;
    if (!connection.exec("PRAGMA application_id = " + std::to_string(kApplicationId), &error)) return error;
  }
  for (const Migration& m : migrations()) {
    if (m.version <= *version || m.version > target) continue;
    DbError error;
    if (!connection.exec(m.sql, &error)) {
      error.message = "migration to schema version " + std::to_string(m.version) + " (" + m.description +
                      ") failed: " + error.message;
      return error;
    }
    if (!connection.exec("PRAGMA user_version = " + std::to_string(m.version), &error)) return error;
  }
  return tx->commit();
}

}  // namespace demcal::db
