// Faults a long-running service meets, on the built binary: a file system that fills up, a
// results folder that becomes unwritable, truncated and corrupt series files, a database of
// a newer demcal, two hundred concurrent submits with eight runners, and study names meant to
// escape the results folder. Each must end in a clear message with nothing lost.
// The file-system tests mount a small tmpfs and need root (CI runs as root); elsewhere they
// are skipped with the reason.
#include <gtest/gtest.h>
#include <sys/mount.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "cli/cli_test_support.h"

namespace demcal {
namespace {

namespace fs = std::filesystem;
using testing::run_demcal;

std::string read_bytes(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

nlohmann::json last_json_object(const std::string& text) { return nlohmann::json::parse(text.substr(text.rfind('{'))); }

// Two tensile points on a small specimen (a second or two each); each writes a series file.
constexpr const char* kTwoPoints = R"({
  "name": "tensile-two",
  "scenario": "tensile",
  "preset": "quick",
  "parameters": { "workpiece_length": "6 mm" },
  "sweep": { "grid": { "rod_modulus": ["40 GPa", "60 GPa"] } }
})";

class Faults : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("demcal_faults_" + std::to_string(::getpid()) + "_" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    db_ = (dir_ / "studies.db").string();
  }
  void TearDown() override {
    // Runners a failed assertion left behind.
    if (fs::exists(dir_ / "runners.pid")) {
      (void)std::system(("kill -KILL $(cat " + (dir_ / "runners.pid").string() + ") 2>/dev/null").c_str());
    }
    for (auto it = mounts_.rbegin(); it != mounts_.rend(); ++it) ::umount2(it->c_str(), MNT_DETACH);
    std::error_code ec;
    fs::permissions(dir_, fs::perms::owner_all, fs::perm_options::add, ec);
    fs::remove_all(dir_, ec);
  }

  std::string write(const std::string& name, const std::string& text) {
    const auto path = dir_ / name;
    std::ofstream(path) << text;
    return path.string();
  }
  testing::CommandOutput demcal(const std::string& args) { return run_demcal(args + " --db " + db_); }

  // Mounts a tmpfs of `bytes` at `where` (created); false with *why when that is not possible.
  bool mount_tmpfs(const fs::path& where, std::size_t bytes, const char* flags, std::string* why) {
    if (::geteuid() != 0) {
      *why = "needs root to mount a tmpfs (CI runs as root)";
      return false;
    }
    fs::create_directories(where);
    const std::string options = "size=" + std::to_string(bytes) + (flags[0] != '\0' ? std::string(",") + flags : "");
    if (::mount("tmpfs", where.c_str(), "tmpfs", 0, options.c_str()) != 0) {
      *why = std::string("mount tmpfs failed: ") + std::strerror(errno);
      return false;
    }
    mounts_.push_back(where.string());
    return true;
  }

  int point_count(const std::string& where) {
    auto q = demcal("query \"SELECT count(*) AS n FROM points WHERE " + where + "\" --format json");
    return nlohmann::json::parse(q.output)[0].at("n").get<int>();
  }

  fs::path dir_;
  std::string db_;
  std::vector<std::string> mounts_;
};

// Fills the file system holding `folder` with one file until write() fails with ENOSPC.
std::size_t fill_up(const fs::path& file) {
  FILE* f = std::fopen(file.c_str(), "wb");
  if (f == nullptr) return 0;
  std::setvbuf(f, nullptr, _IONBF, 0);
  const std::string block(4096, 'x');
  std::size_t written = 0;
  for (;;) {
    const std::size_t n = std::fwrite(block.data(), 1, block.size(), f);
    written += n;
    if (n < block.size()) break;
  }
  std::size_t n = 0;  // the last bytes of the last page
  while ((n = std::fwrite("x", 1, 1, f)) == 1) written += n;
  std::fclose(f);
  return written;
}

