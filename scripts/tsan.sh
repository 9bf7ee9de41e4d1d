#!/usr/bin/env bash
# The solver's tests under ThreadSanitizer with OpenMP threads (CI runs it once).
#   scripts/tsan.sh        builds build/tsan with clang-14 and runs every tests/solver/*_test.cc
#                          (not the *_long_test.cc ones) with OMP_NUM_THREADS=4
# Why clang and LLVM's libomp: GCC's libgomp is not built with TSan, so its barriers and
# thread pool look like races to TSan (false positives). LLVM's libomp tells TSan about its
# synchronisation through the OMPT tool Archer (libarcher.so of libomp-14-dev), loaded here
# with OMP_TOOL_LIBRARIES; no suppression file is used. A report fails the run (exit 66).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build_dir="$root/build/tsan"
"$root/scripts/install-deps.sh"
cxx=${TSAN_CXX:-clang++-14}
cc=${TSAN_CC:-clang-14}
archer=${ARCHER_LIB:-/usr/lib/llvm-14/lib/libarcher.so}
[ -f "$archer" ] || { echo "tsan.sh: $archer not found (libomp-14-dev)" >&2; exit 1; }
jobs=$(nproc 2>/dev/null || echo 2)
cmake -S "$root" -B "$build_dir" -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCMAKE_C_COMPILER="$cc" -DCMAKE_CXX_COMPILER="$cxx" -DDEMCAL_TSAN=ON -DDEMCAL_OPENMP=ON \
  -DDEMCAL_BUILD_BENCH=OFF >&2
grep -q '^OpenMP_CXX_FLAGS:.*-fopenmp' "$build_dir/CMakeCache.txt" ||
  { echo "tsan.sh: CMake found no OpenMP for $cxx (libomp-14-dev)" >&2; exit 1; }
targets=()
for f in "$root"/tests/solver/*_test.cc; do
  unit=$(basename "$f" .cc)
  case "$unit" in *_long_test) continue ;; esac
  targets+=("test_solver_$unit")
done
cmake --build "$build_dir" -j "$jobs" --target "${targets[@]}" >&2

export OMP_NUM_THREADS=${OMP_NUM_THREADS:-4}
export OMP_TOOL_LIBRARIES="$archer"
export ARCHER_OPTIONS="verbose=1"
# ignore_noninstrumented_modules: libomp itself is not instrumented; Archer supplies its
# synchronisation (LLVM's documented setting for Archer, printed by libarcher without it).
export TSAN_OPTIONS="ignore_noninstrumented_modules=1 halt_on_error=1 exitcode=66 second_deadlock_stack=1${TSAN_OPTIONS:+ $TSAN_OPTIONS}"
failed=0
for t in "${targets[@]}"; do
  exe="$build_dir/tests/$t"
  log="$build_dir/$t.log"
  if "$exe" >"$log" 2>&1; then
    echo "tsan.sh: $t: $(grep -E '^\[  PASSED  \]' "$log" | head -n 1)" >&2
  else
    echo "tsan.sh: $t FAILED (a data race or a failing test); log $log" >&2
    tail -n 60 "$log" >&2
    failed=$((failed + 1))
  fi
done
grep -qh "Archer detected OpenMP application with TSan" "$build_dir"/test_solver_*.log ||
  { echo "tsan.sh: Archer was not loaded: libomp's synchronisation would be invisible to TSan" >&2; exit 1; }
[ "$failed" -eq 0 ] && echo "tsan.sh: ${#targets[@]} solver test programs clean under ThreadSanitizer" >&2
exit "$failed"
