#include "db/series_file.h"

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <hdf5.h>

#include <filesystem>
#include <fstream>

#include "db_test_support.h"

namespace demcal::db {
namespace {

using testing::file_bytes;
using testing::TempDir;

Series force_series(std::size_t n) {
  Series s;
  s.name = "cutting_force";
  SeriesColumn time{"time", "s", {}};
  SeriesColumn fx{"force_x", "N", {}};
  SeriesColumn fy{"force_y", "N", {}};
  for (std::size_t i = 0; i < n; ++i) {
    time.values.push_back(1e-6 * static_cast<double>(i));
    fx.values.push_back(std::sin(0.1 * static_cast<double>(i)));
    fy.values.push_back(-2.0 * static_cast<double>(i));
  }
  s.columns = {time, fx, fy};
  return s;
}

TEST(SeriesFile, WrittenSeriesReadBackWithColumnsInOrderAndUnits) {
  TempDir dir;
  const std::string path = dir.file("point-1.h5");
  Series energy{"energy", {{"time", "s", {0, 1, 2}}, {"kinetic", "J", {3, 2, 1}}}};
  Status written = write_series_file(path, {force_series(100), energy});
  ASSERT_TRUE(written.ok()) << written.error().message;
  Result<std::vector<std::string>> names = list_series(path);
  ASSERT_TRUE(names.ok()) << names.error().message;
  EXPECT_EQ(*names, (std::vector<std::string>{"cutting_force", "energy"}));
  Result<Series> back = read_series(path, "cutting_force");
  ASSERT_TRUE(back.ok()) << back.error().message;
  const Series expected = force_series(100);
  ASSERT_EQ(back->columns.size(), 3u);
  for (std::size_t c = 0; c < 3; ++c) {
    EXPECT_EQ(back->columns[c].name, expected.columns[c].name);
    EXPECT_EQ(back->columns[c].unit, expected.columns[c].unit);
    EXPECT_EQ(back->columns[c].values, expected.columns[c].values);  // bit for bit
  }
  Result<Series> e = read_series(path, "energy");
  ASSERT_TRUE(e.ok());
  EXPECT_EQ(e->columns[1].unit, "J");
}

TEST(SeriesFile, NoTemporaryFileIsLeftAndRewriteReplacesAtomically) {
  TempDir dir;
  const std::string path = dir.file("point-2.h5");
  ASSERT_TRUE(write_series_file(path, {force_series(10)}).ok());
  ASSERT_TRUE(write_series_file(path, {force_series(20)}).ok());
  int files = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir.path())) {
    ++files;
    EXPECT_EQ(entry.path().filename(), "point-2.h5");
  }
  EXPECT_EQ(files, 1);
  EXPECT_EQ(read_series(path, "cutting_force")->columns[0].values.size(), 20u);
}

TEST(SeriesFile, RefusedWriteLeavesTheOldFileAndNoTemporary) {
  TempDir dir;
  const std::string path = dir.file("point-3.h5");
  ASSERT_TRUE(write_series_file(path, {force_series(5)}).ok());
  const std::string before = file_bytes(path);
  Series uneven = force_series(5);
  uneven.columns[2].values.pop_back();
  Status refused = write_series_file(path, {uneven});
  ASSERT_FALSE(refused.ok());
  EXPECT_EQ(refused.error().kind, DbErrorKind::invalid_argument);
  EXPECT_NE(refused.error().message.find("equally long"), std::string::npos) << refused.error().message;
  EXPECT_FALSE(write_series_file(path, {force_series(3), force_series(3)}).ok());  // duplicate name
  EXPECT_EQ(file_bytes(path), before);
  EXPECT_EQ(std::distance(std::filesystem::directory_iterator(dir.path()), {}), 1);
}

TEST(SeriesFile, UnwritableFolderIsAnIoError) {
  Status s = write_series_file("/nonexistent-dir/deeper/point.h5", {force_series(3)});
  ASSERT_FALSE(s.ok());
  EXPECT_EQ(s.error().kind, DbErrorKind::io);
}

