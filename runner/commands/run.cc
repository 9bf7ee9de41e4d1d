// demcal run [--jobs N] [--threads N] [--study ID] [--mpi]   and   demcal work (the same, then waits for more)
#include <unistd.h>

#include <functional>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>

#include "runner/command_support.h"
#include "runner/commands/commands.h"
#include "runner/exit_status.h"
#include "runner/job_runner.h"
#include "runner/mpi_backend.h"
#include "runner/parallelism.h"
#include "runner/process_pool.h"

namespace demcal::runner {
namespace {

struct RunCommandOptions {
  std::string db, format;
  int jobs = 0;
  std::int64_t study = 0;
  double timeout_s = 0;
  bool no_cache = false;
  int threads = 0;      // 0: chosen with --jobs (runner/parallelism.h)
  bool mpi = false;     // rank 0 keeps the database, the other MPI ranks run the points
  double mpi_timeout_s = 60.0;
  double checkpoint_interval_s = 300.0;
  bool sync_series = false;
  std::string balance = "work";  // how a point's threads deal their rows: work | measured
};

void print_summary(const RunCommandOptions& o, const RunSummary& summary) {
  if (o.format == "json") {
    std::cout << nlohmann::json{{"done", summary.done}, {"failed", summary.failed}, {"cached", summary.cached}}.dump()
              << "\n";
  } else {
    std::cout << "done " << summary.done << ", failed " << summary.failed << ", cached " << summary.cached
              << (summary.interrupted ? " (interrupted; 'demcal run' resumes)" : "") << "\n";
  }
}

// The points waiting (of --study, else all): what the default split of cores looks at.
std::int64_t waiting_points(db::Store& store, const RunCommandOptions& o) {
  auto counts = store.counts(o.study > 0 ? std::optional<std::int64_t>(o.study) : std::nullopt);
  return counts ? counts->queued : 0;
}

// The part of run/work that owns the database: the same with a local pool and on MPI rank 0.
// `make_executor` gets the points waiting and returns where they run.
int run_queue_command(const RunCommandOptions& o, bool keep_waiting,
                      const std::function<Executor&(db::Store&, RunOptions&)>& make_executor) {
  auto store = open_store_or_report(resolve_db_path(o.db), /*must_exist=*/!keep_waiting);
  if (!store) return kExitUsage;
  RunOptions options;
  if (o.study > 0) options.study_id = o.study;
  options.keep_waiting = keep_waiting;
  options.use_cache = !o.no_cache;
  options.timeout_s = o.timeout_s;
  options.checkpoint_interval_s = o.checkpoint_interval_s;
  options.sync_series = o.sync_series;
  options.row_balance = o.balance == "measured" ? solver::RowBalance::kMeasured : solver::RowBalance::kWork;
  options.progress_bar = ::isatty(STDERR_FILENO) != 0;
  if (o.study > 0) {
    if (auto s = store->study(o.study); !s) {
      std::cerr << "demcal: " << s.error().message << "\n";
      return kExitUsage;
    }
  }
  install_stop_handlers();
  Executor& executor = make_executor(*store, options);
  const RunSummary summary = run_queue(*store, executor, solver::ScenarioRegistry::builtin(), options, std::cerr);
  print_summary(o, summary);
  if (!summary.fatal_error.empty()) {
    std::cerr << "demcal: stopped: " << summary.fatal_error
              << "\n  (running points were put back in the queue; finished results are kept)\n";
    return kExitPointsFailed;
  }
  return summary.failed > 0 ? kExitPointsFailed : kExitOk;
}

int run_run(const RunCommandOptions& o, bool keep_waiting) {
  if (o.jobs < 0 || o.threads < 0) {
    std::cerr << "demcal: --jobs and --threads must be positive (or left out to be chosen)\n";
    return kExitUsage;
  }
  if (o.mpi) {
    if (!(o.mpi_timeout_s > 0)) {
      std::cerr << "demcal: --mpi-timeout = " << o.mpi_timeout_s << ": must be a positive number of seconds\n";
      return kExitUsage;
    }
    MpiSettings settings;
    settings.timeout_s = o.mpi_timeout_s;
    settings.jobs = o.jobs;
    settings.threads = o.threads;
    return run_with_mpi(settings, solver::ScenarioRegistry::builtin(), [&](MpiCluster& cluster) {
      return run_queue_command(o, keep_waiting, [&](db::Store& store, RunOptions&) -> Executor& {
        Executor& executor = cluster.executor(waiting_points(store, o));
        std::cerr << "mpi: " << cluster.worker_ranks() << " worker rank(s)\n" << cluster.describe() << std::flush;
        return executor;
      });
    }, std::cerr);
  }
  std::unique_ptr<ProcessPool> pool;
  return run_queue_command(o, keep_waiting, [&](db::Store& store, RunOptions& options) -> Executor& {
    // Never oversubscribe: jobs x threads per point stays within the cores.
    const Split split = choose_split(available_cores(), waiting_points(store, o), o.jobs, o.threads);
    if (!split.note.empty()) std::cerr << "note: " << split.note << "\n";
    options.threads_per_point = split.threads;
    pool = std::make_unique<ProcessPool>(solver::ScenarioRegistry::builtin(), split.jobs);
    return *pool;
  });
}

std::shared_ptr<RunCommandOptions> add_run_options(CLI::App& sub) {
  auto o = std::make_shared<RunCommandOptions>();
  add_db_option(sub, &o->db);
  sub.add_option("--jobs,-j", o->jobs, "points run at once (with --mpi: per worker rank; default: chosen, see --threads)");
  sub.add_option("--study", o->study, "only this study's points");
  sub.add_option("--timeout", o->timeout_s, "wall-clock limit per point in seconds (0: none)");
  sub.add_option("--threads", o->threads,
                 "solver threads per point (default: 1 while points outnumber cores, else the cores shared "
                 "among the points; jobs x threads never exceeds the cores)");
  sub.add_option("--balance", o->balance,
                 "how a point's threads share its particles: 'work' (default: by the work model, results "
                 "bit-identical run to run) or 'measured' (by each thread's measured busy time: faster with "
                 "several threads per point, results reproducible to round-off only)")
      ->check(CLI::IsMember({"work", "measured"}));
  sub.add_flag("--mpi", o->mpi, "run under mpirun/srun: rank 0 keeps the database, the other ranks run points");
  sub.add_option("--mpi-timeout", o->mpi_timeout_s,
                 "with --mpi: seconds of silence after which a worker rank is taken as lost (default 60)");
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
             "and put them back. Exit 1 when points failed.\nExamples:\n  demcal run --jobs 2 --study 1\n"
             "  mpirun -np 9 demcal run --mpi --study 1   (8 worker ranks; see docs/scaling.md)");
  sub.callback([o, &result] { result.exit_status = run_run(*o, false); });
}

void add_work_command(CLI::App& sub, CommandResult& result) {
  auto o = add_run_options(sub);
  sub.footer("Like run, but keeps waiting for new submissions until stopped (Ctrl-C or SIGTERM).\n"
             "Example:\n  demcal work --db /data/studies.db --jobs 16");
  sub.callback([o, &result] { result.exit_status = run_run(*o, true); });
}

}  // namespace demcal::runner
