#!/usr/bin/env bash
# The README's first command: installs what is missing, builds Release, and runs demcal's main
# job on the shipped defaults: the quick Charpy study of Fig. 14.13's trend (absorbed energy
# against the rods' breaking strain), submitted, run on every core, and its results table; then
# the quick Charpy calibration against the measured 6.99 J.
#   scripts/run-example.sh [STUDY.json]     (default: studies/examples/charpy-max-strain-quick.json)
# The database is build/example.db (removed first, so the run is from scratch each time).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
study=${1:-$root/studies/examples/charpy-max-strain-quick.json}  # the sweep
build_dir=$("$root/scripts/build.sh" | tail -n 1)
demcal="$build_dir/runner/demcal"
db="$root/build/example.db"
rm -rf "$db" "$db-wal" "$db-shm" "$db.results"

"$demcal" --version
"$demcal" submit "$study" --db "$db"
"$demcal" run --db "$db"
"$demcal" results 1 --db "$db"

# The product's main job: calibrate max_strain so that the quick Charpy specimen absorbs the
# measured 6.99 J (NLopt BOBYQA; every evaluation is stored and can be rerun from the cache).
"$demcal" calibrate "$root/studies/examples/charpy-energy-quick.json" --db "$db"