TEST(SeriesFile, NamesAreSanitisedSoTheyCannotLeaveTheFileOrFolder) {
  EXPECT_EQ(sanitize_name("../../etc/passwd"), "_._.._etc_passwd");
  EXPECT_EQ(sanitize_name(".."), "_.");
  EXPECT_EQ(sanitize_name("force x/y"), "force_x_y");
  EXPECT_EQ(sanitize_name("ok-name_1.5"), "ok-name_1.5");
  EXPECT_EQ(sanitize_name(std::string(300, 'a')).size(), 128u);
  for (const std::string& evil : std::vector<std::string>{"../x", "a/../../b", "/abs", "..", ".", "a\\b", std::string("nul\0x", 5)}) {
    const std::string clean = sanitize_name(evil);
    EXPECT_EQ(clean.find('/'), std::string::npos) << evil;
    EXPECT_EQ(clean.find('\\'), std::string::npos) << evil;
    EXPECT_NE(clean.front(), '.') << evil;
  }
  TempDir dir;
  const std::string path = dir.file("p.h5");
  Series s{"../escape/me", {{"time", "s", {0, 1}}, {"a/b", "m", {1, 2}}}};
  ASSERT_TRUE(write_series_file(path, {s}).ok());
  EXPECT_EQ(list_series(path).value(), std::vector<std::string>{"_._escape_me"});
  Result<Series> back = read_series(path, "../escape/me");  // same sanitising on read
  ASSERT_TRUE(back.ok()) << back.error().message;
  EXPECT_EQ(back->columns[1].name, "a_b");
}

TEST(SeriesFile, TruncatedFileIsAnErrorValue) {
  TempDir dir;
  const std::string path = dir.file("trunc.h5");
  ASSERT_TRUE(write_series_file(path, {force_series(5000)}).ok());
  const std::string bytes = file_bytes(path);
  for (std::size_t keep : {bytes.size() / 2, std::size_t{1000}, std::size_t{100}, std::size_t{0}}) {
    { std::ofstream(path, std::ios::binary | std::ios::trunc).write(bytes.data(), static_cast<std::streamsize>(keep)); }
    Result<Series> r = read_series(path, "cutting_force");
    ASSERT_FALSE(r.ok()) << "kept " << keep << " bytes";
    EXPECT_EQ(r.error().kind, DbErrorKind::corrupt) << r.error().message;
    EXPECT_NE(r.error().message.find(path), std::string::npos);
  }
}

TEST(SeriesFile, GarbageFileIsCorruptAndMissingFileIsIo) {
  TempDir dir;
  const std::string path = dir.file("garbage.h5");
  { std::ofstream(path) << std::string(10000, 'z'); }
  Result<std::vector<std::string>> names = list_series(path);
  ASSERT_FALSE(names.ok());
  EXPECT_EQ(names.error().kind, DbErrorKind::corrupt);
  Result<Series> missing = read_series(dir.file("none.h5"), "x");
  ASSERT_FALSE(missing.ok());
  EXPECT_EQ(missing.error().kind, DbErrorKind::io);
}

TEST(SeriesFile, FlippedByteAnywhereGivesAnErrorOrTheWrittenNumbersNeverWrongOnesOrACrash) {
  TempDir dir;
  const std::string path = dir.file("flip.h5");
  const Series written = force_series(200);
  ASSERT_TRUE(write_series_file(path, {written}).ok());
  const std::string good = file_bytes(path);
  // Metadata carries checksums (1.8+ format) and data the Fletcher-32 filter, so a flipped
  // byte is either detected or lies in unused space; ~300 positions spread over the file.
  int errors = 0;
  const std::size_t step = std::max<std::size_t>(1, good.size() / 300);
  for (std::size_t at = 0; at < good.size(); at += step) {
    std::string bad = good;
    bad[at] = static_cast<char>(bad[at] ^ 0x5a);
    { std::ofstream(path, std::ios::binary | std::ios::trunc) << bad; }
    Result<Series> r = read_series(path, "cutting_force");
    if (!r.ok()) {
      ++errors;
      continue;
    }
    ASSERT_EQ(r->columns.size(), written.columns.size()) << "flip at " << at;
    for (std::size_t c = 0; c < written.columns.size(); ++c) {
      EXPECT_EQ(r->columns[c].values, written.columns[c].values) << "flip at byte " << at;
      EXPECT_EQ(r->columns[c].unit, written.columns[c].unit) << "flip at byte " << at;
    }
  }
  EXPECT_GT(errors, 0);
}