TEST_F(Faults, FullFileSystemStopsTheRunnerWithAMessageAndTheDatabaseStaysIntactAndResumable) {
  const fs::path disk = dir_ / "disk";
  std::string why;
  if (!mount_tmpfs(disk, 4 << 20, "", &why)) GTEST_SKIP() << why;
  // Three moments the disk is full: before the runner can even open the database (0 bytes
  // left), when it claims a point or writes the first series file (48 KiB), and after the
  // first point is stored (160 KiB; a series file is some 70 KiB).
  for (const std::size_t slack : {std::size_t{0}, std::size_t{48} << 10, std::size_t{160} << 10}) {
    SCOPED_TRACE("free bytes left: " + std::to_string(slack));
    const fs::path here = disk / ("slack-" + std::to_string(slack));
    fs::create_directories(here);
    db_ = (here / "studies.db").string();
    ASSERT_EQ(demcal("submit " + write("two.json", kTwoPoints)).exit_status, 0);
    const std::size_t filled = fill_up(here / "filler");
    ASSERT_GT(filled, slack);
    fs::resize_file(here / "filler", filled - slack);

    // Whether the runner already fails opening the database (its -shm cannot be created) or
    // only when it stores a result, it stops with a status that is not success and one message.
    auto run = demcal("run --jobs 1");
    if (run.exit_status != 0) {
      EXPECT_TRUE(run.exit_status == 1 || run.exit_status == 2) << run.output;
      EXPECT_NE(run.output.find("demcal: "), std::string::npos) << run.output;
      // The reason is the one the system gave, in words a user can act on.
      EXPECT_TRUE(run.output.find("No space left") != std::string::npos ||
                  run.output.find("full") != std::string::npos)
          << run.output;
    }
    EXPECT_EQ(run.output.find("database is locked"), std::string::npos) << run.output;

    // Space again: the database is intact, nothing was lost or marked failed, and a run resumes.
    fs::remove(here / "filler");
    auto integrity = demcal("query \"PRAGMA integrity_check\" --format json");
    EXPECT_NE(integrity.output.find("\"ok\""), std::string::npos) << integrity.output;
    EXPECT_EQ(point_count("state = 'failed'"), 0) << run.output;
    auto resume = demcal("run --jobs 1 --format json");
    ASSERT_EQ(resume.exit_status, 0) << resume.output;
    EXPECT_EQ(point_count("state = 'done'"), 2);
    EXPECT_EQ(point_count("state = 'done' AND attempts > 2"), 0);
    std::cout << "slack " << slack << " B: first run exit " << run.exit_status << "\n";
    fs::remove_all(here);
  }
}

TEST_F(Faults, UnwritableResultsFolderStopsTheRunnerAndLeavesThePointsQueued) {
  ASSERT_EQ(demcal("submit " + write("two.json", kTwoPoints)).exit_status, 0);
  const fs::path results = db_ + ".results";
  // Root writes through permission bits, so as root the folder becomes a read-only mount;
  // otherwise it loses its write permission.
  std::string why;
  bool mounted = false;
  if (::geteuid() == 0) {
    if (!mount_tmpfs(results, 1 << 20, "ro", &why)) GTEST_SKIP() << why;
    mounted = true;
  } else {
    fs::create_directories(results);
    fs::permissions(results, fs::perms::owner_read | fs::perms::owner_exec);
  }
  auto run = demcal("run --jobs 1");
  EXPECT_EQ(run.exit_status, 1) << run.output;
  EXPECT_NE(run.output.find("demcal: stopped: cannot store the series file of point"), std::string::npos)
      << run.output;
  EXPECT_EQ(point_count("state = 'failed'"), 0) << "a folder problem is not the point's fault";
  EXPECT_EQ(point_count("state = 'running'"), 0) << "the point was not put back";
  EXPECT_EQ(point_count("state = 'queued'"), 2);

  if (mounted) {
    ASSERT_EQ(::umount2(results.c_str(), 0), 0) << std::strerror(errno);
    mounts_.clear();
  } else {
    fs::permissions(results, fs::perms::owner_all);
  }
  auto resume = demcal("run --jobs 1");
  ASSERT_EQ(resume.exit_status, 0) << resume.output;
  EXPECT_EQ(point_count("state = 'done'"), 2);
}

