#!/usr/bin/env bash
# The bonded-block benchmark (../shared/bench/bonded-block.md) run by demcal and by LAMMPS
# side by side, alternating, so that a ratio is measured in one window of a noisy machine.
#
#   bench/bonded_block_vs_lammps.sh [rounds]      (default 3; needs `apt-get install lammps`)
#
# Each round runs, one after the other:
#   demcal 1 thread | LAMMPS `table` 1 process | demcal 2 threads | LAMMPS 2 MPI ranks |
#   two demcal 1-thread runs at once, pinned to CPUs 0 and 1 (their sum is what the two cores
#   deliver to independent work: no 2-thread run can beat it)
# and prints one line of particle-steps per second. STEPS (12000) sets both programs' steps.
# BONDED_BLOCK and LAMMPS_RUN override the two programs' paths.
set -uo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
bin=${BONDED_BLOCK:-$root/build/release/bench/bonded_block}
runner=${LAMMPS_RUN:-$root/../shared/bench/lammps/run.sh}
rounds=${1:-3}
steps=${STEPS:-12000}
[ -x "$bin" ] || { echo "no $bin: build the project first (scripts/build.sh)" >&2; exit 1; }
[ -f "$runner" ] || { echo "no LAMMPS runner at $runner (set LAMMPS_RUN)" >&2; exit 1; }
command -v lmp >/dev/null || { echo "no LAMMPS: apt-get install -y lammps" >&2; exit 1; }
out=$(mktemp -d "${TMPDIR:-/tmp}/bonded-vs-lammps.XXXXXX")

demcal() {  # demcal THREADS [taskset cpu]: prints the rate
  local cmd=("$bin" --threads "$1" --steps "$steps")
  [ $# -gt 1 ] && cmd=(taskset -c "$2" "${cmd[@]}")
  "${cmd[@]}" | sed -n 's/^particle-steps\/s: //p' | head -n 1
}
lammps_rate() {  # lammps_rate LOG: atoms * steps / loop time of the timed run (the deck's last)
  sed -n 's/^Loop time of \([0-9.e+-]*\) on [0-9]* procs for \([0-9]*\) steps with \([0-9]*\) atoms.*/\1 \2 \3/p' "$1" |
    awk '$2 > 0 {rate = $3 * $2 / $1} END {printf "%.4e\n", rate}'
}

echo "date $(date -Is); $(nproc) CPUs; $(lscpu | sed -n 's/^Model name: *//p'); $steps steps; rod kernel $("$bin" --threads 1 --steps 10 | sed -n 's/.*rod kernel //p')"
printf "%-5s %-12s %-12s %-12s %-12s %-12s %-10s %-10s %-10s\n" round demcal_1 lammps_1 demcal_2 lammps_2 \
  two_copies d1/l1 d2/d1 copies/d1
for k in $(seq 1 "$rounds"); do
  d1=$(demcal 1)
  OUT="$out/lammps$k" NREP=1 CONTACTS=table DIAG=0 NOBREAK=0 STEPS_TABLE="$steps" bash "$runner" > "$out/lammps$k.txt" 2>&1
  l1=$(lammps_rate "$out/lammps$k/table_serial_r1.log")
  l2=$(lammps_rate "$out/lammps$k/table_mpi2_r1.log")
  d2=$(demcal 2)
  demcal 1 0 > "$out/copy0" &
  demcal 1 1 > "$out/copy1"
  wait
  copies=$(awk '{s += $1} END {printf "%.4e", s}' "$out/copy0" "$out/copy1")
  awk -v k="$k" -v d1="$d1" -v l1="$l1" -v d2="$d2" -v l2="$l2" -v c="$copies" \
    'BEGIN {printf "%-5s %-12s %-12s %-12s %-12s %-12s %-10.2f %-10.2f %-10.2f\n", k, d1, l1, d2, l2, c, d1 / l1, d2 / d1, c / d1}'
done
echo "logs in $out"
