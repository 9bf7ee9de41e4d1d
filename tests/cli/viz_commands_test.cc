// Issue 8 end to end on the built binary: a cutting study with snapshots runs, its point's
// XDMF file resolves against the HDF5 file (tests/viz/check_xdmf.py, h5py: what ParaView's
// Xdmf3 reader needs), `export --vtk` writes the frames, `plot` draws series and study plots
// with gnuplot, `report` writes a page that headless chromium loads without script errors
// (tests/viz/check_report.py), and the snapshot option stays out of the result cache's key.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "cli/cli_test_support.h"

namespace demcal {
namespace {

namespace fs = std::filesystem;
using testing::run_demcal;

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

testing::CommandOutput run_script(const std::string& script, const std::string& args) {
  // Debian's python3 (python3-h5py is a Debian package), not whatever python3 is first on PATH.
  const std::string command = "/usr/bin/python3 " + std::string(DEMCAL_SOURCE_DIR) + "/tests/viz/" + script + " " + args + " 2>&1";
  testing::CommandOutput result;
  FILE* pipe = popen(command.c_str(), "r");
  char buffer[4096];
  std::size_t n = 0;
  while ((n = fread(buffer, 1, sizeof buffer, pipe)) > 0) result.output.append(buffer, n);
  const int status = pclose(pipe);
  result.exit_status = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return result;
}

class VizCommands : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() / ("demcal_viz_" + std::to_string(::getpid()) + "_" + info->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    db_ = (dir_ / "viz.db").string();
  }
  void TearDown() override {
    if (!HasFailure()) fs::remove_all(dir_);
  }
  std::string write_study(const std::string& name, const std::string& extra) {
    const fs::path path = dir_ / (name + ".json");
    std::ofstream(path) << R"({"name": ")" << name << R"(", "scenario": "cutting", "preset": "quick",)"
                        << R"( "sweep": {"grid": {"depth_of_cut": ["0.1 mm", "0.2 mm"]}})" << extra << "}";
    return path.string();
  }
  std::string demcal(const std::string& args) { return args + " --db " + db_; }
  fs::path dir_;
  std::string db_;
};

TEST_F(VizCommands, CuttingPointWithSnapshotsOpensAsAnXdmfTimeSeriesAndExportsVtk) {
  auto submit = run_demcal(demcal("submit " + write_study("cut-snap", R"(, "snapshots": {"frames": 5})")));
  ASSERT_EQ(submit.exit_status, 0) << submit.output;
  auto run = run_demcal(demcal("run"));
  ASSERT_EQ(run.exit_status, 0) << run.output;
  const fs::path h5 = fs::path(db_ + ".results") / "study-1" / "point-1.h5";
  const fs::path xdmf = fs::path(h5).replace_extension(".xdmf");
  ASSERT_TRUE(fs::exists(h5)) << run.output;
  ASSERT_TRUE(fs::exists(xdmf));
  auto check = run_script("check_xdmf.py", xdmf.string() + " --min-frames 5 --grids particles,rods");
  EXPECT_EQ(check.exit_status, 0) << check.output;
  EXPECT_NE(check.output.find("5 frames"), std::string::npos) << check.output;

  // The series are still there beside the snapshots, and `show` does not list the snapshots.
  auto show = run_demcal(demcal("show 1"));
  EXPECT_EQ(show.exit_status, 0) << show.output;
  EXPECT_EQ(show.output.find("snapshots\n"), std::string::npos) << show.output;

  auto vtk = run_demcal(demcal("export 1 --vtk " + (dir_ / "vtk").string()));
  ASSERT_EQ(vtk.exit_status, 0) << vtk.output;
  EXPECT_NE(vtk.output.find("for 5 frames"), std::string::npos) << vtk.output;
  for (const char* f : {"particles_000000.vtk", "rods_000004.vtk", "snapshots.pvd"}) {
    EXPECT_TRUE(fs::exists(dir_ / "vtk" / f)) << f;
  }
  EXPECT_EQ(slurp(dir_ / "vtk" / "particles_000002.vtk").rfind("# vtk DataFile Version 3.0\n", 0), 0u);
  EXPECT_NE(slurp(dir_ / "vtk" / "snapshots.pvd").find("file=\"rods_000003.vtk\""), std::string::npos);
}

TEST_F(VizCommands, SnapshotsAreNoPartOfTheCacheKeyButACachedPointWithoutThemIsRunAgain) {
  ASSERT_EQ(run_demcal(demcal("submit " + write_study("plain", ""))).exit_status, 0);
  auto first = run_demcal(demcal("run"));
  ASSERT_EQ(first.exit_status, 0) << first.output;
  EXPECT_FALSE(fs::exists(fs::path(db_ + ".results") / "study-1" / "point-1.xdmf"));  // off: no snapshots

  // The same points with snapshots: the cached originals have none, so they run again ...
  ASSERT_EQ(run_demcal(demcal("submit " + write_study("snap", R"(, "snapshots": {"every": 400})"))).exit_status, 0);
  ASSERT_EQ(run_demcal(demcal("run")).exit_status, 0);
  auto points = run_demcal(demcal("query \"SELECT id, cached_from, snapshots, config_hash FROM points ORDER BY id\" --format json"));
  const auto rows = nlohmann::json::parse(points.output);
  ASSERT_EQ(rows.size(), 4u) << points.output;
  EXPECT_TRUE(rows[2]["cached_from"].is_null()) << points.output;
  EXPECT_EQ(rows[2]["snapshots"], "every=400");
  EXPECT_EQ(rows[2]["config_hash"], rows[0]["config_hash"]) << "snapshots must not change the config hash";
  EXPECT_TRUE(fs::exists(fs::path(db_ + ".results") / "study-2" / "point-3.xdmf"));
  // ... with the same results (snapshots do not change the run).
  auto a = nlohmann::json::parse(run_demcal(demcal("results 1 --format json")).output);
  auto b = nlohmann::json::parse(run_demcal(demcal("results 2 --format json")).output);
  ASSERT_EQ(a.size(), 2u);
  ASSERT_EQ(b.size(), 2u);
  EXPECT_EQ(a[0]["cutting_force"], b[0]["cutting_force"]);

  // A third submission with the same schedule, and one without snapshots, come from the cache.
  ASSERT_EQ(run_demcal(demcal("submit " + write_study("snap-again", R"(, "snapshots": {"every": 400})"))).exit_status, 0);
  ASSERT_EQ(run_demcal(demcal("submit " + write_study("plain-again", ""))).exit_status, 0);
  ASSERT_EQ(run_demcal(demcal("run")).exit_status, 0);
  auto cached = nlohmann::json::parse(
      run_demcal(demcal("query \"SELECT id, cached_from FROM points WHERE id > 4 ORDER BY id\" --format json")).output);
  ASSERT_EQ(cached.size(), 4u);
  EXPECT_EQ(cached[0]["cached_from"], 3);
  EXPECT_EQ(cached[1]["cached_from"], 4);
  EXPECT_EQ(cached[2]["cached_from"], 1);
  EXPECT_EQ(cached[3]["cached_from"], 2);
}

TEST_F(VizCommands, BadSnapshotOptionsAreRefusedNamingTheField) {
  auto both = run_demcal(demcal("submit " + write_study("bad", R"(, "snapshots": {"every": 10, "frames": 4})")));
  EXPECT_EQ(both.exit_status, 2);
  EXPECT_NE(both.output.find("snapshots"), std::string::npos) << both.output;
  auto one = run_demcal(demcal("submit " + write_study("bad1", R"(, "snapshots": {"frames": 1})")));
  EXPECT_EQ(one.exit_status, 2);
  EXPECT_NE(one.output.find("snapshots.frames"), std::string::npos) << one.output;
  auto status = run_demcal(demcal("status"));
  EXPECT_EQ(status.output.find("bad"), std::string::npos) << "a refused study leaves the database untouched";
}

TEST_F(VizCommands, PlotsAndTheReportPageLoadInChromium) {
  ASSERT_EQ(run_demcal(demcal("submit " + write_study("cut", ""))).exit_status, 0);
  ASSERT_EQ(run_demcal(demcal("run")).exit_status, 0);
  auto show = run_demcal(demcal("show 1 --format json"));
  auto series_plot = run_demcal(demcal("plot 1 --series forces -o " + (dir_ / "force.svg").string()));
  ASSERT_EQ(series_plot.exit_status, 0) << series_plot.output << show.output;
  const std::string svg = slurp(dir_ / "force.svg");
  EXPECT_NE(svg.find("<svg"), std::string::npos);
  // Against the tool's travel (against time it would be a straight line), in engineering
  // units, with the window the scalar results average marked.
  EXPECT_NE(svg.find("tool_travel [mm]"), std::string::npos) << "the x axis carries its unit";
  EXPECT_NE(svg.find("cutting_force, passive_force [N/mm]"), std::string::npos) << "one axis per unit, with it";
  EXPECT_EQ(svg.find("time [s]"), std::string::npos) << "no panel of travel against time";
  EXPECT_NE(svg.find("steady window"), std::string::npos);
  auto study_plot = run_demcal(demcal("plot 1 --x depth_of_cut --y cutting_force --color rake_angle -o " +
                                      (dir_ / "sweep.png").string()));
  ASSERT_EQ(study_plot.exit_status, 0) << study_plot.output;
  EXPECT_EQ(slurp(dir_ / "sweep.png").substr(1, 3), "PNG");
  auto unknown = run_demcal(demcal("plot 1 --x depth_of_cut --y no_such_result"));
  EXPECT_EQ(unknown.exit_status, 2);
  EXPECT_NE(unknown.output.find("cutting_force"), std::string::npos) << "names the known results: " << unknown.output;

  auto report = run_demcal(demcal("report 1 -o " + (dir_ / "report.html").string()));
  ASSERT_EQ(report.exit_status, 0) << report.output;
  const std::string page = slurp(dir_ / "report.html");
  // Self-contained: nothing to fetch (SVG's xmlns URIs are names, not fetches).
  for (const char* fetch : {"src=", "<link", "href=\"http", "@import", "url(http"}) {
    EXPECT_EQ(page.find(fetch), std::string::npos) << fetch;
  }
  // Sorted by the depth column descending-first would be a different order; sort by column 3
  // (the first varying parameter) and check the browser's order.
  auto check = run_script("check_report.py", (dir_ / "report.html").string() + " --rows 2 --min-svgs 2 --sort 3");
  EXPECT_EQ(check.exit_status, 0) << check.output;
}

TEST_F(VizCommands, TheHelpExamplesOfPlotAndExportRunAsWritten) {
  // Every example line of `plot --help` and `export --help` that needs only a study and a point
  // (not a calibration or snapshots) runs against a real cutting study, with its id taken as 1
  // and its output written here: a help that names a series or result that does not exist fails.
  ASSERT_EQ(run_demcal(demcal("submit " + write_study("cut", ""))).exit_status, 0);
  ASSERT_EQ(run_demcal(demcal("run")).exit_status, 0);
  int ran = 0;
  for (const char* command : {"plot", "export"}) {
    const std::string help = run_demcal(std::string(command) + " --help").output;
    std::istringstream lines(help);
    for (std::string line; std::getline(lines, line);) {
      const std::string prefix = std::string("  demcal ") + command + " ";
      if (line.rfind(prefix, 0) != 0 || line.find("calibration") != std::string::npos ||
          line.find("--vtk") != std::string::npos) {
        continue;
      }
      std::istringstream words(line.substr(std::string("  demcal ").size()));
      std::string args, word, previous;
      for (int k = 0; words >> word; ++k) {
        if (k == 1) word = "1";  // the study or point id
        if (previous == "-o" || previous == ">") word = (dir_ / word).string();
        args += (args.empty() ? "" : " ") + word;
        previous = word == "-o" || word == ">" ? word : "";
      }
      const auto r = run_demcal(demcal(args));
      EXPECT_EQ(r.exit_status, 0) << line << "\n" << r.output;
      ++ran;
    }
  }
  EXPECT_GE(ran, 3) << "plot's two and export's one example";
}

}  // namespace
}  // namespace demcal
