// demcal run [--jobs N] [--study ID]   and   demcal work (the same, then waits for more)
#include <unistd.h>

#include <iostream>
#include <nlohmann/json.hpp>
#include <thread>

#include "runner/cli.h"
#include "runner/command_support.h"
#include "runner/commands/commands.h"
#include "runner/job_runner.h"
#include "runner/process_pool.h"

namespace demcal::runner {
namespace {

struct RunCommandOptions {
  std::string db, format;
  int jobs = 0;
  std::int64_t study = 0;
  double timeout_s = 0;
  bool no_cache = false;
  int threads = 1;
  double checkpoint_interval_s = 300.0;
  bool sync_series = false;
};

int run_run(const RunCommandOptions& o, bool keep_waiting) {
  auto store = open_store_or_report(resolve_db_path(o.db), /*must_exist=*/!keep_waiting);
  if (!store) return kExitUsage;
  const int cores = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  const int threads = std::max(1, o.threads);
  // Never oversubscribe: jobs x threads per point stays within the cores.
  const int jobs = o.jobs > 0 ? o.jobs : std::max(1, cores / threads);
  RunOptions options;
  if (o.study > 0) options.study_id = o.study;
  options.keep_waiting = keep_waiting;
  options.use_cache = !o.no_cache;
  options.timeout_s = o.timeout_s;
  options.threads_per_point = threads;
  options.checkpoint_interval_s = o.checkpoint_interval_s;
  options.sync_series = o.sync_series;
  options.progress_bar = ::isatty(STDERR_FILENO) != 0;
  if (o.study > 0) {
    if (auto s = store->study(o.study); !s) {
      std::cerr << "demcal: " << s.error().message << "\n";
      return kExitUsage;
    }
  }
  install_stop_handlers();
  ProcessPool pool(solver::ScenarioRegistry::builtin(), jobs);
  const RunSummary summary = run_queue(*store, pool, solver::ScenarioRegistry::builtin(), options, std::cerr);
  if (o.format == "json") {
    std::cout << nlohmann::json{{"done", summary.done}, {"failed", summary.failed}, {"cached", summary.cached}}.dump()
              << "\n";
  } else {
    std::cout << "done " << summary.done << ", failed " << summary.failed << ", cached " << summary.cached
              << (summary.interrupted ? " (interrupted; 'demcal run' resumes)" : "") << "\n";
  }
  if (!summary.fatal_error.empty()) {
    std::cerr << "demcal: stopped: " << summary.fatal_error
              << "\n  (running points were put back in the queue; finished results are kept)\n";
    return kExitPointsFailed;
  }
  return summary.failed > 0 ? kExitPointsFailed : kExitOk;
}

std::shared_ptr<RunCommandOptions> add_run_options(CLI::App& sub) {
  auto o = std::make_shared<RunCommandOptions>();
  add_db_option(sub, &o->db);
  sub.add_option("--jobs,-j", o->jobs, "points run at once (default: cores / --threads)");
  sub.add_option("--study", o->study, "only this study's points");
  sub.add_option("--timeout", o->timeout_s, "wall-clock limit per point in seconds (0: none)");
  sub.add_option("--threads", o->threads, "solver threads per point (default 1)");
  sub.add_flag("--no-cache", o->no_cache, "run points even when the same configuration is already done");
  sub.add_option("--checkpoint-interval", o->checkpoint_interval_s,
                 "seconds of wall time between checkpoints of a long point (default 300)")
      ->check(CLI::PositiveNumber);
  sub.add_flag("--sync-series", o->sync_series,
               "flush each series file to disk before its row is committed (power-loss safe; slower)");
  add_format_option(sub, &o->format, {"table", "json"});
  return o;
}

}  // namespace

void add_run_command(CLI::App& sub, CommandResult& result) {
  auto o = add_run_options(sub);
  sub.footer("Runs queued points until the queue (of --study) is empty and no point of it is still\n"
             "leased to a live worker, then exits. Ctrl-C: finish running points and stop; twice: stop now\n"
             "and put them back. Exit 1 when points failed.\nExample:\n  demcal run --jobs 2 --study 1");
  sub.callback([o, &result] { result.exit_status = run_run(*o, false); });
}

void add_work_command(CLI::App& sub, CommandResult& result) {
  auto o = add_run_options(sub);
  sub.footer("Like run, but keeps waiting for new submissions until stopped (Ctrl-C or SIGTERM).\n"
             "Example:\n  demcal work --db /data/studies.db --jobs 16");
  sub.callback([o, &result] { result.exit_status = run_run(*o, true); });
}

}  // namespace demcal::runner