TEST_F(Faults, TruncatedAndCorruptSeriesFilesAreReportedPerPointAndTheRestStaysReadable) {
  const std::string three = R"({
    "name": "tensile-three", "scenario": "tensile", "preset": "quick",
    "parameters": { "workpiece_length": "6 mm" },
    "sweep": { "grid": { "rod_modulus": ["40 GPa", "50 GPa", "60 GPa"] } }
  })";
  ASSERT_EQ(demcal("submit " + write("three.json", three)).exit_status, 0);
  ASSERT_EQ(demcal("run --jobs 2").exit_status, 0);
  auto file_of = [&](int point) {
    auto show = demcal("show " + std::to_string(point) + " --format json");
    return nlohmann::json::parse(show.output).at("series_file").get<std::string>();
  };
  const std::string truncated = file_of(1), corrupt = file_of(2);
  fs::resize_file(truncated, fs::file_size(truncated) / 2);
  {
    std::fstream f(corrupt, std::ios::in | std::ios::out | std::ios::binary);
    f.seekp(0);
    f << std::string(512, '\xff');  // the superblock and what follows
  }
  for (int point : {1, 2}) {
    auto show = demcal("show " + std::to_string(point) + " --format json");
    ASSERT_EQ(show.exit_status, 0) << show.output;
    const auto j = nlohmann::json::parse(show.output);
    EXPECT_TRUE(j.contains("series_error")) << point << ": " << show.output;
    EXPECT_FALSE(j.at("results").empty()) << "the point's scalars are still there";
    auto exported = demcal("export " + std::to_string(point) + " --series stress_strain");
    EXPECT_NE(exported.exit_status, 0) << exported.output;
    EXPECT_NE(exported.output.find("point " + std::to_string(point)), std::string::npos) << exported.output;
  }
  auto results = demcal("results 1 --format json");
  ASSERT_EQ(results.exit_status, 0) << results.output;
  EXPECT_EQ(nlohmann::json::parse(results.output).size(), 3u);
  auto good = demcal("export 3 --series stress_strain --format csv");
  ASSERT_EQ(good.exit_status, 0) << good.output;
  EXPECT_GT(std::count(good.output.begin(), good.output.end(), '\n'), 10);
}

TEST_F(Faults, DatabaseOfANewerSchemaIsRefusedByEveryCommandAndStaysByteIdentical) {
  ASSERT_EQ(demcal("submit " + write("two.json", kTwoPoints)).exit_status, 0);
  ASSERT_FALSE(fs::exists(db_ + "-wal")) << "the last connection should have checkpointed";
  {  // what a future demcal leaves: a higher user_version (header offset 60, big-endian)
    std::fstream f(db_, std::ios::in | std::ios::out | std::ios::binary);
    f.seekp(60);
    const char v[4] = {0, 0, 0x03, static_cast<char>(0xe7)};  // 999
    f.write(v, 4);
  }
  const std::string before = read_bytes(db_);
  for (const char* command : {"status", "run", "work", "submit two.json", "results 1", "show 1", "cancel 1",
                              "retry 1", "export 1 --series stress_strain"}) {
    const std::string args = std::string(command) == "submit two.json" ? "submit " + (dir_ / "two.json").string()
                                                                         : std::string(command);
    auto r = demcal(args);
    EXPECT_EQ(r.exit_status, 2) << command << ": " << r.output;
    EXPECT_NE(r.output.find("newer than this demcal"), std::string::npos) << command << ": " << r.output;
    EXPECT_EQ(read_bytes(db_), before) << command << " changed the file";
  }
  // No refused command even created the write-ahead log.
  EXPECT_FALSE(fs::exists(db_ + "-wal"));
  // The read-only query path may read it (it cannot write anything), but must not change it.
  // (SQLite's reader of a WAL-mode file creates an empty -wal and the -shm index beside it.)
  (void)demcal("query \"SELECT count(*) FROM points\"");
  EXPECT_EQ(read_bytes(db_), before) << "query changed the file";
  if (fs::exists(db_ + "-wal")) {
    EXPECT_EQ(fs::file_size(db_ + "-wal"), 0u);
  }
}

