#include "runner/parallelism.h"

#include <sched.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <thread>

namespace demcal::runner {
namespace {

int quota_cores(double quota_us, double period_us) {
  return quota_us > 0 && period_us > 0 ? std::max(1, static_cast<int>(std::ceil(quota_us / period_us))) : 0;
}

// The CPU quota of this process's cgroup (a container's --cpus): cgroup v2 "cpu.max"
// ("<quota> <period>" in microseconds, "max" for none), else cgroup v1 cpu.cfs_quota_us
// (-1 for none) over cpu.cfs_period_us. 0 when there is no readable limit.
int cgroup_quota_cores() {
  if (std::ifstream v2("/sys/fs/cgroup/cpu.max"); v2) {
    std::string quota;
    double period = 0;
    if (!(v2 >> quota >> period) || quota == "max") return 0;
    char* end = nullptr;
    const double q = std::strtod(quota.c_str(), &end);
    return end != quota.c_str() ? quota_cores(q, period) : 0;
  }
  std::ifstream quota_file("/sys/fs/cgroup/cpu/cpu.cfs_quota_us"), period_file("/sys/fs/cgroup/cpu/cpu.cfs_period_us");
  double quota = 0, period = 0;
  if (!(quota_file >> quota) || !(period_file >> period)) return 0;
  return quota_cores(quota, period);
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
