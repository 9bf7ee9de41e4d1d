// Runner throughput on a sweep of quick points (issue 7): the same study run by the built
// demcal with --jobs 1 and 2, and under mpirun with 1 and 2 worker ranks (-np 2 and 3), each
// into a fresh database, one solver thread per point. Prints points/s, the speed-up against
// --jobs 1 and the CPU seconds per point of all processes (a figure that stays fair when other
// work loads the machine, unlike wall time).
//
//   runner_throughput [--points N] [--dir PATH] [--no-mpi]
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

namespace {

namespace fs = std::filesystem;

double children_cpu_seconds() {
  rusage u{};
  ::getrusage(RUSAGE_CHILDREN, &u);
  return static_cast<double>(u.ru_utime.tv_sec + u.ru_stime.tv_sec) +
         1e-6 * static_cast<double>(u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}

int sh(const std::string& command) {
  const int status = std::system(command.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

}  // namespace

int main(int argc, char** argv) {
  int points = 8;
  bool mpi = std::strlen(DEMCAL_MPIEXEC) > 0;
  fs::path dir = fs::temp_directory_path() / ("demcal_throughput_" + std::to_string(::getpid()));
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--points") == 0 && i + 1 < argc) points = std::atoi(argv[++i]);
    else if (std::strcmp(argv[i], "--dir") == 0 && i + 1 < argc) dir = argv[++i];
    else if (std::strcmp(argv[i], "--no-mpi") == 0) mpi = false;
  }
  fs::create_directories(dir);
  // Quick tensile points on a 6 mm specimen (about a second each), all different.
  std::string grid;
  for (int i = 0; i < points; ++i) grid += (i ? ", " : "") + std::string("\"") + std::to_string(40 + i) + " GPa\"";
  const fs::path study = dir / "sweep.json";
  std::ofstream(study) << R"({ "name": "throughput", "scenario": "tensile", "preset": "quick",
    "parameters": { "workpiece_length": "6 mm" }, "sweep": { "grid": { "rod_modulus": [)" << grid << "] } } }\n";

  const std::string bin = DEMCAL_BINARY;
  const std::string mpirun = std::string("OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 "
                                         "OMPI_MCA_btl_vader_single_copy_mechanism=none ") +
                             DEMCAL_MPIEXEC + " --oversubscribe";
  struct Config {
    std::string label, command;
  };
  std::vector<Config> configs = {{"local --jobs 1", bin + " run --jobs 1 --threads 1"},
                                 {"local --jobs 2", bin + " run --jobs 2 --threads 1"}};
  if (mpi) {
    configs.push_back({"mpi, 1 worker rank (-np 2)", mpirun + " -np 2 " + bin + " run --mpi --threads 1"});
    configs.push_back({"mpi, 2 worker ranks (-np 3)", mpirun + " -np 3 " + bin + " run --mpi --threads 1"});
  }
  double base = 0;
  for (const auto& c : configs) {
    const fs::path db = dir / "throughput.db";
    fs::remove(db);
    fs::remove_all(db.string() + ".results");
    if (sh(bin + " submit " + study.string() + " --db " + db.string() + " > /dev/null") != 0) return 1;
    const double cpu0 = children_cpu_seconds();
    const auto t0 = std::chrono::steady_clock::now();
    if (sh(c.command + " --db " + db.string() + " > /dev/null 2>&1") != 0) {
      std::fprintf(stderr, "%s: the run failed\n", c.label.c_str());
      return 1;
    }
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const double cpu = children_cpu_seconds() - cpu0;
    const double rate = points / wall;
    if (base == 0) base = rate;
    std::printf("%-28s %d points in %6.2f s: %.3f points/s, speed-up %.2f, cpu %.2f s/point\n", c.label.c_str(), points,
                wall, rate, rate / base, cpu / points);
    std::fflush(stdout);
  }
  fs::remove_all(dir);
  return 0;
}