TEST_F(Faults, TwoHundredConcurrentSubmitsAndEightRunnersLoseAndDuplicateNothing) {
  // 200 one-point studies of four configurations: four real runs, the rest from the cache,
  // so the contention (claims, cache look-ups, completions) is the test, not the physics.
  for (int i = 0; i < 4; ++i) {
    write("s" + std::to_string(i) + ".json",
          R"({"name": "c)" + std::to_string(i) + R"(", "scenario": "tensile", "preset": "quick",
              "parameters": {"workpiece_length": "6 mm", "rod_modulus": ")" +
              std::to_string(40 + 10 * i) + R"( GPa"}})");
  }
  ASSERT_EQ(demcal("submit " + (dir_ / "s0.json").string()).exit_status, 0);  // creates the file
  const std::string bin = DEMCAL_BINARY;
  // Eight runners that wait for work, then 199 submits at once; the runners are stopped once
  // every point is done.
  std::string script = "cd " + dir_.string() + " && { ";
  for (int r = 0; r < 8; ++r) {
    script += bin + " work --jobs 1 --format json --db " + db_ + " > runner" + std::to_string(r) + ".out 2>&1 & echo $! >> runners.pid; ";
  }
  script += "pids=''; ";
  for (int s = 1; s < 200; ++s) {
    script += bin + " submit s" + std::to_string(s % 4) + ".json --db " + db_ + " > submit" + std::to_string(s) +
              ".out 2>&1 & pids=\"$pids $!\"; ";
  }
  script += "failed=0; for p in $pids; do wait $p || failed=$((failed+1)); done; echo $failed > submits.failed; }";
  ASSERT_EQ(std::system(("bash -c '" + script + "'").c_str()), 0);
  EXPECT_EQ(read_bytes(dir_ / "submits.failed"), "0\n") << "a submit failed";
  // Wait until every point is done (or two minutes), then stop the runners (SIGTERM: finish and stop).
  for (int i = 0; i < 240 && point_count("state = 'done'") < 200; ++i) ::usleep(500000);
  ASSERT_EQ(std::system(("kill -TERM $(cat " + (dir_ / "runners.pid").string() + ") ; sleep 0.2; "
                         "for p in $(cat " + (dir_ / "runners.pid").string() + "); do "
                         "while kill -0 $p 2>/dev/null; do sleep 0.1; done; done").c_str()),
            0);

  EXPECT_EQ(point_count("1"), 200) << "a submitted point is missing";
  EXPECT_EQ(point_count("state = 'done'"), 200);
  EXPECT_EQ(point_count("attempts > 1"), 0) << "a point was claimed twice";
  auto q = demcal("query \"SELECT count(DISTINCT study_id) AS n FROM points\" --format json");
  EXPECT_EQ(nlohmann::json::parse(q.output)[0].at("n"), 200);
  int done = 0, cached = 0;
  for (const auto& entry : fs::directory_iterator(dir_)) {
    if (entry.path().extension() != ".out") continue;
    const std::string text = read_bytes(entry.path());
    EXPECT_EQ(text.find("locked"), std::string::npos) << entry.path() << ":\n" << text;
    EXPECT_EQ(text.find("database is busy"), std::string::npos) << entry.path() << ":\n" << text;
    if (entry.path().filename().string().rfind("runner", 0) == 0) {
      const auto j = last_json_object(text);
      done += j.at("done").get<int>();
      cached += j.at("cached").get<int>();
    }
  }
  EXPECT_EQ(done + cached, 200) << "the runners' own counts do not add up to the points";
}

TEST_F(Faults, StudyNamesThatLookLikePathsNeverLeaveTheResultsFolder) {
  for (const char* name : {"../../escape", "/etc/passwd", "..", "a/../../b", "%2e%2e%2fx"}) {
    auto r = demcal("submit " + write("n.json", std::string(R"({"name": ")") + name +
                                                     R"(", "scenario": "tensile", "preset": "quick",
      "parameters": {"workpiece_length": "6 mm"}})"));
    // Either refused as a name (exit 2) or accepted; never anything else.
    EXPECT_TRUE(r.exit_status == 0 || r.exit_status == 2) << name << ": " << r.output;
  }
  const auto files_before = [&] {
    std::set<std::string> s;
    for (const auto& e : fs::recursive_directory_iterator(dir_.parent_path() / dir_.filename())) {
      s.insert(e.path().string());
    }
    return s;
  }();
  const std::set<std::string> outside_before = [&] {
    std::set<std::string> s;
    for (const auto& e : fs::directory_iterator(dir_.parent_path())) s.insert(e.path().filename().string());
    return s;
  }();
  auto run = demcal("run --jobs 2");
  ASSERT_EQ(run.exit_status, 0) << run.output;
  const fs::path results = fs::canonical(db_ + ".results");
  for (const auto& e : fs::recursive_directory_iterator(dir_)) {
    if (files_before.count(e.path().string()) != 0) continue;
    const fs::path p = fs::canonical(e.path());
    const bool inside = p.string().rfind(results.string(), 0) == 0 || p.string().rfind(db_, 0) == 0;
    EXPECT_TRUE(inside) << p << " was created outside " << results;
  }
  std::set<std::string> outside_after;
  for (const auto& e : fs::directory_iterator(dir_.parent_path())) outside_after.insert(e.path().filename().string());
  for (const auto& f : outside_after) {
    // Other tests run in parallel in the same temp folder: only names of ours count.
    EXPECT_TRUE(outside_before.count(f) != 0 || (f.find("escape") == std::string::npos && f != "b"))
        << f << " appeared beside the test folder";
  }
  EXPECT_FALSE(fs::exists("/etc/passwd.h5"));
}

}  // namespace
}  // namespace demcal
