#!/usr/bin/env bash
# The bonded block's cost per particle-step against its size, demcal and LAMMPS side by side
# (issue 19: "cost per particle-step within 30 % from 10^3 to 10^6 particles"). For each size,
# alternating in one window of a noisy machine:
#   demcal `bonded_block --threads 1 --sizes N` | LAMMPS, one process, the same block scaled alike
# The LAMMPS deck is ../shared/bench/lammps/in.bonded_fcc with its block, box and impactor
# scaled as bonded_block --sizes scales them (the box's sides by (N / 15,876)^(1/3); spheres,
# impactor radius and time step unchanged), written to a temporary directory; the shared deck
# is not changed. Both run 2e8 / N steps (at least 200, at most 12,000), LAMMPS with the
# tabulated Hertz contact (`table`, as bench/bonded_block_vs_lammps.sh compares).
#
#   bench/sizes_vs_lammps.sh [rounds] [sizes]     (default 1; 1000,10000,100000,1000000)
#
# Prints per size and program: particles, steps, ns per particle-step; then each program's
# largest over smallest. Needs `apt-get install -y lammps` (not part of the build).
set -uo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
bin=${BONDED_BLOCK:-$root/build/release/bench/bonded_block}
deck=${LAMMPS_DECK:-$root/../shared/bench/lammps/in.bonded_fcc}
tablegen=$(dirname "$deck")/gen_hertz_table.py
rounds=${1:-1}
sizes=${2:-1000,10000,100000,1000000}
[ -x "$bin" ] || { echo "no $bin: build the project first (scripts/build.sh)" >&2; exit 1; }
[ -f "$deck" ] || { echo "no LAMMPS deck at $deck (set LAMMPS_DECK)" >&2; exit 1; }
command -v lmp >/dev/null || { echo "no LAMMPS: apt-get install -y lammps" >&2; exit 1; }
out=$(mktemp -d "${TMPDIR:-/tmp}/sizes-vs-lammps.XXXXXX")
python3 "$tablegen" "$out/hertz.table" > /dev/null

scaled_deck() {  # scaled_deck SCALE FILE: the deck with its block, box and impactor scaled
  awk -v s="$1" '
    /^region +simbox block/ { printf "region          simbox block -0.002 %.9g -0.002 %.9g -0.002 %.9g units box\n", 0.010 * s + 0.002, 0.010 * s + 0.002, 0.055 * s + 0.002; next }
    /^region +solid block/ { printf "region          solid block 0.0 %.9g 0.0 %.9g 0.0 %.9g units box\n", 0.010 * s, 0.010 * s, 0.055 * s; next }
    /^region +impr cylinder/ { printf "region          impr cylinder z %.9g %.9g 0.002 %.9g %.9g units box\n", 0.005 * s, 0.005 * s, 0.055 * s - 0.002, 0.055 * s + 0.001; next }
    { print }' "$deck" > "$2"
}

echo "date $(date -Is); $(nproc) CPUs; $(lscpu | sed -n 's/^Model name: *//p')"
printf "%-5s %-9s %-10s %-7s %-12s %-10s %-7s %-12s %-8s\n" round size demcal_n steps demcal_ns lammps_n steps lammps_ns l/d
for k in $(seq 1 "$rounds"); do
  for n in ${sizes//,/ }; do
    steps=$(awk -v n="$n" 'BEGIN {s = 2e8 / n; if (s < 200) s = 200; if (s > 12000) s = 12000; printf "%d", s}')
    scale=$(awk -v n="$n" 'BEGIN {printf "%.12g", exp(log(n / 15876) / 3)}')
    line=$("$bin" --threads 1 --sizes "$n" | sed -n 's/^size \([0-9]*\) particles.*: \([0-9.]*\) ns per particle-step.*/\1 \2/p')
    scaled_deck "$scale" "$out/in.scaled_$n"
    log="$out/lammps_${n}_r$k.log"
    (cd "$out" && OMP_NUM_THREADS=1 lmp -nocite -screen none -log "$log" -in "in.scaled_$n" -var contact table \
      -var nsteps "$steps" -var tablefile "$out/hertz.table" > "$log.out" 2>&1)
    lammps=$(sed -n 's/^Loop time of \([0-9.e+-]*\) on [0-9]* procs for \([0-9]*\) steps with \([0-9]*\) atoms.*/\1 \2 \3/p' "$log" |
      head -n 1 | awk '$2 > 0 {printf "%d %d %.2f", $3, $2, 1e9 * $1 / ($2 * $3)}')
    [ -n "$line" ] || line="nan nan"  # a failed run keeps the columns in place
    [ -n "$lammps" ] || lammps="nan nan nan"
    set -- $line $lammps
    awk -v k="$k" -v n="$n" -v dn="${1:-nan}" -v st="$steps" -v dns="${2:-nan}" -v ln="$3" -v ls="$4" -v lns="$5" \
      'BEGIN {printf "%-5s %-9s %-10s %-7s %-12s %-10s %-7s %-12s %-8.2f\n", k, n, dn, st, dns, ln, ls, lns, lns / dns}'
  done
done | tee "$out/table.txt"
awk 'NR > 0 && $5 + 0 > 0 {if (!($2 in seen)) {seen[$2] = 1; order[++m] = $2}; d[$2] = $5; l[$2] = $8}
     END {first = order[1]; last = order[m];
          printf "largest / smallest (%s / %s particles): demcal %.2fx, LAMMPS %.2fx\n", last, first, d[last] / d[first], l[last] / l[first]}' \
  "$out/table.txt"
echo "logs in $out"
