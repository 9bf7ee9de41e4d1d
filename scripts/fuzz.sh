#!/usr/bin/env bash
# Builds the libFuzzer targets (fuzz/) with clang + ASan + UBSan in build/fuzz and runs them.
#   scripts/fuzz.sh --check                 every seed and every kept crasher once (CI's regression run)
#   scripts/fuzz.sh --seconds 1800 [TARGET...]   fuzz each TARGET (default: all) for that long, one
#                                           after another; run two copies for two targets at once
# Targets: study (parse_study with the real scenario catalog), units (parse_unit_value).
# The growing corpus lives in build/fuzz/corpus/<target> (seeded from studies/examples/,
# tests/data/studies/malformed/, fuzz/corpus/ and fuzz/regressions/), findings land in
# build/fuzz/artifacts/<target>/ and each run's log in build/fuzz/<target>.log. A finding is
# kept by copying it to fuzz/regressions/<target>/ (then --check and the test
# studies.fuzz_regressions run it on every build) and fixing the code.
# Limits per input: 60 s of wall time (-timeout; FUZZ_TIMEOUT; generous because a shared,
# loaded machine can stall a millisecond input for seconds), 2 GiB resident (-rss_limit_mb), 512 MiB per allocation
# (-malloc_limit_mb): exceeding any is a finding (a hang or an unbounded allocation).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build_dir="$root/build/fuzz"
mode=check
seconds=0
targets=()
while [ $# -gt 0 ]; do
  case "$1" in
    --check) mode=check ;;
    --seconds) mode=fuzz; seconds="${2:?--seconds needs a number}"; shift ;;
    study|units) targets+=("$1") ;;
    *) echo "fuzz.sh: unknown argument '$1' (known: --check, --seconds N, study, units)" >&2; exit 2 ;;
  esac
  shift
done
[ ${#targets[@]} -gt 0 ] || targets=(study units)

"$root/scripts/install-deps.sh"
cc=${FUZZ_CC:-clang-14}
cxx=${FUZZ_CXX:-clang++-14}
command -v "$cxx" >/dev/null || { echo "fuzz.sh: $cxx not found (scripts/install-deps.sh installs clang-14)" >&2; exit 1; }
jobs=$(nproc 2>/dev/null || echo 2)
# The fuzzers need studies/ and the solver (for the catalog) only; tests, benchmarks and OpenMP
# stay out of this build.
cmake -S "$root" -B "$build_dir" -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCMAKE_C_COMPILER="$cc" -DCMAKE_CXX_COMPILER="$cxx" -DDEMCAL_FUZZ=ON \
  -DDEMCAL_BUILD_TESTS=OFF -DDEMCAL_BUILD_BENCH=OFF -DDEMCAL_OPENMP=OFF >&2
bins=()
for t in "${targets[@]}"; do bins+=("${t}_fuzzer"); done
cmake --build "$build_dir" -j "$jobs" --target "${bins[@]}" >&2

seeds_of() {  # the directories whose files seed target $1
  case "$1" in
    study) echo "$root/studies/examples $root/tests/data/studies/malformed $root/fuzz/regressions/study" ;;
    units) echo "$root/fuzz/corpus/units $root/fuzz/regressions/units" ;;
  esac
}

limits=(-timeout="${FUZZ_TIMEOUT:-60}" -rss_limit_mb=2048 -malloc_limit_mb=512)
status=0
for t in "${targets[@]}"; do
  exe="$build_dir/fuzz/${t}_fuzzer"
  if [ "$mode" = check ]; then
    # Every seed and every kept crasher, each run once; any crash, sanitizer report, hang or
    # oversized allocation fails the check.
    files=()
    for d in $(seeds_of "$t"); do
      for f in "$d"/*; do [ -f "$f" ] && [ "${f##*.}" != expected ] && files+=("$f"); done
    done
    echo "fuzz.sh: $t: running ${#files[@]} inputs once" >&2
    if ! "$exe" "${limits[@]}" "${files[@]}" >"$build_dir/$t-check.log" 2>&1; then
      echo "fuzz.sh: $t: FAILED on a seed or kept crasher; see $build_dir/$t-check.log" >&2
      tail -n 40 "$build_dir/$t-check.log" >&2
      status=1
    else
      echo "fuzz.sh: $t: all ${#files[@]} inputs passed" >&2
    fi
  else
    corpus="$build_dir/corpus/$t"
    artifacts="$build_dir/artifacts/$t"
    mkdir -p "$corpus" "$artifacts"
    for d in $(seeds_of "$t"); do
      for f in "$d"/*; do [ -f "$f" ] && [ "${f##*.}" != expected ] && cp -n "$f" "$corpus/" ; done
    done
    echo "fuzz.sh: $t: fuzzing for $seconds s; log $build_dir/$t.log, findings in $artifacts" >&2
    # -fork would survive findings, but keep the run simple: stop at the first finding so it
    # is fixed and kept before fuzzing on.
    if ! "$exe" "${limits[@]}" -dict="$root/fuzz/$t.dict" -max_total_time="$seconds" -print_final_stats=1 \
        -artifact_prefix="$artifacts/" "$corpus" >"$build_dir/$t.log" 2>&1; then
      echo "fuzz.sh: $t: FINDING; see $build_dir/$t.log and $artifacts" >&2
      status=1
    fi
    grep -E '^stat::number_of_executed_units|^stat::peak_rss_mb|^Done' "$build_dir/$t.log" >&2 || true
  fi
done
exit $status
