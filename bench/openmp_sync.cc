// What one step of the solver's threading costs with no work in it: an OpenMP parallel region
// with two barriers (what a step cost when it opened its own region), and one barrier
// inside a region that stays open, on this machine and with this OpenMP's wait policy. The
// bonded-block step is some hundreds of microseconds, so this says which share of it the
// synchronisation takes (docs/validation.md).
//
//   openmp_sync [--threads 2] [--repeat 20000]
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>

#ifdef DEMCAL_HAVE_OPENMP
#include <omp.h>
#endif

int main(int argc, char** argv) {
  int threads = 2;
  long repeat = 20000;
  for (int a = 1; a < argc; ++a) {
    if (std::strcmp(argv[a], "--threads") == 0 && a + 1 < argc) {
      threads = std::atoi(argv[++a]);
    } else if (std::strcmp(argv[a], "--repeat") == 0 && a + 1 < argc) {
      repeat = std::atol(argv[++a]);
    } else {
      std::fprintf(stderr, "usage: openmp_sync [--threads 2] [--repeat 20000]\n");
      return 2;
    }
  }
#ifdef DEMCAL_HAVE_OPENMP
  using Clock = std::chrono::steady_clock;
  auto t0 = Clock::now();
  for (long s = 0; s < repeat; ++s) {
#pragma omp parallel num_threads(threads)
    {
#pragma omp barrier
#pragma omp barrier
    }
  }
  const double region = std::chrono::duration<double>(Clock::now() - t0).count() / static_cast<double>(repeat);
  t0 = Clock::now();
#pragma omp parallel num_threads(threads)
  for (long s = 0; s < repeat; ++s) {
#pragma omp barrier
  }
  const double barrier = std::chrono::duration<double>(Clock::now() - t0).count() / static_cast<double>(repeat);
  std::printf("%d threads: region + 2 barriers %.2f us; one barrier in an open region %.2f us\n", threads,
              region * 1e6, barrier * 1e6);
  return 0;
#else
  std::printf("built without OpenMP: nothing to measure\n");
  return 0;
#endif
}