TEST(SeriesFile, StaleTemporariesOfDeadWritersAreRemovedOthersKept) {
  TempDir dir;
  std::filesystem::create_directories(dir.path() / "study-1");
  const pid_t child = fork();
  if (child == 0) _exit(0);
  ASSERT_GT(child, 0);
  int status = 0;
  ASSERT_EQ(waitpid(child, &status, 0), child);
  const std::string dead = (dir.path() / "study-1" / ("point-1.h5.tmp-" + std::to_string(child) + "-0")).string();
  const std::string live = (dir.path() / "study-1" / ("point-2.h5.tmp-" + std::to_string(getppid()) + "-0")).string();
  const std::string final_file = (dir.path() / "study-1" / "point-3.h5").string();
  for (const std::string& f : {dead, live, final_file}) std::ofstream(f) << "x";
  Result<std::int64_t> removed = remove_stale_series_temporaries(dir.path().string());
  ASSERT_TRUE(removed.ok()) << removed.error().message;
  EXPECT_EQ(*removed, 1);
  EXPECT_FALSE(std::filesystem::exists(dead));
  EXPECT_TRUE(std::filesystem::exists(live));
  EXPECT_TRUE(std::filesystem::exists(final_file));
  EXPECT_EQ(remove_stale_series_temporaries(dir.file("missing")).value(), 0);
}

TEST(SeriesFile, MissingSeriesIsNotFound) {
  TempDir dir;
  const std::string path = dir.file("p.h5");
  ASSERT_TRUE(write_series_file(path, {force_series(3)}).ok());
  Result<Series> r = read_series(path, "temperature");
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().kind, DbErrorKind::not_found);
}

}  // namespace
}  // namespace demcal::db

namespace demcal::db {
namespace {

// Limits (docs/reliability.md): the writer refuses a column longer than kMaxSeriesRows, and a
// file that claims one (a damaged or foreign file: one chunked dataset of 2^31 doubles that
// occupies a few KiB on disk) is corrupt, refused before 16 GiB are allocated.
TEST(SeriesFileLimits, AColumnLongerThanTheLimitIsRefusedOnWriting) {
  TempDir dir;
  Series s{"long", {{"time", "s", std::vector<double>(kMaxSeriesRows + 1, 0.0)}}};
  const Status st = write_series_file(dir.file("long.h5"), {s});
  ASSERT_FALSE(st.ok());
  EXPECT_EQ(st.error().kind, DbErrorKind::invalid_argument);
  EXPECT_NE(st.error().message.find("more than the limit " + std::to_string(kMaxSeriesRows)), std::string::npos)
      << st.error().message;
  EXPECT_FALSE(std::filesystem::exists(dir.file("long.h5")));
}

TEST(SeriesFileLimits, AFileClaimingAHugeColumnIsCorruptNotAnAllocation) {
  TempDir dir;
  const std::string path = dir.file("huge.h5");
  {
    hid_t file = H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
    ASSERT_GE(file, 0);
    hid_t group = H5Gcreate2(file, "big", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    const hsize_t dims[1] = {hsize_t{1} << 31};
    hid_t space = H5Screate_simple(1, dims, nullptr);
    hid_t plist = H5Pcreate(H5P_DATASET_CREATE);
    const hsize_t chunk[1] = {1024};
    H5Pset_chunk(plist, 1, chunk);
    hid_t dataset = H5Dcreate2(group, "time", H5T_NATIVE_DOUBLE, space, H5P_DEFAULT, plist, H5P_DEFAULT);
    ASSERT_GE(dataset, 0);
    H5Dclose(dataset);
    H5Pclose(plist);
    H5Sclose(space);
    H5Gclose(group);
    H5Fclose(file);
  }
  ASSERT_LT(std::filesystem::file_size(path), 1u << 20);
  Result<Series> r = read_series(path, "big");
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().kind, DbErrorKind::corrupt);
  EXPECT_NE(r.error().message.find("more than the limit"), std::string::npos) << r.error().message;
}

}  // namespace
}  // namespace demcal::db
