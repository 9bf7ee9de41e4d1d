// Store: calibrations and their evaluation history.
#include <sqlite3.h>

#include "db/store.h"
#include "db/store_impl.h"

namespace demcal::db {
namespace {

constexpr const char* kCalibrationColumns =
    "id, study_id, algorithm, settings, seed, state, best_parameters, best_objective, stop_reason, created_at, "
    "finished_at, space_mapping";

CalibrationRow read_calibration(const Statement& s) {
  CalibrationRow row;
  row.id = s.column_int(0);
  row.study_id = s.column_int(1);
  row.algorithm = s.column_text(2);
  row.settings_json = s.column_text(3);
  row.seed = s.column_int(4);
  row.state = calibration_state_from_string(s.column_text(5)).value_or(CalibrationState::running);
  row.best_parameters_json = s.column_text(6);
  row.best_objective = s.column_optional_double(7);
  row.stop_reason = s.column_text(8);
  row.created_at = s.column_double(9);
  row.finished_at = s.column_optional_double(10);
  row.space_mapping_json = s.column_text(11);
  return row;
}

// Point ids as a JSON array; the ids are integers, so no JSON library is needed.
std::string ids_to_json(const std::vector<std::int64_t>& ids) {
  std::string out = "[";
  for (std::size_t i = 0; i < ids.size(); ++i) {
    if (i > 0) out += ",";
    out += std::to_string(ids[i]);
  }
  return out + "]";
}

}  // namespace

Result<std::int64_t> Store::create_calibration(const CalibrationRow& calibration) {
  return impl_->writing([&]() -> Result<std::int64_t> {
    if (Status exists = impl_->require_study(calibration.study_id); !exists) return exists.error();
    Result<BoundStatement> s = impl_->bound(
        "INSERT INTO calibrations (study_id, algorithm, settings, seed, state, best_parameters, best_objective, "
        "stop_reason, created_at) VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9)",
        calibration.study_id, calibration.algorithm, calibration.settings_json, calibration.seed,
        to_string(calibration.state), TextOrNull{calibration.best_parameters_json}, calibration.best_objective,
        TextOrNull{calibration.stop_reason}, calibration.created_at != 0 ? calibration.created_at : impl_->now());
    if (!s) return s.error();
    if (Status ran = (*s)->run(); !ran) return ran.error();
    return impl_->last_rowid();
  });
}

Status Store::add_evaluation(const EvaluationRow& evaluation) {
  return impl_->writing([&]() -> Status {
    Result<BoundStatement> s = impl_->bound(
        "INSERT INTO calibration_evaluations (calibration_id, iteration, parameters, objective, residuals, "
        "point_ids, created_at, start, fidelity, role) VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9, ?10)",
        evaluation.calibration_id, evaluation.iteration, evaluation.parameters_json, evaluation.objective,
        evaluation.residuals_json, ids_to_json(evaluation.point_ids),
        evaluation.created_at != 0 ? evaluation.created_at : impl_->now(), static_cast<std::int64_t>(evaluation.start),
        evaluation.fidelity, evaluation.role);
    if (!s) return s.error();
    if (Status ran = (*s)->run(); !ran) {
      DbError e = ran.error();
      e.message = "cannot add evaluation " + std::to_string(evaluation.iteration) + " of calibration " +
                  std::to_string(evaluation.calibration_id) +
                  " (the calibration must exist, iterations are unique): " + e.message;
      return e;
    }
    return {};
  });
}

Status Store::finish_calibration(std::int64_t calibration_id, CalibrationState state,
                                 const std::string& best_parameters_json, std::optional<double> best_objective,
                                 const std::string& stop_reason) {
  return impl_->writing([&]() -> Status {
    Result<BoundStatement> s = impl_->bound(
        "UPDATE calibrations SET state = ?2, best_parameters = ?3, best_objective = ?4, stop_reason = ?5, "
        "finished_at = ?6 WHERE id = ?1",
        calibration_id, to_string(state), TextOrNull{best_parameters_json}, best_objective, TextOrNull{stop_reason},
        impl_->now());
    if (!s) return s.error();
    if (Status ran = (*s)->run(); !ran) return ran;
    if (impl_->changes() == 0) {
      return make_db_error(DbErrorKind::not_found, "no calibration " + std::to_string(calibration_id));
    }
    return {};
  });
}

Status Store::update_calibration_best(std::int64_t calibration_id, const std::string& best_parameters_json,
                                      double best_objective) {
  return impl_->writing([&]() -> Status {
    Result<BoundStatement> s =
        impl_->bound("UPDATE calibrations SET best_parameters = ?2, best_objective = ?3 WHERE id = ?1", calibration_id,
                     best_parameters_json, best_objective);
    if (!s) return s.error();
    if (Status ran = (*s)->run(); !ran) return ran;
    if (impl_->changes() == 0) {
      return make_db_error(DbErrorKind::not_found, "no calibration " + std::to_string(calibration_id));
    }
    return {};
  });
}

Status Store::set_calibration_space_mapping(std::int64_t calibration_id, const std::string& space_mapping_json) {
  return impl_->writing([&]() -> Status {
    Result<BoundStatement> s = impl_->bound("UPDATE calibrations SET space_mapping = ?2 WHERE id = ?1", calibration_id,
                                            TextOrNull{space_mapping_json});
    if (!s) return s.error();
    if (Status ran = (*s)->run(); !ran) return ran;
    if (impl_->changes() == 0) {
      return make_db_error(DbErrorKind::not_found, "no calibration " + std::to_string(calibration_id));
    }
    return {};
  });
}

Result<CalibrationRow> Store::calibration(std::int64_t calibration_id) {
  return impl_->retrying([&]() -> Result<CalibrationRow> {
    return impl_->row_by_id(std::string("SELECT ") + kCalibrationColumns + " FROM calibrations WHERE id = ?1",
                            calibration_id, "calibration", read_calibration);
  });
}

Result<std::vector<CalibrationRow>> Store::list_calibrations() {
  return impl_->retrying([&]() -> Result<std::vector<CalibrationRow>> {
    Result<BoundStatement> s =
        impl_->bound(std::string("SELECT ") + kCalibrationColumns + " FROM calibrations ORDER BY id");
    if (!s) return s.error();
    std::vector<CalibrationRow> rows;
    for (;;) {
      Result<bool> row = (*s)->step();
      if (!row) return row.error();
      if (!*row) return rows;
      rows.push_back(read_calibration(**s));
    }
  });
}

Result<std::vector<EvaluationRow>> Store::calibration_history(std::int64_t calibration_id) {
  return impl_->reading([&]() -> Result<std::vector<EvaluationRow>> {
    Result<bool> exists = impl_->row_by_id("SELECT 1 FROM calibrations WHERE id = ?1", calibration_id, "calibration",
                                           [](const Statement&) { return true; });
    if (!exists) return exists.error();
    // json_each turns the stored id array back into rows, so no JSON parser is needed here.
    Result<BoundStatement> s = impl_->bound(
        "SELECT e.iteration, e.parameters, e.objective, e.residuals, e.created_at, j.value, e.start, e.fidelity, "
        "e.role "
        "FROM calibration_evaluations e LEFT JOIN json_each(e.point_ids) j "
        "WHERE e.calibration_id = ?1 ORDER BY e.iteration, j.key",
        calibration_id);
    if (!s) return s.error();
    std::vector<EvaluationRow> rows;
    for (;;) {
      Result<bool> row = (*s)->step();
      if (!row) return row.error();
      if (!*row) return rows;
      const std::int64_t iteration = (*s)->column_int(0);
      if (rows.empty() || rows.back().iteration != iteration) {
        EvaluationRow e;
        e.calibration_id = calibration_id;
        e.iteration = iteration;
        e.parameters_json = (*s)->column_text(1);
        e.objective = (*s)->column_optional_double(2);
        e.residuals_json = (*s)->column_text(3);
        e.created_at = (*s)->column_double(4);
        e.start = static_cast<int>((*s)->column_int(6));
        e.fidelity = (*s)->column_text(7);
        e.role = (*s)->column_text(8);
        rows.push_back(std::move(e));
      }
      if (!(*s)->is_null(5)) rows.back().point_ids.push_back((*s)->column_int(5));
    }
  });
}

}  // namespace demcal::db
