#include "runner/parallelism.h"

#include <sched.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <thread>

namespace demcal::runner {
namespace {

// cgroup v2 "cpu.max": "<quota> <period>" in microseconds, or "max <period>" for no limit.
// 0 when there is no readable limit.
int cgroup_quota_cores() {
  std::ifstream in("/sys/fs/cgroup/cpu.max");
  std::string quota;
  double period = 0;
  if (!(in >> quota >> period) || quota == "max" || period <= 0) return 0;
  try {
    const double q = std::stod(quota);
    return q > 0 ? std::max(1, static_cast<int>(std::ceil(q / period))) : 0;
  } catch (...) {
    return 0;
  }
}

}  // namespace

int available_cores() {
  int cores = 0;
  cpu_set_t set;
  CPU_ZERO(&set);
  if (::sched_getaffinity(0, sizeof set, &set) == 0) cores = CPU_COUNT(&set);
  if (cores <= 0) cores = static_cast<int>(std::thread::hardware_concurrency());
  if (const int quota = cgroup_quota_cores(); quota > 0) cores = std::min(cores, quota);
  return std::max(1, cores);
}

Split choose_split(int cores, std::int64_t points, int jobs, int threads) {
  cores = std::max(1, cores);
  jobs = std::max(0, jobs);
  threads = std::max(0, threads);
  Split s;
  if (jobs == 0 && threads == 0) {
    if (points <= 0 || points >= cores) {
      s.jobs = cores;
      s.threads = 1;
    } else {
      s.jobs = static_cast<int>(points);
      s.threads = cores / s.jobs;
    }
    return s;
  }
  if (jobs == 0) {
    s.threads = std::min(threads, cores);
    s.jobs = std::max(1, cores / s.threads);
  } else if (threads == 0) {
    s.jobs = std::min(jobs, cores);
    s.threads = 1;
  } else {
    s.jobs = std::min(jobs, cores);
    s.threads = std::max(1, std::min(threads, cores / s.jobs));
  }
  const int asked_jobs = jobs > 0 ? jobs : s.jobs, asked_threads = threads > 0 ? threads : s.threads;
  if (asked_jobs != s.jobs || asked_threads != s.threads) {
    s.note = std::to_string(asked_jobs) + " job(s) x " + std::to_string(asked_threads) +
             " thread(s) would oversubscribe the " + std::to_string(cores) + " core(s) available; running " +
             std::to_string(s.jobs) + " x " + std::to_string(s.threads);
  }
  return s;
}

}  // namespace demcal::runner
