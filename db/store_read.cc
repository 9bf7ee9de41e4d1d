// Store: reading studies, points, counts and results (the queries behind status, results
// and show).
#include <sqlite3.h>

#include "db/store.h"
#include "db/store_impl.h"

namespace demcal::db {
namespace {

constexpr const char* kStudyColumns =
    "id, name, scenario, file_name, submitted_text, canonical_json, kind, submitted_by, submitted_at, host";

StudyRow read_study(const Statement& s) {
  StudyRow row;
  row.id = s.column_int(0);
  row.name = s.column_text(1);
  row.scenario = s.column_text(2);
  row.file_name = s.column_text(3);
  row.submitted_text = s.column_text(4);
  row.canonical_json = s.column_text(5);
  row.kind = study_kind_from_string(s.column_text(6)).value_or(StudyKind::sweep);
  row.submitted_by = s.column_text(7);
  row.submitted_at = s.column_double(8);
  row.host = s.column_text(9);
  return row;
}

}  // namespace

Result<StudyRow> Store::study(std::int64_t study_id) {
  return impl_->retrying([&]() -> Result<StudyRow> {
    return impl_->row_by_id(std::string("SELECT ") + kStudyColumns + " FROM studies WHERE id = ?1", study_id, "study",
                            read_study);
  });
}

Result<std::vector<StudyRow>> Store::list_studies() {
  return impl_->retrying([&]() -> Result<std::vector<StudyRow>> {
    Result<BoundStatement> s = impl_->bound(std::string("SELECT ") + kStudyColumns + " FROM studies ORDER BY id");
    if (!s) return s.error();
    std::vector<StudyRow> rows;
    for (;;) {
      Result<bool> row = (*s)->step();
      if (!row) return row.error();
      if (!*row) return rows;
      rows.push_back(read_study(**s));
    }
  });
}

Result<PointRow> Store::point(std::int64_t point_id) {
  return impl_->retrying([&]() -> Result<PointRow> {
    return impl_->row_by_id(std::string("SELECT ") + kPointColumns + " FROM points WHERE id = ?1", point_id, "point",
                            [&](const Statement& s) { return impl_->read_point(s); });
  });
}

Result<std::vector<PointRow>> Store::points_of(std::int64_t study_id) {
  return impl_->reading([&]() -> Result<std::vector<PointRow>> {
    if (Status exists = impl_->require_study(study_id); !exists) return exists.error();
    Result<BoundStatement> s = impl_->bound(
        std::string("SELECT ") + kPointColumns + " FROM points WHERE study_id = ?1 ORDER BY idx", study_id);
    if (!s) return s.error();
    std::vector<PointRow> rows;
    for (;;) {
      Result<bool> row = (*s)->step();
      if (!row) return row.error();
      if (!*row) break;
      rows.push_back(impl_->read_point(**s));
    }
    return rows;
  });
}

Result<StateCounts> Store::counts(std::optional<std::int64_t> study_id) {
  return impl_->retrying([&]() -> Result<StateCounts> {
    Result<BoundStatement> s =
        impl_->bound("SELECT state, count(*) FROM points WHERE ?1 IS NULL OR study_id = ?1 GROUP BY state", study_id);
    if (!s) return s.error();
    StateCounts counts;
    for (;;) {
      Result<bool> row = (*s)->step();
      if (!row) return row.error();
      if (!*row) return counts;
      const std::int64_t n = (*s)->column_int(1);
      switch (point_state_from_string((*s)->column_text(0)).value_or(PointState::queued)) {
        case PointState::queued: counts.queued += n; break;
        case PointState::running: counts.running += n; break;
        case PointState::done: counts.done += n; break;
        case PointState::failed: counts.failed += n; break;
        case PointState::cancelled: counts.cancelled += n; break;
      }
    }
  });
}

Result<std::vector<PointResults>> Store::study_results(std::int64_t study_id) {
  // One read transaction: the rows form one snapshot even while runners commit.
  return impl_->reading([&]() -> Result<std::vector<PointResults>> {
    if (Status exists = impl_->require_study(study_id); !exists) return exists.error();
    Result<BoundStatement> s = impl_->bound(
        "SELECT p.id, p.idx, p.state, p.parameters, p.cached_from, p.error, r.name, r.value, r.unit "
        "FROM points p LEFT JOIN results r ON r.point_id = p.id WHERE p.study_id = ?1 ORDER BY p.idx, r.name",
        study_id);
    if (!s) return s.error();
    std::vector<PointResults> rows;
    for (;;) {
      Result<bool> row = (*s)->step();
      if (!row) return row.error();
      if (!*row) break;
      const std::int64_t id = (*s)->column_int(0);
      if (rows.empty() || rows.back().point_id != id) {
        PointResults p;
        p.point_id = id;
        p.idx = (*s)->column_int(1);
        p.state = point_state_from_string((*s)->column_text(2)).value_or(PointState::queued);
        p.parameters_json = (*s)->column_text(3);
        p.cached_from = (*s)->column_optional_int(4);
        p.error = (*s)->column_text(5);
        rows.push_back(std::move(p));
      }
      if (!(*s)->is_null(6)) {
        rows.back().results[(*s)->column_text(6)] = ResultCell{(*s)->column_double(7), (*s)->column_text(8)};
      }
    }
    return rows;
  });
}

Result<std::vector<std::string>> Store::result_names(std::int64_t study_id) {
  return impl_->retrying([&]() -> Result<std::vector<std::string>> {
    Result<BoundStatement> s =
        impl_->bound("SELECT name FROM study_columns WHERE study_id = ?1 AND kind = 'result' ORDER BY name", study_id);
    if (!s) return s.error();
    std::vector<std::string> names;
    for (;;) {
      Result<bool> row = (*s)->step();
      if (!row) return row.error();
      if (!*row) return names;
      names.push_back((*s)->column_text(0));
    }
  });
}

Result<PointDetail> Store::show_point(std::int64_t point_id) {
  return impl_->reading([&]() -> Result<PointDetail> {
    PointDetail detail;
    {
      Result<PointRow> point =
          impl_->row_by_id(std::string("SELECT ") + kPointColumns + " FROM points WHERE id = ?1", point_id, "point",
                           [&](const Statement& s) { return impl_->read_point(s); });
      if (!point) return point.error();
      detail.point = std::move(point).value();
    }
    {
      Result<BoundStatement> s =
          impl_->bound("SELECT name, value, unit FROM results WHERE point_id = ?1 ORDER BY name", point_id);
      if (!s) return s.error();
      for (;;) {
        Result<bool> row = (*s)->step();
        if (!row) return row.error();
        if (!*row) break;
        detail.results.push_back(ResultValue{(*s)->column_text(0), (*s)->column_double(1), (*s)->column_text(2)});
      }
    }
    {
      Result<BoundStatement> s = impl_->bound(
          "SELECT demcal_version, git_commit, solver_settings, host, wall_time_s, particle_count, rod_count, dt, "
          "steps, energy_error, stop_reason FROM provenance WHERE point_id = ?1",
          point_id);
      if (!s) return s.error();
      Result<bool> row = (*s)->step();
      if (!row) return row.error();
      if (*row) {
        Provenance p;
        p.demcal_version = (*s)->column_text(0);
        p.git_commit = (*s)->column_text(1);
        p.solver_settings_json = (*s)->column_text(2);
        p.host = (*s)->column_text(3);
        p.wall_time_s = (*s)->column_double(4);
        p.particle_count = (*s)->column_int(5);
        p.rod_count = (*s)->column_int(6);
        p.dt = (*s)->column_double(7);
        p.steps = (*s)->column_int(8);
        p.energy_error = (*s)->column_double(9);
        p.stop_reason = (*s)->column_text(10);
        detail.provenance = std::move(p);
      }
    }
    return detail;
  });
}

Result<std::string> Store::integrity_check() {
  return impl_->retrying([&]() -> Result<std::string> {
    Result<BoundStatement> s = impl_->bound("PRAGMA integrity_check");
    if (!s) return s.error();
    std::string report;
    for (;;) {
      Result<bool> row = (*s)->step();
      if (!row) return row.error();
      if (!*row) return report;
      if (!report.empty()) report += "\n";
      report += (*s)->column_text(0);
    }
  });
}

}  // namespace demcal::db
