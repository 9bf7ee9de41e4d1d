#pragma once
// How many points run at once and how many solver threads each gets, so that the two never
// oversubscribe the cores this process may use (issue 7). Points of one study are independent
// and the solver's OpenMP loops scale less than perfectly, so with many points one thread per
// point finishes soonest; with fewer points than cores the cores are shared among them.
#include <cstdint>
#include <string>

namespace demcal::runner {

// The cores this process may run on: the CPUs of its affinity mask (taskset, Slurm's and
// mpirun's binding, a cgroup cpuset), fewer when a cgroup v2 CPU quota (cpu.max, e.g. a
// container's --cpus) allows less. At least 1.
int available_cores();

struct Split {
  int jobs = 1;     // points run at once
  int threads = 1;  // solver threads per point
  std::string note; // why a requested value was lowered; empty when nothing was
};

// `cores`: the cores available (>= 1); `points`: the points waiting to run (0: unknown);
// `jobs`, `threads`: what the user asked for, 0 where they left it to us.
//  * neither given: one thread per point while there are at least as many points as cores,
//    else one job per point, the cores shared among them (one big point: all threads);
//  * only --threads: as many jobs as fit; only --jobs: one thread each;
//  * always jobs x threads <= cores: a request above that is lowered (threads first) and
//    the note says so.
// Threads change a point's results at round-off (solver/simulation_options.h): give --threads
// for runs that must repeat bit for bit whatever the queue holds.
Split choose_split(int cores, std::int64_t points, int jobs, int threads);

}  // namespace demcal::runner
