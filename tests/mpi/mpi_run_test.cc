// `mpirun ... demcal run --mpi` (issue 7) on the built binary: the same results bit for bit as
// a local run, a worker rank killed mid-study loses nothing, and a calibration under MPI ends
// where it ends without. Run as CI runs them: as root, more ranks than cores (--oversubscribe).
#include <gtest/gtest.h>
#include <signal.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <regex>
#include <sstream>
#include <thread>
#include <vector>

#include "cli/cli_test_support.h"

namespace demcal {
namespace {

namespace fs = std::filesystem;
using testing::run_demcal;

std::string read_text(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// mpirun with what a container's root needs (and no cross-memory-attach copies, which
// containers without ptrace rights refuse), and a wall-clock limit so a hang fails the test
// instead of the whole suite.
// detect_leaks=0: in CI's ASan stage the ranks are ASan builds, and OpenMPI frees nothing of
// its own at MPI_Finalize/MPI_Abort (by design), much of it from MCA components already
// unloaded at exit, so LeakSanitizer's report has no frame to suppress by name. Leaks of
// demcal's own code are checked by every other test; ASan's other checks stay on here.
std::string mpirun(int ranks, const std::string& extra) {
  return "ASAN_OPTIONS=detect_leaks=0 OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 "
         "OMPI_MCA_btl_vader_single_copy_mechanism=none "
         "timeout 400 " + std::string(DEMCAL_MPIEXEC) +
         " --oversubscribe " + extra + " -np " + std::to_string(ranks) + " " + DEMCAL_BINARY;
}

class MpiRun : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("demcal_mpi_" + std::to_string(::getpid()) + "_" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override {
    if (!HasFailure()) fs::remove_all(dir_);
  }
  std::string write(const std::string& name, const std::string& text) {
    const auto path = dir_ / name;
    std::ofstream(path) << text;
    return path.string();
  }
  std::string db(const std::string& name) const { return (dir_ / name).string(); }
  // Runs a shell command; stdout and stderr go to files in the test folder. Returns its status.
  int shell(const std::string& command, const std::string& name) {
    const std::string full = command + " > " + (dir_ / (name + ".out")).string() + " 2> " +
                             (dir_ / (name + ".err")).string();
    const int status = std::system(full.c_str());
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  }
  std::string out(const std::string& name) const { return read_text(dir_ / (name + ".out")); }
  std::string err(const std::string& name) const { return read_text(dir_ / (name + ".err")); }

  fs::path dir_;
};

// Six tensile points on a specimen smaller than the quick preset: a second or two each.
constexpr const char* kSixPoints = R"({
  "name": "tensile-six", "scenario": "tensile", "preset": "quick",
  "parameters": { "workpiece_length": "6 mm" },
  "sweep": { "grid": { "rod_modulus": ["40 GPa", "48 GPa", "56 GPa", "64 GPa", "72 GPa", "80 GPa"] } }
})";

// The pids whose parent is `parent`, from /proc (a clean Debian has no pgrep).
std::vector<long> children_of(long parent) {
  std::vector<long> out;
  for (const auto& entry : fs::directory_iterator("/proc")) {
    const std::string name = entry.path().filename().string();
    if (name.empty() || name.find_first_not_of("0123456789") != std::string::npos) continue;
    const std::string stat = read_text(entry.path() / "stat");
    // "pid (comm) state ppid ...": comm may hold spaces, so read after its closing parenthesis.
    const auto close = stat.rfind(')');
    if (close == std::string::npos) continue;
    std::istringstream rest(stat.substr(close + 1));
    std::string state;
    long ppid = 0;
    if (rest >> state >> ppid && ppid == parent) out.push_back(std::stol(name));
  }
  return out;
}

nlohmann::json query(const std::string& database, const std::string& sql) {
  auto q = run_demcal("query \"" + sql + "\" --format json --db " + database);
  return nlohmann::json::parse(q.output);
}

// Every point of study 1 done once, its series intact, its result rows not doubled.
void expect_every_point_done_once(const std::string& database, int points) {
  const auto rows = query(database, "SELECT state, attempts, series_path FROM points ORDER BY idx");
  ASSERT_EQ(rows.size(), static_cast<std::size_t>(points)) << rows;
  for (const auto& row : rows) {
    EXPECT_EQ(row.at("state"), "done") << row;
    EXPECT_EQ(row.at("attempts"), 1) << "a point was run to its end more than once: " << row;
    // Stored relative to the database's folder.
    const fs::path series = fs::path(database).parent_path() / row.at("series_path").get<std::string>();
    EXPECT_TRUE(fs::exists(series)) << row;
  }
  const auto doubled = query(database,
                             "SELECT count(*) AS n FROM (SELECT point_id, name FROM results GROUP BY point_id, name "
                             "HAVING count(*) > 1)");
  EXPECT_EQ(doubled.at(0).at("n"), 0);
}

TEST_F(MpiRun, ThreeRanksGiveTheResultsOfOneLocalJobBitForBit) {
  const std::string study = write("six.json", kSixPoints);
  const std::string local = db("local.db"), mpi = db("mpi.db");
  ASSERT_EQ(run_demcal("submit " + study + " --db " + local).exit_status, 0);
  ASSERT_EQ(run_demcal("submit " + study + " --db " + mpi).exit_status, 0);
  ASSERT_EQ(shell(std::string(DEMCAL_BINARY) + " run --jobs 1 --threads 1 --format json --db " + local, "local"), 0)
      << err("local");
  ASSERT_EQ(shell(mpirun(3, "") + " run --mpi --threads 1 --format json --db " + mpi, "mpi"), 0) << err("mpi");
  const auto summary = nlohmann::json::parse(out("mpi"));
  EXPECT_EQ(summary.at("done"), 6) << out("mpi") << err("mpi");
  EXPECT_NE(err("mpi").find("mpi: 2 worker rank(s)"), std::string::npos) << err("mpi");

  // Scalars: the whole results table, every number to the last bit (JSON keeps 17 digits).
  const auto a = run_demcal("results 1 --format json --db " + local).output;
  const auto b = run_demcal("results 1 --format json --db " + mpi).output;
  EXPECT_EQ(a, b);
  // Series: the exported CSV of every point (shortest round-trip numbers: equal text is equal bits).
  for (int point = 1; point <= 6; ++point) {
    const std::string args = "export " + std::to_string(point) + " --series stress_strain --format csv --db ";
    const auto sa = run_demcal(args + local), sb = run_demcal(args + mpi);
    ASSERT_EQ(sa.exit_status, 0) << sa.output;
    EXPECT_GT(sa.output.size(), 100u);
    EXPECT_EQ(sa.output, sb.output) << "point " << point;
  }
  // Provenance came back from the workers: their step counts and energy errors, not blanks.
  const auto pa = query(local, "SELECT steps, particle_count, energy_error FROM provenance ORDER BY point_id");
  const auto pb = query(mpi, "SELECT steps, particle_count, energy_error FROM provenance ORDER BY point_id");
  EXPECT_EQ(pa, pb);
  expect_every_point_done_once(mpi, 6);
}

TEST_F(MpiRun, OneRankAloneIsRefusedWithTheReason) {
  const std::string database = db("one.db");
  ASSERT_EQ(run_demcal("submit " + write("six.json", kSixPoints) + " --db " + database).exit_status, 0);
  EXPECT_EQ(shell(mpirun(1, "") + " run --mpi --db " + database, "one"), 2) << err("one");
  EXPECT_NE(err("one").find("--mpi needs at least 2 ranks"), std::string::npos) << err("one");
  EXPECT_EQ(query(database, "SELECT count(*) AS n FROM points WHERE state = 'queued'").at(0).at("n"), 6);
}

TEST_F(MpiRun, AWorkerRankKilledMidStudyLosesNoPoint) {
  const std::string study = write("eight.json", R"({
    "name": "tensile-eight", "scenario": "tensile", "preset": "quick",
    "parameters": { "workpiece_length": "6 mm" },
    "sweep": { "grid": { "rod_modulus": ["40 GPa", "45 GPa", "50 GPa", "55 GPa", "60 GPa", "65 GPa", "70 GPa", "75 GPa"] } }
  })");
  const std::string database = db("kill.db");
  ASSERT_EQ(run_demcal("submit " + study + " --db " + database).exit_status, 0);
  // --enable-recovery: OpenMPI's mpirun otherwise ends the whole job when one rank dies.
  // An 8 s timeout: long against a heartbeat every second even on a loaded machine, short for a test.
  const fs::path rc_file = dir_ / "mpirun.rc";
  const std::string background = "(" + mpirun(3, "--enable-recovery") +
                                 " run --mpi --threads 1 --mpi-timeout 8 --format json --db " + database + " > " +
                                 (dir_ / "kill.out").string() + " 2> " + (dir_ / "kill.err").string() +
                                 "; echo $? > " + rc_file.string() + ") &";
  ASSERT_EQ(std::system(background.c_str()), 0);

