#!/usr/bin/env bash
# A four-parameter calibration in few simulations (issue 20): the twin experiment of
# studies/examples/tensile-four-parameters-twin.json (the quick tensile specimen against its
# own results at a hidden truth), on two fidelities with the direct correction, beside plain
# BOBYQA on the expensive model alone (the same study without cheap_fidelity, stop_value 1:
# every target within about 1 sigma in sum). Prints each calibration's simulations of each
# fidelity, its command's wall time, the best objective, the largest target misfit in sigmas
# and the distance of the best parameters from the truth. Numbers go to docs/calibration.md
# ("Four parameters"), for the cheap model at 0.5, 0.55 (the example's), 0.6 and 0.7 mm. Asserts nothing.
#
#   bench/four_parameter_tensile.sh [build/release/runner/demcal]
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
demcal=$(realpath "${1:-$root/build/release/runner/demcal}")
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cd "$work"
cp "$root/studies/examples/tensile-four-parameters-twin.json" twin.json
python3 - <<'PY'
import json
d = json.load(open("twin.json"))
d.pop("$schema", None)
c = d["calibrate"]
del c["cheap_fidelity"], c["max_expensive_evaluations"]
c["max_evaluations"] = 300
c["stop_value"] = 1
d["name"] = "tensile-four-parameters-plain"
json.dump(d, open("plain.json", "w"), indent=1)
PY
printf "%-14s %10s %10s %8s %10s %12s %s\n" calibration expensive_sims cheap_sims wall_s objective worst_sigma "best / truth - 1, per parameter"
run() {  # name study
  local start end
  start=$(date +%s.%N)
  "$demcal" calibrate "$2" --jobs 1 --format json --db "$1.db" > "$1.out" 2> "$1.log"
  end=$(date +%s.%N)
  python3 - "$1" "$start" "$end" <<'PY'
import json, sys
name, start, end = sys.argv[1], float(sys.argv[2]), float(sys.argv[3])
out = json.load(open(name + ".out"))
counts = out.get("fidelities") or {}
exp = counts.get("expensive", {}).get("simulations", out["simulations"]) if counts else out["simulations"]
cheap = counts.get("cheap", {}).get("simulations", 0) if counts else 0
truth = {"rod_modulus": 6e10, "yield_strain": 0.003, "hardening_ratio": 0.02, "max_strain": 0.045}
best = out["best"]
worst = max(abs(t["simulated"] - t["measured"]) / t["sigma"] for t in out["targets"])
dist = " ".join(f"{k} {best[k] / v - 1:+.3f}" for k, v in truth.items())
print(f"{name:14s} {exp:10} {cheap:10} {end - start:8.1f} {out['objective']:10.4g} {worst:12.3g} {dist}  ({out['stop']})")
PY
}
# The cheap model at the example's radius and at others: how near the expensive one it must be.
for radius in 0.5 0.55 0.6 0.7; do
  python3 - "$radius" <<'PY'
import json, sys
d = json.load(open("twin.json"))
d["calibrate"]["cheap_fidelity"]["parameters"]["particle_radius"] = sys.argv[1] + " mm"
d["name"] = "tensile-four-parameters-cheap-" + sys.argv[1]
json.dump(d, open("twin-" + sys.argv[1] + ".json", "w"), indent=1)
PY
  run "cheap-$radius-mm" "twin-$radius.json"
done
run plain plain.json
