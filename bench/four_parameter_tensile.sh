#!/usr/bin/env bash
# A four-parameter calibration in few simulations (issue 20): the twin experiment of
# studies/examples/tensile-four-parameters-twin.json (the quick tensile specimen against its
# own results at a hidden truth), on two fidelities with the direct correction, beside plain
# BOBYQA on the expensive model alone (the same study without cheap_fidelity, stop_value 1:
# every target within about 1 sigma in sum). Prints each calibration's simulations of each
# fidelity, its command's wall time, the best objective, the largest target misfit in sigmas
# and the distance of the best parameters from the truth. Numbers go to docs/calibration.md
# ("Four parameters"). Asserts nothing.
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
for name in twin plain; do
  start=$(date +%s.%N)
  "$demcal" calibrate "$name.json" --jobs 1 --format json --db "$name.db" > "$name.out" 2> "$name.log"
  end=$(date +%s.%N)
  python3 - "$name" "$start" "$end" <<'PY'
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
done
