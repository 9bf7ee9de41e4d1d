#!/usr/bin/env bash
# The README's first command: installs what is missing, builds Release, and runs demcal's main
# job on the shipped defaults.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build_dir=$("$root/scripts/build.sh" | tail -n 1)
demcal="$build_dir/runner/demcal"
"$demcal" --version
"$demcal" --help
