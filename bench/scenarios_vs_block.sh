#!/usr/bin/env bash
# The experiments' speed beside the bonded block's (issue 19), measured in one window of a
# noisy machine: each round runs, one after the other, for every build given,
#   bonded_block 1 thread | paper Charpy 1 thread | paper cutting 1 thread |
#   bonded_block 2 threads | paper Charpy 2 threads | paper cutting 2 threads
# and then two bonded_block 1-thread copies at once, pinned to CPUs 0 and 1 (what the two cores
# deliver to independent work: no 2-thread run can beat it). One line per build and round, in
# particle-steps per second (a scenario's: spheres x steps / wall, set-up included), with the
# ratios the issue asks for: scenario / block on one thread, 2 threads / 1 thread.
#
#   bench/scenarios_vs_block.sh [rounds]          (default 3)
#
# BUILDS: label=dir pairs, each dir holding scenario_presets and bonded_block (default
#   "main=build/release/bench"); give two to compare a change with its baseline side by side,
#   e.g. BUILDS="before=/tmp/base after=build/release/bench". A dir may end in :measured, so
#   that its runs deal the threads' rows by measured busy time (--balance measured), e.g.
#   BUILDS="work=build/release/bench measured=build/release/bench:measured".
# CHARPY_END (0.0006 s: the whole impact, to fracture at about 0.31 ms) and CUTTING_END
#   (0.0003 s: the tool's first 0.5 mm at 100 m/min) are the scenarios' end_time.
# BLOCK_STEPS (12000) the block's steps.
set -uo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
rounds=${1:-3}
builds=${BUILDS:-main=$root/build/release/bench}
charpy_end=${CHARPY_END:-0.0006}
cutting_end=${CUTTING_END:-0.0003}
block_steps=${BLOCK_STEPS:-12000}
dir_of() { local d=${1#*=}; echo "${d%:measured}"; }
balance_of() { case $1 in *:measured) echo measured ;; *) echo work ;; esac; }
for b in $builds; do
  d=$(dir_of "$b")
  for exe in scenario_presets bonded_block; do
    [ -x "$d/$exe" ] || { echo "no $d/$exe: build the project first (scripts/build.sh)" >&2; exit 1; }
  done
done
out=$(mktemp -d "${TMPDIR:-/tmp}/scenarios-vs-block.XXXXXX")

block() {  # block DIR THREADS BALANCE [cpu]: the block's particle-steps per second
  local cmd=("$1/bonded_block" --threads "$2" --steps "$block_steps")
  [ "$3" = measured ] && cmd+=(--balance measured)  # so that builds before the option still run
  [ $# -gt 3 ] && cmd=(taskset -c "$4" "${cmd[@]}")
  "${cmd[@]}" | sed -n 's/^particle-steps\/s: //p' | head -n 1
}
scenario() {  # scenario DIR THREADS NAME END LOG BALANCE: spheres x steps / wall of the paper preset
  local balance=()
  [ "$6" = measured ] && balance=(--balance measured)
  "$1/scenario_presets" --only "$3" --threads "$2" "${balance[@]}" "end_time=$4" paper > "$5" 2>&1 || {
    echo "scenario_presets --only $3 failed: $5" >&2
    echo nan
    return
  }
  awk -v name="$3" '$1 == name && $3 + 0 > 0 {printf "%.4e\n", $3 * $5 / $6; exit}' "$5"
}

echo "date $(date -Is); $(nproc) CPUs; $(lscpu | sed -n 's/^Model name: *//p'); charpy end_time $charpy_end s, cutting $cutting_end s, block $block_steps steps"
printf "%-5s %-8s %-11s %-11s %-11s %-11s %-11s %-11s %-11s %-9s %-9s %-9s %-9s %-9s\n" round build block_1 charpy_1 \
  cutting_1 block_2 charpy_2 cutting_2 two_copies ch1/bl1 cu1/bl1 ch2/ch1 cu2/cu1 copies/bl1
for k in $(seq 1 "$rounds"); do
  first=1
  for b in $builds; do
    label=${b%%=*} d=$(dir_of "$b") bal=$(balance_of "$b")
    b1=$(block "$d" 1 "$bal")
    log="$out/round$k-$label"  # each run's output (results, energy error) is kept
    c1=$(scenario "$d" 1 charpy "$charpy_end" "$log-charpy-1.txt" "$bal")
    u1=$(scenario "$d" 1 cutting "$cutting_end" "$log-cutting-1.txt" "$bal")
    b2=$(block "$d" 2 "$bal")
    c2=$(scenario "$d" 2 charpy "$charpy_end" "$log-charpy-2.txt" "$bal")
    u2=$(scenario "$d" 2 cutting "$cutting_end" "$log-cutting-2.txt" "$bal")
    copies=nan
    if [ "$first" = 1 ]; then  # once a round: the two cores' capacity in this window
      block "$d" 1 "$bal" 0 > "$out/copy0" &
      block "$d" 1 "$bal" 1 > "$out/copy1"
      wait
      copies=$(awk '{s += $1} END {printf "%.4e", s}' "$out/copy0" "$out/copy1")
      first=0
    fi
    awk -v k="$k" -v l="$label" -v b1="$b1" -v c1="$c1" -v u1="$u1" -v b2="$b2" -v c2="$c2" -v u2="$u2" -v cp="$copies" \
      'BEGIN {printf "%-5s %-8s %-11s %-11s %-11s %-11s %-11s %-11s %-11s %-9.3f %-9.3f %-9.3f %-9.3f %-9s\n",
              k, l, b1, c1, u1, b2, c2, u2, cp, c1 / b1, u1 / b1, c2 / c1, u2 / u1,
              (cp == "nan" ? "-" : sprintf("%.3f", cp / b1))}'
  done
done
echo "each scenario run's output (its scalars and energy error): $out"
