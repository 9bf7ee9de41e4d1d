#pragma once
// The primitives by which a run's threads meet: a barrier of the enclosing parallel region, a
// wait on another thread's counter, and the team that runs a function once per thread. They
// know nothing of the Simulation: the rows each thread owns, its halo and the folds of its
// sums are in simulation_threads.cc, the time loop that meets by these in simulation_verlet.cc.
#include <atomic>
#include <chrono>
#include <cstdint>
#include <thread>
#include <ctime>

#ifdef DEMCAL_HAVE_OPENMP
#include <omp.h>
#endif

namespace demcal::solver {

// A barrier of the enclosing parallel region (orphaned: it binds to the region that calls).
inline void thread_barrier([[maybe_unused]] bool parallel) {
#ifdef DEMCAL_HAVE_OPENMP
  if (parallel) {
#pragma omp barrier
  }
#endif
}

// Spins until another thread's counter reaches target (it is about to, as a rule); yields
// when it does not, so that more threads than cores still make progress.
inline void wait_for_count(const std::atomic<std::uint64_t>& counter, std::uint64_t target) {
  for (int spins = 0; counter.load(std::memory_order_acquire) < target; ++spins) {
    if (spins < 2000) {
#if defined(__x86_64__) || defined(__i386__)
      __builtin_ia32_pause();
#endif
    } else {
      std::this_thread::yield();
    }
  }
}

// The same two, adding the seconds spent waiting to *waited: the part of a thread's wall time
// that was not its own rows' work, which the measured row balance reads (row_balance.h). A
// wait that finds its counter reached at once is not timed, nor any with waited null (no
// balance to measure for: then these are the two above).
inline void wait_for_count(const std::atomic<std::uint64_t>& counter, std::uint64_t target, double* waited) {
  if (waited == nullptr) return wait_for_count(counter, target);
  if (counter.load(std::memory_order_acquire) >= target) return;
  const auto t0 = std::chrono::steady_clock::now();
  wait_for_count(counter, target);
  *waited += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

inline void thread_barrier(bool parallel, double* waited) {
  if (waited == nullptr) return thread_barrier(parallel);
  if (!parallel) return;
  const auto t0 = std::chrono::steady_clock::now();
  thread_barrier(parallel);
  *waited += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// The calling thread's CPU time [s]: the time it ran on a core, not the time it was
// descheduled (a system call: read once per parallel region and per balance window).
inline double thread_cpu_seconds() {
  timespec ts{};
  if (clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts) != 0) return 0;
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

// Runs f(t) for every t < threads, each on a thread of its own, and returns true; or, when
// OpenMP gives a smaller team (nested in another parallel region, OMP_THREAD_LIMIT,
// OMP_DYNAMIC), runs nothing and returns false with the team's size in *team. A time step's f
// holds barriers and flags that need every t at once: it cannot run on fewer threads.
template <class F>
bool for_each_thread(int threads, int* team, F&& f) {
#ifdef DEMCAL_HAVE_OPENMP
  if (threads > 1) {
    bool whole = true;
#pragma omp parallel num_threads(threads)
    {
      if (omp_get_num_threads() == threads) {
        f(omp_get_thread_num());
      } else if (omp_get_thread_num() == 0) {
        whole = false, *team = omp_get_num_threads();
      }
    }
    return whole;
  }
#endif
  *team = threads;
  for (int t = 0; t < threads; ++t) f(t);
  return true;
}

}  // namespace demcal::solver
