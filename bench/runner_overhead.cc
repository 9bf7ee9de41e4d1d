// Overhead per point outside the solver (issue 5: below 5 ms on a local disk): claim, cache
// lookup, store 10 scalars and provenance, write a small HDF5 series file, commit. Runs a
// 1,000-point study of a scenario that does almost nothing, inline and in the process pool's
// long-lived workers, with the default commit policy (no flush per point: durable against
// kill -9, see docs/architecture.md) and with --sync-series (fdatasync + folder fsync).
//
//   runner_overhead [--points N] [--dir PATH] [--repeat N]
// prints "overhead ms/point (<executor>, <policy>): <number>" lines, and the CPU time the
// runner process itself spent per point (the part that does not overlap across workers).
#include <sys/resource.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "db/store.h"
#include "runner/inline_executor.h"
#include "runner/job_runner.h"
#include "runner/process_pool.h"

namespace {

using namespace demcal;

// Ten scalars and one three-column series of 100 rows: a small but realistic result.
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
  getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_utime.tv_sec + u.ru_stime.tv_sec) + 1e-6 * static_cast<double>(u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}

double measure(const std::string& label, const std::filesystem::path& dir, int points, runner::Executor& executor,
               const solver::ScenarioRegistry& registry, bool sync) {
  const auto db_path = dir / (label + ".db");
  std::filesystem::remove(db_path);
  std::filesystem::remove_all(db_path.string() + ".results");
  auto store = db::Store::open(db_path.string());
  if (!store) {
    std::fprintf(stderr, "cannot open %s: %s\n", db_path.c_str(), store.error().message.c_str());
    std::exit(1);
  }
  db::StudyRow study;
  study.name = "overhead";
  study.scenario = "nothing";
  std::vector<db::NewPoint> rows;
  for (int i = 0; i < points; ++i) {
    rows.push_back({i, "{\"x\":" + std::to_string(i) + "}", "hash-" + std::to_string(i), "", ""});
  }
  if (!store->submit_study(study, rows)) std::exit(1);
  runner::RunOptions options;
  options.progress_interval_s = 1e9;
  options.sync_series = sync;
  std::ostringstream progress;
  const double cpu0 = cpu_seconds();
  const auto t0 = std::chrono::steady_clock::now();
  const auto summary = runner::run_queue(*store, executor, registry, options, progress);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (summary.done != points) {
    std::fprintf(stderr, "%s: only %lld of %d points done: %s\n", label.c_str(), static_cast<long long>(summary.done),
                 points, summary.fatal_error.c_str());
    std::exit(1);
  }
  const double cpu = cpu_seconds() - cpu0;
  const double ms = 1000.0 * seconds / points;
  std::printf("overhead ms/point (%s, %s): %.3f   (%d points in %.2f s; runner CPU %.3f ms/point)\n", label.c_str(),
              sync ? "sync-series" : "default", ms, points, seconds, 1000.0 * cpu / points);
  std::fflush(stdout);
  return ms;
}

}  // namespace

int main(int argc, char** argv) {
  int points = 1000, repeat = 1;
  std::filesystem::path dir = std::filesystem::temp_directory_path() / ("demcal_overhead_" + std::to_string(getpid()));
  for (int i = 1; i + 1 < argc; i += 2) {
    if (std::strcmp(argv[i], "--points") == 0) points = std::atoi(argv[i + 1]);
    if (std::strcmp(argv[i], "--dir") == 0) dir = argv[i + 1];
    if (std::strcmp(argv[i], "--repeat") == 0) repeat = std::atoi(argv[i + 1]);
  }
  std::filesystem::create_directories(dir);
  solver::ScenarioRegistry registry;
  registry.add({"nothing", "returns at once", "1", [] { return std::make_unique<NearlyNothing>(); }});
  std::ifstream loadavg("/proc/loadavg");
  std::string load;
  std::getline(loadavg, load);
  std::printf("load average at start: %s\n", load.c_str());
  for (int r = 0; r < repeat; ++r) {
    for (bool sync : {false, true}) {
      runner::InlineExecutor inline_executor(registry);
      measure("inline", dir, points, inline_executor, registry, sync);
      runner::ProcessPool pool1(registry, 1);
      measure("process-pool-1", dir, points, pool1, registry, sync);
      runner::ProcessPool pool2(registry, 2);
      measure("process-pool-2", dir, points, pool2, registry, sync);
    }
  }
  std::filesystem::remove_all(dir);
  return 0;
}
