#pragma once
// Plain value types that cross db/'s public API: what the runner passes in and reads back.
// JSON arrives and leaves as text (produced and parsed by studies/ and runner/); numbers are
// doubles in SI units; times are seconds since the Unix epoch (UTC). Ids are SQLite rowids.
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace demcal::db {

enum class StudyKind { sweep, calibration };
enum class PointState { queued, running, done, failed, cancelled };

// "sweep"/"calibration" and "queued"/"running"/... exactly as stored in the database.
const char* to_string(StudyKind kind) noexcept;
const char* to_string(PointState state) noexcept;
std::optional<StudyKind> study_kind_from_string(const std::string& text) noexcept;
std::optional<PointState> point_state_from_string(const std::string& text) noexcept;

// Who holds a claim: the host name and process id, stored as "host:pid". The store takes a
// point back at once when its worker is on this host and the pid no longer exists.
struct WorkerId {
  std::string host;
  long pid = 0;

  std::string to_string() const;             // "host:pid"
  static WorkerId current();                 // gethostname() and getpid() of this process
  static std::optional<WorkerId> parse(const std::string& text);  // inverse of to_string
};

struct StudyRow {
  std::int64_t id = 0;            // assigned by submit_study; ignored on input
  std::string name;               // required, non-empty
  std::string scenario;           // the study's scenario registry name
  std::string file_name;          // the path the study was submitted from (as given)
  std::string submitted_text;     // the file exactly as submitted
  std::string canonical_json;     // its canonical form (studies/ produces it)
  StudyKind kind = StudyKind::sweep;
  std::string submitted_by;       // user name
  double submitted_at = 0;        // filled from the store's clock when 0
  std::string host;               // host it was submitted from
};

// One point to insert: its index in the study's expansion, its parameters and identity.
struct NewPoint {
  std::int64_t idx = 0;           // unique within the study (the expansion order)
  std::string parameters_json;    // the resolved parameters as canonical JSON text
  std::string config_hash;        // hash of the canonical config (scenario, parameters, versions)
  std::string scenario;           // empty: the study's scenario (calibration targets may differ)
  std::string snapshots;          // "every=N" / "frames=N" (issue 8); empty: none. Not hashed.
};

struct PointRow {
  std::int64_t id = 0;
  std::int64_t study_id = 0;
  std::int64_t idx = 0;
  std::string scenario;           // resolved: the point's own or else its study's
  std::string parameters_json;
  std::string config_hash;
  PointState state = PointState::queued;
  int attempts = 0;               // times it was claimed (a graceful release gives one back)
  std::string worker;             // "host:pid" while running, else the last holder or empty
  std::optional<double> lease_until;
  std::optional<double> heartbeat_at;
  std::optional<double> started_at;
  std::optional<double> finished_at;
  std::string error;              // why it failed, empty otherwise
  std::optional<std::int64_t> cached_from;  // the point whose results it copied
  std::string series_path;        // absolute path of its HDF5 series file, empty if none
  std::string checkpoint_path;    // absolute path of its last checkpoint, empty if none
  std::string snapshots;          // "every=N" / "frames=N"; empty: none
};

// One scalar result of a point, in SI units (`unit` is the SI unit symbol, e.g. "J", "N").
struct ResultValue {
  std::string name;
  double value = 0;
  std::string unit;
};

// How a result came about; stored once per point.
struct Provenance {
  std::string demcal_version;
  std::string git_commit;
  std::string solver_settings_json;  // the solver options as JSON text
  std::string host;
  double wall_time_s = 0;            // wall-clock time of the run, s
  std::int64_t particle_count = 0;
  std::int64_t rod_count = 0;
  double dt = 0;                     // time step, s
  std::int64_t steps = 0;
  double energy_error = 0;           // relative energy-balance error at the end of the run
  std::string stop_reason;           // why the run ended (end time reached, diverged, ...)
};

struct StateCounts {
  std::int64_t queued = 0, running = 0, done = 0, failed = 0, cancelled = 0;
  std::int64_t total() const noexcept { return queued + running + done + failed + cancelled; }
};

// What submit, cancel, retry and reclaim report.
struct SubmitReceipt {
  std::int64_t study_id = 0;
  std::vector<std::int64_t> point_ids;  // in the order of the points passed
};

struct ResultCell {
  double value = 0;
  std::string unit;
};

// One row of `demcal results STUDY`.
struct PointResults {
  std::int64_t point_id = 0;
  std::int64_t idx = 0;
  PointState state = PointState::queued;
  std::string parameters_json;
  std::map<std::string, ResultCell> results;  // by result name
  std::optional<std::int64_t> cached_from;
  std::string error;
};

// `demcal show POINT`.
struct PointDetail {
  PointRow point;
  std::vector<ResultValue> results;   // sorted by name
  std::optional<Provenance> provenance;
};

// ---- calibrations ---------------------------------------------------------------------
enum class CalibrationState { running, done, failed, stopped };
const char* to_string(CalibrationState state) noexcept;
std::optional<CalibrationState> calibration_state_from_string(const std::string& text) noexcept;

struct CalibrationRow {
  std::int64_t id = 0;                  // assigned by create_calibration
  std::int64_t study_id = 0;
  std::string algorithm;                // NLopt name, e.g. "LN_BOBYQA"
  std::string settings_json;            // the calibrate block's settings as JSON text
  std::int64_t seed = 0;
  CalibrationState state = CalibrationState::running;
  std::string best_parameters_json;     // empty until an evaluation succeeded
  std::optional<double> best_objective;
  std::string stop_reason;
  double created_at = 0;                // filled from the store's clock
  std::optional<double> finished_at;
  // A multi-fidelity calibration's space mapping as JSON text (coarse optimum, Broyden matrix,
  // extracted parameters at the best point); empty for one fidelity or until it ends.
  std::string space_mapping_json;
};

struct EvaluationRow {
  std::int64_t calibration_id = 0;
  std::int64_t iteration = 0;           // 0-based objective call number, unique per calibration
  int start = 0;                        // the start of a multi-start calibration it belongs to
  std::string parameters_json;
  std::optional<double> objective;      // empty: the evaluation failed (penalty applied upstream)
  std::string residuals_json;           // per target, as JSON text
  std::vector<std::int64_t> point_ids;  // the points this evaluation ran (or took from cache)
  double created_at = 0;                // filled from the store's clock when 0
  std::string fidelity = "expensive";   // "expensive" (the study's own configuration) or "cheap"
  // "optimisation", "noise", "coarse", "expensive" or "extraction" (schema.cc, version 5)
  std::string role = "optimisation";
};

}  // namespace demcal::db
