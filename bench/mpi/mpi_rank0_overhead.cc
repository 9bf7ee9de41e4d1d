// The cost of one point at MPI rank 0 (issue 7): hand out the job, receive the result, write
// its series file, commit its row. The workers run a scenario that returns at once (ten
// scalars and a 3 x 100 series, like bench/runner_overhead), so rank 0's time per point is all
// that is left. docs/scaling.md turns the figure into how many workers one rank 0 can feed.
//
//   mpirun -np 3 mpi_rank0_overhead [--points N] [--dir PATH]
// prints, on rank 0, lines "rank-0 ...: <number>".
#include <sys/resource.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <sstream>
#include <string>

#include "db/store.h"
#include "runner/inline_executor.h"
#include "runner/job_runner.h"
#include "runner/mpi_backend.h"

namespace {

using namespace demcal;

class NearlyNothing final : public solver::Scenario {
 public:
  NearlyNothing() { specs_ = {{"x", "", solver::ParamKind::kReal, 0, -1e9, 1e9, {}, "input"}}; }
  const std::vector<solver::ParamSpec>& parameters() const override { return specs_; }
  const std::map<std::string, solver::ParameterSet>& presets() const override { return presets_; }
  const std::vector<std::pair<std::string, std::string>>& results() const override { return results_; }
  std::optional<solver::ScenarioError> check(const solver::ParameterSet&) const override { return std::nullopt; }
  solver::ScenarioResult run(const solver::ParameterSet& p, const solver::RunContext&) const override {
    const double x = std::get<double>(p.at("x"));
    solver::ScenarioOutput out;
    for (int i = 0; i < 10; ++i) out.scalars.push_back({"r" + std::to_string(i), x * i, "J"});
    std::vector<double> t(100), a(100), b(100);
    for (int i = 0; i < 100; ++i) t[i] = i * 1e-6, a[i] = x * i, b[i] = -x * i;
    out.series.push_back({"force", {"time", "fx", "fz"}, {"s", "N", "N"}, {t, a, b}});
    out.provenance.stop_reason = "end_time";
    return out;
  }

 private:
  std::vector<solver::ParamSpec> specs_;
  std::map<std::string, solver::ParameterSet> presets_;
  std::vector<std::pair<std::string, std::string>> results_;
};

double cpu_seconds() {
  rusage u{};
  ::getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_utime.tv_sec + u.ru_stime.tv_sec) +
         1e-6 * static_cast<double>(u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}

db::Store fresh_store(const std::filesystem::path& path, int points) {
  std::filesystem::remove(path);
  std::filesystem::remove_all(path.string() + ".results");
  auto store = db::Store::open(path.string());
  if (!store) {
    std::fprintf(stderr, "cannot open %s: %s\n", path.c_str(), store.error().message.c_str());
    std::exit(1);
  }
  db::StudyRow study;
  study.name = "rank0-overhead";
  study.scenario = "nothing";
  std::vector<db::NewPoint> rows;
  for (int i = 0; i < points; ++i) rows.push_back({i, "{\"x\":" + std::to_string(i) + "}", "hash-" + std::to_string(i), "", ""});
  if (!store->submit_study(study, rows)) std::exit(1);
  return std::move(store).value();
}

void measure(const char* label, db::Store& store, runner::Executor& executor, const solver::ScenarioRegistry& registry,
             int points) {
  runner::RunOptions options;
  options.progress_interval_s = 1e9;
  std::ostringstream progress;
  const double cpu0 = cpu_seconds();
  const auto t0 = std::chrono::steady_clock::now();
  const auto summary = runner::run_queue(store, executor, registry, options, progress);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const double cpu = cpu_seconds() - cpu0;
  if (summary.done != points) {
    std::fprintf(stderr, "%s: only %lld of %d points done: %s\n%s", label, static_cast<long long>(summary.done), points,
                 summary.fatal_error.c_str(), progress.str().c_str());
    std::exit(1);
  }
  std::printf("rank-0 %s: wall %.3f ms/point, rank-0 cpu %.3f ms/point (%d points in %.2f s, %.0f points/s)\n", label,
              1000 * wall / points, 1000 * cpu / points, points, wall, points / wall);
}

}  // namespace

int main(int argc, char** argv) {
  int points = 2000;
  std::filesystem::path dir = std::filesystem::temp_directory_path() / ("demcal_rank0_" + std::to_string(getpid()));
  for (int i = 1; i + 1 < argc; i += 2) {
    if (std::strcmp(argv[i], "--points") == 0) points = std::atoi(argv[i + 1]);
    if (std::strcmp(argv[i], "--dir") == 0) dir = argv[i + 1];
  }
  solver::ScenarioRegistry registry;
  registry.add({"nothing", "returns at once", "1", [] { return std::make_unique<NearlyNothing>(); }});
  runner::MpiSettings settings;
  settings.jobs = 1;
  settings.threads = 1;
  return runner::run_with_mpi(settings, registry, [&](runner::MpiCluster& cluster) {
    std::filesystem::create_directories(dir);
    {
      // The same points stored without MPI, run in rank 0 itself: the store's share alone.
      db::Store store = fresh_store(dir / "inline.db", points);
      runner::InlineExecutor inline_executor(registry);
      measure("inline (no MPI: claim, series file, commit)", store, inline_executor, registry, points);
    }
    db::Store store = fresh_store(dir / "mpi.db", points);
    runner::Executor& executor = cluster.executor(points);
    const std::string label = "mpi, " + std::to_string(cluster.worker_ranks()) + " worker rank(s)";
    measure(label.c_str(), store, executor, registry, points);
    std::filesystem::remove_all(dir);
    return 0;
  }, std::cerr);
}
