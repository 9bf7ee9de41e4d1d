// Snapshot files (issue 8): frames round-trip, the series join them in one file without
// showing the snapshots as a series, mismatched frames are refused, and the XDMF file names
// datasets that exist with the dimensions it declares.
#include "db/snapshot_file.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <regex>

#include "db/series_file.h"
#include "db_test_support.h"

namespace demcal::db {
namespace {

SnapshotStatic two_particles_one_rod_one_body() {
  SnapshotStatic c;
  c.schedule = "every=10";
  c.radius = {1e-4, 2e-4};
  c.rod_cells = {0, 1};
  c.body_triangles = {{0, 1, 2}};
  return c;
}

SnapshotFrame frame_at(double t, std::int64_t step) {
  SnapshotFrame f;
  f.time = t;
  f.step = step;
  f.position = {0, 0, 0, 3e-4 + t, 0, 0};
  f.velocity = {0, 0, 0, 1, 0, 0};
  f.displacement = {0, 0, 0, t, 0, 0};
  f.temperature = {293.15, 293.15 + t};
  f.plastic_strain = {0.01 * t, 0.01 * t};
  f.broken_rods = {0, static_cast<std::int32_t>(step > 10)};
  f.held = {1, 0};
  f.rod_broken = {static_cast<std::uint8_t>(step > 10)};
  f.rod_plastic_strain = {0.01 * t};
  f.body_vertices = {{0, 1, 0, 1, 1, 0, 0, 1, 1 + t}};
  return f;
}

TEST(SnapshotFile, FramesRoundTripAndTheSeriesJoinThemInOneFile) {
  testing::TempDir dir;
  const std::string snap = dir.file("point-1.h5.tmp-snap");
  const std::string path = dir.file("point-1.h5");
  auto writer = SnapshotWriter::create(snap);
  ASSERT_TRUE(writer) << writer.error().message;
  const auto c = two_particles_one_rod_one_body();
  for (int k = 0; k < 3; ++k) ASSERT_TRUE(writer->append(c, frame_at(0.5 * k, 10 * k)));
  ASSERT_TRUE(writer->finish());
  Series force{"force", {{"time", "s", {0, 1}}, {"force", "N", {2, 3}}}};
  SeriesWriteOptions options;
  options.base_file = snap;
  ASSERT_TRUE(write_series_file(path, {force}, options));
  EXPECT_FALSE(std::filesystem::exists(snap));  // consumed

  auto names = list_series(path);
  ASSERT_TRUE(names);
  EXPECT_EQ(*names, std::vector<std::string>{"force"});
  auto s = read_series(path, "force");
  ASSERT_TRUE(s);
  EXPECT_EQ(s->columns[1].values, (std::vector<double>{2, 3}));

  auto index = read_snapshot_index(path);
  ASSERT_TRUE(index) << index.error().message;
  EXPECT_EQ(index->schedule, "every=10");
  EXPECT_EQ(index->particles, 2u);
  EXPECT_EQ(index->rods, 1u);
  EXPECT_EQ(index->time, (std::vector<double>{0, 0.5, 1.0}));
  EXPECT_EQ(index->step, (std::vector<std::int64_t>{0, 10, 20}));
  EXPECT_EQ(index->body_triangles, std::vector<std::size_t>{1});
  EXPECT_EQ(index->body_vertices, std::vector<std::size_t>{3});
  auto f = read_snapshot_frame(path, 2);
  ASSERT_TRUE(f) << f.error().message;
  const SnapshotFrame want = frame_at(1.0, 20);
  EXPECT_EQ(f->position, want.position);
  EXPECT_EQ(f->temperature, want.temperature);
  EXPECT_EQ(f->broken_rods, want.broken_rods);
  EXPECT_EQ(f->held, want.held);
  EXPECT_EQ(f->rod_broken, want.rod_broken);
  EXPECT_EQ(f->body_vertices, want.body_vertices);
  auto constants = read_snapshot_static(path);
  ASSERT_TRUE(constants);
  EXPECT_EQ(constants->rod_cells, c.rod_cells);
  EXPECT_EQ(constants->body_triangles, c.body_triangles);
  EXPECT_EQ(read_snapshot_frame(path, 3).error().kind, DbErrorKind::not_found);
}

TEST(SnapshotFile, AFrameWithOtherCountsIsRefused) {
  testing::TempDir dir;
  auto writer = SnapshotWriter::create(dir.file("s.h5"));
  ASSERT_TRUE(writer);
  const auto c = two_particles_one_rod_one_body();
  ASSERT_TRUE(writer->append(c, frame_at(0, 0)));
  SnapshotFrame bad = frame_at(1, 10);
  bad.temperature.pop_back();
  auto s = writer->append(c, bad);
  ASSERT_FALSE(s);
  EXPECT_EQ(s.error().kind, DbErrorKind::invalid_argument);
  EXPECT_EQ(writer->frames(), 1u);
}

TEST(SnapshotFile, ASeriesMayNotBeNamedSnapshots) {
  testing::TempDir dir;
  auto s = write_series_file(dir.file("p.h5"), {Series{"snapshots", {{"time", "s", {0}}}}});
  ASSERT_FALSE(s);
  EXPECT_NE(s.error().message.find("reserved"), std::string::npos);
}

TEST(SnapshotFile, AFileWithoutSnapshotsSaysSo) {
  testing::TempDir dir;
  const std::string path = dir.file("p.h5");
  ASSERT_TRUE(write_series_file(path, {Series{"force", {{"time", "s", {0}}}}}));
  auto has = has_snapshots(path);
  ASSERT_TRUE(has);
  EXPECT_FALSE(*has);
  EXPECT_EQ(read_snapshot_index(path).error().kind, DbErrorKind::not_found);
}

TEST(SnapshotFile, XdmfNamesEveryFrameAndGrid) {
  testing::TempDir dir;
  const std::string path = dir.file("point-7.h5");
  {
    auto writer = SnapshotWriter::create(path);
    ASSERT_TRUE(writer);
    for (int k = 0; k < 2; ++k) ASSERT_TRUE(writer->append(two_particles_one_rod_one_body(), frame_at(k, 10 * k)));
    ASSERT_TRUE(writer->finish());
  }
  const std::string xdmf = dir.file("point-7.xdmf");
  ASSERT_TRUE(write_xdmf(path, xdmf));
  const std::string text = testing::file_bytes(xdmf);
  EXPECT_NE(text.find("CollectionType=\"Temporal\""), std::string::npos);
  EXPECT_NE(text.find("point-7.h5:/snapshots/frame_000001/position"), std::string::npos);  // relative to the XDMF
  EXPECT_NE(text.find("TopologyType=\"Polyline\" NumberOfElements=\"1\" NodesPerElement=\"2\""), std::string::npos);
  EXPECT_NE(text.find("<Grid Name=\"body_0\""), std::string::npos);
  const std::regex time("<Time Value=\"");
  EXPECT_EQ(std::distance(std::sregex_iterator(text.begin(), text.end(), time), std::sregex_iterator()), 2);
}

}  // namespace
}  // namespace demcal::db
