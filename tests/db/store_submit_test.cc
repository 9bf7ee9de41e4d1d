#include <gtest/gtest.h>
#include <sqlite3.h>

#include "db/query.h"
#include "db/store.h"
#include "db_test_support.h"

namespace demcal::db {
namespace {

using testing::open_store;
using testing::sample_points;
using testing::sample_study;
using testing::TempDir;

TEST(StoreSubmit, StudyAndPointsAreWrittenWithIdsInInputOrder) {
  TempDir dir;
  Store store = open_store(dir.file("demcal.db"));
  Result<SubmitReceipt> receipt = store.submit_study(sample_study(), sample_points(4));
  ASSERT_TRUE(receipt.ok()) << receipt.error().message;
  ASSERT_EQ(receipt->point_ids.size(), 4u);
  Result<std::vector<PointRow>> points = store.points_of(receipt->study_id);
  ASSERT_TRUE(points.ok());
  ASSERT_EQ(points->size(), 4u);
  for (std::size_t i = 0; i < 4; ++i) {
    EXPECT_EQ((*points)[i].id, receipt->point_ids[i]);
    EXPECT_EQ((*points)[i].idx, static_cast<std::int64_t>(i));
    EXPECT_EQ((*points)[i].state, PointState::queued);
    EXPECT_EQ((*points)[i].scenario, "charpy");  // inherited from the study
    EXPECT_EQ((*points)[i].attempts, 0);
  }
  Result<StudyRow> study = store.study(receipt->study_id);
  ASSERT_TRUE(study.ok());
  EXPECT_EQ(study->name, "charpy-max-strain");
  EXPECT_EQ(study->submitted_text, sample_study().submitted_text);
  EXPECT_GT(study->submitted_at, 0);
  Result<StateCounts> counts = store.counts(receipt->study_id);
  ASSERT_TRUE(counts.ok());
  EXPECT_EQ(counts->queued, 4);
  EXPECT_EQ(counts->total(), 4);
}

TEST(StoreSubmit, DuplicateIndexWritesNothing) {
  TempDir dir;
  const std::string path = dir.file("demcal.db");
  Store store = open_store(path);
  std::vector<NewPoint> points = sample_points(5);
  points[4].idx = 1;  // the fifth point collides with the second
  Result<SubmitReceipt> receipt = store.submit_study(sample_study(), points);
  ASSERT_FALSE(receipt.ok());
  EXPECT_NE(receipt.error().message.find("idx 1"), std::string::npos) << receipt.error().message;
  Result<std::vector<StudyRow>> studies = store.list_studies();
  ASSERT_TRUE(studies.ok());
  EXPECT_TRUE(studies->empty());
  Result<StateCounts> counts = store.counts();
  ASSERT_TRUE(counts.ok());
  EXPECT_EQ(counts->total(), 0);
}

TEST(StoreSubmit, ParametersThatAreNotAJsonObjectWriteNothing) {
  TempDir dir;
  Store store = open_store(dir.file("demcal.db"));
  std::vector<NewPoint> points = sample_points(3);
  points[2].parameters_json = "[1, 2]";
  ASSERT_FALSE(store.submit_study(sample_study(), points).ok());
  points[2].parameters_json = "{\"max_strain\": ";
  ASSERT_FALSE(store.submit_study(sample_study(), points).ok());
  Result<StateCounts> counts = store.counts();
  ASSERT_TRUE(counts.ok());
  EXPECT_EQ(counts->total(), 0);
  EXPECT_TRUE(store.list_studies()->empty());
}

TEST(StoreSubmit, EmptyStudyNameIsRefused) {
  TempDir dir;
  Store store = open_store(dir.file("demcal.db"));
  StudyRow study = sample_study();
  study.name.clear();
  Result<SubmitReceipt> receipt = store.submit_study(study, sample_points(1));
  ASSERT_FALSE(receipt.ok());
  EXPECT_EQ(receipt.error().kind, DbErrorKind::invalid_argument);
}

TEST(StoreSubmit, AddPointsToAStudyKeepsIndicesUniqueAndUsesOwnScenario) {
  TempDir dir;
  Store store = open_store(dir.file("demcal.db"));
  Result<SubmitReceipt> receipt = store.submit_study(sample_study(), sample_points(2));
  ASSERT_TRUE(receipt.ok());
  NewPoint cutting;
  cutting.idx = 2;
  cutting.scenario = "cutting";
  cutting.parameters_json = "{\"depth_of_cut\":2e-4}";
  cutting.config_hash = "c2";
  Result<std::vector<std::int64_t>> ids = store.add_points(receipt->study_id, {cutting});
  ASSERT_TRUE(ids.ok()) << ids.error().message;
  Result<PointRow> point = store.point(ids->front());
  ASSERT_TRUE(point.ok());
  EXPECT_EQ(point->scenario, "cutting");
  EXPECT_FALSE(store.add_points(receipt->study_id, {cutting}).ok());  // idx 2 again
  Result<std::vector<std::int64_t>> missing = store.add_points(9999, {cutting});
  ASSERT_FALSE(missing.ok());
  EXPECT_EQ(missing.error().kind, DbErrorKind::not_found);
}

TEST(StoreSubmit, WideViewHasAColumnPerParameterAndResult) {
  TempDir dir;
  const std::string path = dir.file("demcal.db");
  std::int64_t study_id = 0;
  {
    Store store = open_store(path);
    Result<SubmitReceipt> receipt = store.submit_study(sample_study(), sample_points(2));
    ASSERT_TRUE(receipt.ok());
    study_id = receipt->study_id;
    const WorkerId me = WorkerId::current();
    Result<std::optional<PointRow>> claimed = store.claim_next(me, 60);
    ASSERT_TRUE(claimed.ok() && claimed->has_value());
    ASSERT_TRUE(store
                    .complete((*claimed)->id, me, {{"absorbed_energy", 6.99, "J"}, {"peak_force", 1234.5, "N"}},
                              testing::sample_provenance(), "")
                    .ok());
  }
  Result<QueryResult> rows = run_read_only_query(
      path, "SELECT idx, max_strain, absorbed_energy, peak_force FROM study_" + std::to_string(study_id) +
                "_results ORDER BY idx");
  ASSERT_TRUE(rows.ok()) << rows.error().message;
  ASSERT_EQ(rows->rows.size(), 2u);
  EXPECT_EQ(to_text(rows->rows[0][1]), "0.07");
  EXPECT_EQ(std::get<double>(rows->rows[0][2]), 6.99);
  EXPECT_EQ(std::get<double>(rows->rows[0][3]), 1234.5);
  EXPECT_TRUE(std::holds_alternative<std::monostate>(rows->rows[1][2]));  // not run yet
}

}  // namespace
}  // namespace demcal::db

namespace demcal::db {
namespace {

TEST(StoreSubmit, InMemoryStoreWorksForTests) {
  Result<Store> store = Store::open(":memory:");
  ASSERT_TRUE(store.ok()) << store.error().message;
  ASSERT_TRUE(store->submit_study(testing::sample_study(), testing::sample_points(2)).ok());
  EXPECT_EQ(store->counts()->queued, 2);
  EXPECT_FALSE(store->results_dir().empty());
}

}  // namespace
}  // namespace demcal::db
