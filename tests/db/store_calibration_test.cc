#include <gtest/gtest.h>

#include "db/query.h"
#include "db/store.h"
#include "db_test_support.h"

namespace demcal::db {
namespace {

using testing::FakeClock;
using testing::open_store;
using testing::TempDir;

CalibrationRow bobyqa(std::int64_t study_id) {
  CalibrationRow c;
  c.study_id = study_id;
  c.algorithm = "LN_BOBYQA";
  c.settings_json = "{\"max_evaluations\":30}";
  c.seed = 7;
  return c;
}

TEST(StoreCalibration, CreateAddEvaluationsFinishAndReadBack) {
  TempDir dir;
  FakeClock clock;
  Store store = open_store(dir.file("demcal.db"), &clock);
  StudyRow study = testing::sample_study("charpy-energy");
  study.kind = StudyKind::calibration;
  const std::int64_t study_id = store.submit_study(study, {})->study_id;
  Result<std::int64_t> id = store.create_calibration(bobyqa(study_id));
  ASSERT_TRUE(id.ok()) << id.error().message;

  for (int i = 0; i < 3; ++i) {
    NewPoint p;
    p.idx = i;
    p.parameters_json = "{\"max_strain\":" + std::to_string(0.08 + 0.01 * i) + "}";
    p.config_hash = "cal" + std::to_string(i);
    Result<std::vector<std::int64_t>> points = store.add_points(study_id, {p});
    ASSERT_TRUE(points.ok()) << points.error().message;
    EvaluationRow e;
    e.calibration_id = *id;
    e.iteration = i;
    e.parameters_json = p.parameters_json;
    if (i != 1) e.objective = 1.0 / (i + 1);  // evaluation 1 failed: no objective
    e.residuals_json = "{\"absorbed_energy\":0.1}";
    e.point_ids = *points;
    clock.advance(1);
    ASSERT_TRUE(store.add_evaluation(e).ok());
  }
  ASSERT_TRUE(store.update_calibration_best(*id, "{\"max_strain\":0.1}", 1.0 / 3).ok());
  Result<CalibrationRow> running = store.calibration(*id);
  EXPECT_EQ(running->state, CalibrationState::running);
  EXPECT_DOUBLE_EQ(*running->best_objective, 1.0 / 3);

  ASSERT_TRUE(store.finish_calibration(*id, CalibrationState::done, "{\"max_strain\":0.1}", 1.0 / 3,
                                       "XTOL_REACHED: x tolerance reached")
                  .ok());
  Result<CalibrationRow> row = store.calibration(*id);
  ASSERT_TRUE(row.ok());
  EXPECT_EQ(row->algorithm, "LN_BOBYQA");
  EXPECT_EQ(row->seed, 7);
  EXPECT_EQ(row->state, CalibrationState::done);
  EXPECT_EQ(row->stop_reason, "XTOL_REACHED: x tolerance reached");
  EXPECT_TRUE(row->finished_at.has_value());

  Result<std::vector<EvaluationRow>> history = store.calibration_history(*id);
  ASSERT_TRUE(history.ok()) << history.error().message;
  ASSERT_EQ(history->size(), 3u);
  EXPECT_EQ((*history)[0].point_ids.size(), 1u);
  EXPECT_FALSE((*history)[1].objective.has_value());
  EXPECT_DOUBLE_EQ(*(*history)[2].objective, 1.0 / 3);
  EXPECT_EQ((*history)[2].parameters_json, "{\"max_strain\":0.100000}");
  EXPECT_EQ(store.list_calibrations()->size(), 1u);

  // The point ids stored per evaluation are JSON users can unnest.
  Result<QueryResult> q = run_read_only_query(
      store.path(), "SELECT e.iteration, j.value FROM calibration_evaluations e, json_each(e.point_ids) j "
                    "ORDER BY e.iteration");
  ASSERT_TRUE(q.ok()) << q.error().message;
  EXPECT_EQ(q->rows.size(), 3u);
}

TEST(StoreCalibration, DuplicateIterationAndUnknownIdsAreRefused) {
  TempDir dir;
  Store store = open_store(dir.file("demcal.db"));
  const std::int64_t study_id = store.submit_study(testing::sample_study(), {})->study_id;
  const std::int64_t id = store.create_calibration(bobyqa(study_id)).value();
  EvaluationRow e;
  e.calibration_id = id;
  e.iteration = 0;
  e.parameters_json = "{}";
  e.residuals_json = "{}";
  ASSERT_TRUE(store.add_evaluation(e).ok());
  Status again = store.add_evaluation(e);
  ASSERT_FALSE(again.ok());
  EXPECT_NE(again.error().message.find("evaluation 0"), std::string::npos) << again.error().message;
  e.calibration_id = 999;
  EXPECT_FALSE(store.add_evaluation(e).ok());
  EXPECT_EQ(store.create_calibration(bobyqa(999)).error().kind, DbErrorKind::not_found);
  EXPECT_EQ(store.calibration(999).error().kind, DbErrorKind::not_found);
  EXPECT_EQ(store.calibration_history(999).error().kind, DbErrorKind::not_found);
  EXPECT_EQ(store.finish_calibration(999, CalibrationState::failed, "", std::nullopt, "x").error().kind,
            DbErrorKind::not_found);
}

}  // namespace
}  // namespace demcal::db
