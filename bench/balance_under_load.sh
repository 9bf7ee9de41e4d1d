#!/usr/bin/env bash
# Two threads with their rows fixed against two threads whose rows follow their measured speed
# (--balance: SimulationOptions::balance_threads, solver/row_balance.h), on the bonded block
# and the paper cutting slice, first on the idle machine and then with the host slowing one
# core: a busy loop pinned to CPU 1 beside the run's second thread (the threads pinned one per
# core by OMP_PROC_BIND, so that the slowed thread stays slowed). Each round alternates fixed
# and balanced runs; one line per round and load, in particle-steps per second (a scenario's:
# spheres x steps / wall, set-up included), with one thread on CPU 0 as the reference.
#
#   bench/balance_under_load.sh [rounds]          (default 2; needs taskset)
#
# BIN (build/release/bench) holds bonded_block and scenario_presets; CUTTING_END (0.0003 s: the
# tool's first 0.5 mm) is the cutting slice's end_time; BLOCK_STEPS (12000) the block's steps.
set -uo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
rounds=${1:-2}
bin=${BIN:-$root/build/release/bench}
cutting_end=${CUTTING_END:-0.0003}
block_steps=${BLOCK_STEPS:-12000}
for exe in scenario_presets bonded_block; do
  [ -x "$bin/$exe" ] || { echo "no $bin/$exe: build the project first (scripts/build.sh)" >&2; exit 1; }
done
command -v taskset > /dev/null || { echo "needs taskset (util-linux)" >&2; exit 1; }
[ "$(nproc)" -ge 2 ] || { echo "needs two CPUs" >&2; exit 1; }
out=$(mktemp -d "${TMPDIR:-/tmp}/balance-under-load.XXXXXX")
export OMP_PROC_BIND=true OMP_PLACES=cores

block() {  # block THREADS [--balance]: particle-steps per second
  local log="$out/block-$1${2:-}.txt"
  if [ "$1" = 1 ]; then
    taskset -c 0 "$bin/bonded_block" --threads 1 --steps "$block_steps" > "$log" 2>&1
  else
    "$bin/bonded_block" --threads "$1" --steps "$block_steps" ${2:-} > "$log" 2>&1
  fi
  sed -n 's/^particle-steps\/s: //p' "$log" | head -n 1
}
cutting() {  # cutting THREADS [--balance] LOG
  local cmd=("$bin/scenario_presets" --only cutting --threads "$1" "end_time=$cutting_end")
  [ "$1" = 1 ] && cmd=(taskset -c 0 "${cmd[@]}")
  [ -n "${2:-}" ] && cmd+=("$2")
  "${cmd[@]}" paper > "$3" 2>&1 || { echo nan; return; }
  awk '$1 == "cutting" && $3 + 0 > 0 {printf "%.4e\n", $3 * $5 / $6; exit}' "$3"
}

echo "date $(date -Is); $(nproc) CPUs; $(lscpu | sed -n 's/^Model name: *//p'); cutting end_time $cutting_end s, block $block_steps steps"
printf "%-5s %-9s %-11s %-11s %-11s %-11s %-11s %-11s %-9s %-9s\n" round load block_1 block_fixed block_balanced \
  cutting_1 cutting_fixed cutting_balanced block_b/f cutting_b/f
for k in $(seq 1 "$rounds"); do
  for load in idle cpu1_busy; do
    hog=
    if [ "$load" = cpu1_busy ]; then
      taskset -c 1 sh -c 'while :; do :; done' &
      hog=$!
    fi
    b1=$(block 1)
    bf=$(block 2)
    bb=$(block 2 --balance)
    grep -h "row shares" "$out/block-2--balance.txt" | sed "s/^/  round $k $load block: /"
    c1=$(cutting 1 "" "$out/round$k-$load-cutting-1.txt")
    cf=$(cutting 2 "" "$out/round$k-$load-cutting-fixed.txt")
    cb=$(cutting 2 --balance "$out/round$k-$load-cutting-balanced.txt")
    [ -n "$hog" ] && kill "$hog" 2> /dev/null && wait "$hog" 2> /dev/null
    printf "%-5s %-9s %-11s %-11s %-11s %-11s %-11s %-11s %-9s %-9s\n" "$k" "$load" "$b1" "$bf" "$bb" "$c1" "$cf" "$cb" \
      "$(awk -v a="$bb" -v b="$bf" 'BEGIN {printf "%.2f", a / b}')" \
      "$(awk -v a="$cb" -v b="$cf" 'BEGIN {printf "%.2f", a / b}')"
  done
done
echo "each run's output: $out"
