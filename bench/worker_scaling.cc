// 2 workers on 2 cores against 1 (issue 5: at least 1.8x faster on a sweep of quick points).
// Runs the same sweep of quick tensile points (rod_modulus varied, cache off) through
// run_queue and the process pool with 1 and with 2 workers, alternating, `--repeat` times,
// and prints wall time, the workers' CPU time and the load average before each run, so a
// figure taken on a shared machine can be judged.
//
//   worker_scaling [--points N] [--repeat N] [--dir PATH]
#include <sys/resource.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "db/store.h"
#include "runner/job_runner.h"
#include "runner/process_pool.h"
#include "solver/scenarios/scenario_registry.h"

namespace {

using namespace demcal;

double children_cpu_seconds() {
  rusage u{};
  getrusage(RUSAGE_CHILDREN, &u);
  return static_cast<double>(u.ru_utime.tv_sec + u.ru_stime.tv_sec) +
         1e-6 * static_cast<double>(u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}

std::string load_average() {
  std::ifstream in("/proc/loadavg");
  std::string text;
  std::getline(in, text);
  return text;
}

// Wall seconds for the sweep with `workers` workers.
double run_sweep(const std::filesystem::path& dir, int points, int workers, double* cpu_s) {
  const auto db_path = dir / ("scaling-" + std::to_string(workers) + ".db");
  std::filesystem::remove(db_path);
  std::filesystem::remove(db_path.string() + "-wal");
  std::filesystem::remove(db_path.string() + "-shm");
  std::filesystem::remove_all(db_path.string() + ".results");
  auto store = db::Store::open(db_path.string());
  if (!store) std::exit(1);
  const auto& registry = solver::ScenarioRegistry::builtin();
  auto scenario = registry.find("tensile")->factory();
  db::StudyRow study;
  study.name = "scaling";
  study.scenario = "tensile";
  std::vector<db::NewPoint> rows;
  for (int i = 0; i < points; ++i) {
    auto resolved = solver::resolve_parameters(*scenario, "quick", {{"rod_modulus", 40e9 + 2e9 * i}});
    std::ostringstream json;
    json.precision(17);
    json << "{";
    bool first = true;
    for (const auto& [name, value] : resolved.value()) {
      json << (first ? "" : ",") << "\"" << name << "\":";
      if (const auto* d = std::get_if<double>(&value)) json << *d;
      else json << "\"" << std::get<std::string>(value) << "\"";
      first = false;
    }
    json << "}";
    rows.push_back({i, json.str(), "scaling-" + std::to_string(i), "tensile", ""});
  }
  if (!store->submit_study(study, rows)) std::exit(1);
  runner::RunOptions options;
  options.use_cache = false;
  options.progress_interval_s = 1e9;
  std::ostringstream progress;
  const double cpu0 = children_cpu_seconds();
  const auto t0 = std::chrono::steady_clock::now();
  runner::RunSummary summary;
  {
    runner::ProcessPool pool(registry, workers);  // its workers are reaped at the end of the scope
    summary = runner::run_queue(*store, pool, registry, options, progress);
  }
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (summary.done != points) {
    std::fprintf(stderr, "only %lld of %d points done: %s\n%s", static_cast<long long>(summary.done), points,
                 summary.fatal_error.c_str(), progress.str().c_str());
    std::exit(1);
  }
  *cpu_s = children_cpu_seconds() - cpu0;
  return wall;
}

}  // namespace

int main(int argc, char** argv) {
  int points = 8, repeat = 3;
  std::filesystem::path dir = std::filesystem::temp_directory_path() / ("demcal_scaling_" + std::to_string(getpid()));
  for (int i = 1; i + 1 < argc; i += 2) {
    if (std::strcmp(argv[i], "--points") == 0) points = std::atoi(argv[i + 1]);
    if (std::strcmp(argv[i], "--repeat") == 0) repeat = std::atoi(argv[i + 1]);
    if (std::strcmp(argv[i], "--dir") == 0) dir = argv[i + 1];
  }
  std::filesystem::create_directories(dir);
  std::printf("sweep: %d quick tensile points; cores online: %ld\n", points, sysconf(_SC_NPROCESSORS_ONLN));
  double best1 = 1e300, best2 = 1e300;
  for (int r = 0; r < repeat; ++r) {
    for (int workers : {1, 2}) {
      const std::string load = load_average();
      double cpu = 0;
      const double wall = run_sweep(dir, points, workers, &cpu);
      std::printf("repeat %d, %d worker(s): wall %.2f s, worker CPU %.2f s (load average before: %s)\n", r + 1,
                  workers, wall, cpu, load.c_str());
      std::fflush(stdout);
      (workers == 1 ? best1 : best2) = std::min(workers == 1 ? best1 : best2, wall);
    }
  }
  std::printf("speedup 2 workers vs 1 (best of %d each): %.2fx\n", repeat, best1 / best2);
  std::filesystem::remove_all(dir);
  return 0;
}
