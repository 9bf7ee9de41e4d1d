#!/usr/bin/env bash
# Wall and CPU time of a calibration with 1 and with 2 independent starts (issue 7: the starts
# of a multi-start calibration run side by side on the workers). Runs
# studies/examples/tensile-modulus-two-starts-quick.json as it is and with "starts": 1, each into
# a fresh database, alternating, REPEAT times. Asserts nothing; prints one line per run.
#
#   bench/multi_start_calibration.sh [DEMCAL] [JOBS] [REPEAT]
#   (defaults: build/release/runner/demcal, 2, 2; add MPI ranks with DEMCAL="mpirun -np 3 ... demcal"
#   and pass --mpi through EXTRA="--mpi")
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
demcal=${1:-$root/build/release/runner/demcal}
jobs=${2:-2}
repeat=${3:-2}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
two="$root/studies/examples/tensile-modulus-two-starts-quick.json"
python3 - "$two" "$work/one.json" <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))
s["calibrate"]["starts"] = 1
s["name"] += "-one-start"
json.dump(s, open(sys.argv[2], "w"))
PY
echo "load average before: $(cut -d' ' -f1-3 /proc/loadavg); cores online: $(nproc)"
for r in $(seq "$repeat"); do
  for study in "$work/one.json" "$two"; do
    db="$work/run-$r-$(basename "$study" .json).db"
    start=$(date +%s.%N)
    out=$(/usr/bin/time -f "%U %S" -o "$work/time" $demcal calibrate "$study" --db "$db" --jobs "$jobs" ${EXTRA:-} --format json 2>/dev/null | tail -1)
    end=$(date +%s.%N)
    python3 - "$out" "$(cat "$work/time")" "$start" "$end" "$(basename "$study")" <<'PY'
import json, sys
o = json.loads(sys.argv[1]); user, system = map(float, sys.argv[2].split())
wall = float(sys.argv[4]) - float(sys.argv[3])
starts = len(o.get("starts", [])) or 1
print(f"{sys.argv[5]:45s} starts {starts}  evaluations {o['evaluations']:3d}  simulations {o['simulations']:3d}  "
      f"wall {wall:6.2f} s  cpu {user + system:6.2f} s  objective {o['objective']:.4g}  "
      f"evaluations/s {o['evaluations'] / wall:.2f}")
PY
  done
done
