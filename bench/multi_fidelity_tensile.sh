#!/usr/bin/env bash
# Multi-fidelity (aggressive space mapping) against plain BOBYQA on the expensive model alone,
# side by side, on the quick tensile specimen of tests/cli/calibrate_multi_fidelity_test.cc:
# expensive = the quick preset at 0.4 mm spheres, cheap = the same at 0.7 mm. Prints, for
# each calibration, its evaluations and simulations of each fidelity, the solver time of the
# simulations it ran (provenance wall_time_s, one thread each) and the command's wall and CPU
# time. Numbers go to docs/calibration.md ("Multi-fidelity"). Asserts nothing.
#
#   bench/multi_fidelity_tensile.sh [build/release/runner/demcal]
set -euo pipefail
demcal=$(realpath "${1:-build/release/runner/demcal}")
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cd "$work"

common='"scenario": "tensile", "preset": "quick", "parameters": { "workpiece_length": "6 mm" },'
calibrate='"free": { "rod_modulus": { "min": "30 GPa", "max": "90 GPa", "start": "45 GPa" },
                     "yield_strain": { "min": 0.002, "max": 0.005, "start": 0.0035 } },
           "targets": [ { "quantity": "youngs_modulus", "value": "40 GPa", "sigma": "0.2 GPa" },
                        { "quantity": "yield_stress", "value": "250 MPa", "sigma": "2.5 MPa" } ],
           "algorithm": "LN_BOBYQA", "max_evaluations": 60, "x_tolerance": 1e-3,'
cat > mapped-study.json <<JSON
{ "name": "tensile-two-fidelities", $common
  "calibrate": { $calibrate
    "cheap_fidelity": { "parameters": { "particle_radius": "0.7 mm" } }, "max_expensive_evaluations": 10 } }
JSON
cat > plain-study.json <<JSON
{ "name": "tensile-one-fidelity", $common "calibrate": { $calibrate "stop_value": 1 } }
JSON

run() {  # name study db
  local start end
  start=$(date +%s.%N)
  TIMEFORMAT='%U %S'
  { time "$demcal" calibrate "$2" --jobs 1 --format json --db "$3" > "$1.out" 2> "$1.log"; } 2> "$1.time"
  end=$(date +%s.%N)
  echo "$start $end" > "$1.wall"
}
run mapped mapped-study.json mapped.db
run plain plain-study.json plain.db

solver_time() {  # db radius
  "$demcal" query "SELECT coalesce(sum(pr.wall_time_s), 0) AS s FROM provenance pr JOIN points p ON p.id = pr.point_id
                   WHERE p.cached_from IS NULL AND json_extract(p.parameters, '$.particle_radius') = $2" \
    --format csv --db "$1" | tail -1
}
printf '%-22s %10s %10s %12s %12s %14s %10s %10s %s\n' calibration exp_evals cheap_evals exp_sims cheap_sims \
  "solver_s(e/c)" wall_s cpu_s stop
for name in mapped plain; do
  python3 - "$name" "$(solver_time $name.db 0.0004)" "$(solver_time $name.db 0.0007)" <<'PY'
import json, sys
name, se, sc = sys.argv[1], float(sys.argv[2]), float(sys.argv[3])
out = json.loads(open(name + ".out").read().strip().splitlines()[-1])
t0, t1 = map(float, open(name + ".wall").read().split())
u, s = map(float, open(name + ".time").read().split())
f = out.get("fidelities") or {"expensive": {"evaluations": out["evaluations"], "simulations": out["simulations"]},
                              "cheap": {"evaluations": 0, "simulations": 0}}
print(f'{name:22s} {f["expensive"]["evaluations"]:10d} {f["cheap"]["evaluations"]:10d} '
      f'{f["expensive"]["simulations"]:12d} {f["cheap"]["simulations"]:12d} {se:6.2f}/{sc:5.2f}   '
      f'{t1 - t0:10.2f} {u + s:10.2f} {out["stop"]}')
print("  best:", out["best"], "objective", out["objective"])
PY
done