  // Rank 1's pid, from rank 0's list of workers; then wait until it runs a point (it has a
  // child process: the point's) and at least one point is done, and kill it.
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(300);
  long pid = 0;
  const std::regex rank1(R"(rank 1 \([^,]*, pid ([0-9]+)\))");
  while (pid == 0 && std::chrono::steady_clock::now() < deadline) {
    std::smatch m;
    const std::string text = err("kill");
    if (std::regex_search(text, m, rank1)) pid = std::stol(m[1]);
    else std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  ASSERT_GT(pid, 0) << err("kill");
  bool killed = false;
  while (!killed && !fs::exists(rc_file) && std::chrono::steady_clock::now() < deadline) {
    const bool has_child = !children_of(pid).empty();
    const auto done = query(database, "SELECT count(*) AS n FROM points WHERE state = 'done'").at(0).at("n").get<int>();
    if (has_child && done >= 1) {
      killed = ::kill(static_cast<pid_t>(pid), SIGKILL) == 0;
    } else {
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
  }
  ASSERT_TRUE(killed) << "the study ended before rank 1 could be killed while running a point: " << err("kill");
  while (!fs::exists(rc_file) && std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(100));  // the echo's write
  ASSERT_TRUE(fs::exists(rc_file)) << "mpirun did not end: " << err("kill");
  const std::string log = err("kill");
  EXPECT_NE(log.find("taken as lost; 1 point(s) go back to the queue"), std::string::npos) << log;
  const std::string text = out("kill");
  const auto summary = nlohmann::json::parse(text.substr(text.rfind('{')));
  EXPECT_EQ(summary.at("done"), 8) << text << log;
  EXPECT_EQ(summary.at("failed"), 0) << text << log;
  expect_every_point_done_once(database, 8);
}

TEST_F(MpiRun, AKilledRankZeroLeavesADatabaseThatAPlainRunResumes) {
  const std::string study = write("six.json", kSixPoints);
  const std::string database = db("resume.db");
  ASSERT_EQ(run_demcal("submit " + study + " --db " + database).exit_status, 0);
  const fs::path rc_file = dir_ / "mpirun.rc", pid_file = dir_ / "mpirun.pid";
  const std::string background = "(" + mpirun(3, "") + " run --mpi --threads 1 --db " + database + " > " +
                                 (dir_ / "r0.out").string() + " 2> " + (dir_ / "r0.err").string() + " & echo $! > " +
                                 pid_file.string() + "; wait $!; echo $? > " + rc_file.string() + ") &";
  ASSERT_EQ(std::system(background.c_str()), 0);
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(300);
  // Rank 0 is the child of mpirun that is not among the workers rank 0 lists.
  std::vector<long> workers;
  const std::regex worker(R"(rank [0-9]+ \([^,]*, pid ([0-9]+)\))");
  while (workers.size() < 2 && std::chrono::steady_clock::now() < deadline) {
    workers.clear();
    const std::string text = err("r0");
    for (auto it = std::sregex_iterator(text.begin(), text.end(), worker); it != std::sregex_iterator(); ++it) {
      workers.push_back(std::stol((*it)[1]));
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  ASSERT_EQ(workers.size(), 2u) << err("r0");
  long rank0 = 0;
  for (long pid : children_of(std::stol(read_text(pid_file)))) {
    if (pid != workers[0] && pid != workers[1]) rank0 = pid;
  }
  ASSERT_GT(rank0, 0);
  bool killed = false;
  while (!killed && !fs::exists(rc_file) && std::chrono::steady_clock::now() < deadline) {
    const auto done = query(database, "SELECT count(*) AS n FROM points WHERE state = 'done'").at(0).at("n").get<int>();
    if (done >= 1) killed = ::kill(static_cast<pid_t>(rank0), SIGKILL) == 0;
    else std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  ASSERT_TRUE(killed) << err("r0");
  while (!fs::exists(rc_file) && std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  const auto left = query(database, "SELECT count(*) AS n FROM points WHERE state != 'done'").at(0).at("n").get<int>();
  EXPECT_GT(left, 0) << "the study finished before rank 0 was killed: the test lost its point";
  // The points rank 0 had handed out are still leased to it: a plain run on this host sees
  // its pid gone and takes them back at once.
  auto resume = run_demcal("run --jobs 1 --threads 1 --format json --db " + database);
  ASSERT_EQ(resume.exit_status, 0) << resume.output;
  const auto rows = query(database, "SELECT state FROM points");
  for (const auto& row : rows) EXPECT_EQ(row.at("state"), "done");
  auto integrity = run_demcal("query \"PRAGMA integrity_check\" --format json --db " + database);
  EXPECT_NE(integrity.output.find("ok"), std::string::npos) << integrity.output;
}

// The JSON summary a command prints as its last line.
nlohmann::json last_line_json(std::string text) {
  while (!text.empty() && text.back() == '\n') text.pop_back();
  const auto start = text.rfind('\n');
  return nlohmann::json::parse(start == std::string::npos ? text : text.substr(start + 1));
}

// Two experiments per evaluation (the same tensile target with and without extra damping), so
// that an evaluation's experiments are out on both worker ranks at once; quick tensile points
// on a 6 mm specimen keep it to seconds.
TEST_F(MpiRun, ACalibrationUnderMpiEndsAtTheSameBestParameters) {
  const std::string study = write("two-experiments.json", R"({
    "name": "tensile-two-dampings", "scenario": "tensile", "preset": "quick",
    "parameters": { "workpiece_length": "6 mm" },
    "calibrate": {
      "free": { "rod_modulus": { "min": "30 GPa", "max": "90 GPa", "start": "50 GPa" } },
      "targets": [
        { "quantity": "youngs_modulus", "value": "40 GPa", "sigma": "1 GPa" },
        { "quantity": "youngs_modulus", "value": "40 GPa", "sigma": "2 GPa", "parameters": { "rod_damping": 0.2 } }
      ],
      "algorithm": "LN_BOBYQA", "max_evaluations": 5, "seed": 1
    }
  })");
  const std::string local = db("local.db"), mpi = db("mpi.db");
  ASSERT_EQ(shell(std::string(DEMCAL_BINARY) + " calibrate " + study + " --format json --db " + local, "local"), 0)
      << err("local");
  ASSERT_EQ(shell(mpirun(3, "") + " calibrate --mpi " + study + " --format json --db " + mpi, "mpi"), 0) << err("mpi");
  const std::string ta = out("local"), tb = out("mpi");
  const auto a = last_line_json(ta), b = last_line_json(tb);
  EXPECT_EQ(a.at("best"), b.at("best")) << ta << "\n" << tb;
  EXPECT_EQ(a.at("objective"), b.at("objective"));
  EXPECT_EQ(a.at("evaluations"), b.at("evaluations"));
  EXPECT_EQ(a.at("simulations"), b.at("simulations"));
  EXPECT_GT(b.at("simulations").get<int>(), 0);
  // Every simulation is one stored point, run once.
  const auto points = query(mpi, "SELECT count(*) AS n, max(attempts) AS attempts FROM points WHERE state = 'done'");
  EXPECT_EQ(points.at(0).at("n"), b.at("simulations"));
  EXPECT_EQ(points.at(0).at("attempts"), 1);
}

// Two starts (calibrate.starts, issue 7): each round's two evaluations go out together, one
// per worker rank; the result is that of the same calibration without MPI.
TEST_F(MpiRun, ATwoStartCalibrationUnderMpiEndsAtTheSameBestAsWithoutIt) {
  const std::string study = write("two-starts.json", R"({
    "name": "tensile-two-starts", "scenario": "tensile", "preset": "quick",
    "parameters": { "workpiece_length": "6 mm" },
    "calibrate": {
      "free": { "rod_modulus": { "min": "30 GPa", "max": "90 GPa", "start": "35 GPa" } },
      "targets": [ { "quantity": "youngs_modulus", "value": "40 GPa", "sigma": "1 GPa" } ],
      "algorithm": "LN_BOBYQA", "max_evaluations": 4, "starts": 2, "seed": 1
    }
  })");
  const std::string local = db("local2.db"), mpi = db("mpi2.db");
  ASSERT_EQ(shell(std::string(DEMCAL_BINARY) + " calibrate " + study + " --jobs 2 --format json --db " + local, "local2"), 0)
      << err("local2");
  ASSERT_EQ(shell(mpirun(3, "") + " calibrate --mpi " + study + " --format json --db " + mpi, "mpi2"), 0) << err("mpi2");
  const std::string ta = out("local2"), tb = out("mpi2");
  const auto a = last_line_json(ta), b = last_line_json(tb);
  EXPECT_EQ(a.at("best"), b.at("best")) << ta << "\n" << tb;
  EXPECT_EQ(a.at("objective"), b.at("objective"));
  EXPECT_EQ(a.at("evaluations"), b.at("evaluations"));
  EXPECT_EQ(a.at("starts"), b.at("starts"));
  ASSERT_EQ(b.at("starts").size(), 2u);
  const auto starts = query(mpi, "SELECT count(DISTINCT start) AS n FROM calibration_evaluations");
  EXPECT_EQ(starts.at(0).at("n"), 2);
}

}  // namespace
}  // namespace demcal
