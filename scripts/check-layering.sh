#!/usr/bin/env bash
# Fails when a library folder includes a header it may not use (docs/architecture.md):
#   solver/   Eigen and the standard library only (OpenMP allowed)
#   studies/  nlohmann-json only
#   db/       SQLite and HDF5 only
# and none of the three includes another of demcal's folders, so the targets' direction holds
# even for header-only code that the linker would not catch.
set -euo pipefail
root=${1:-$(cd "$(dirname "$0")/.." && pwd)}
status=0
check() {  # check FOLDER REGEX WHY
  local folder=$1 regex=$2 why=$3
  [ -d "$root/$folder" ] || return 0
  local hits
  hits=$(grep -rnE "^[[:space:]]*#[[:space:]]*include[[:space:]]*[<\"]($regex)" "$root/$folder" \
           --include='*.h' --include='*.hpp' --include='*.cc' --include='*.cpp' || true)
  if [ -n "$hits" ]; then
    echo "layering: $folder/ may not include $why:" >&2
    echo "$hits" >&2
    status=1
  fi
}
io='nlohmann/|sqlite3|hdf5|H5[A-Za-z]*\.h|nlopt|mpi\.h|CLI/'
check solver  "$io|studies/|db/|runner/" "JSON, SQLite, HDF5, NLopt, MPI, CLI11 or another demcal library"
check studies 'sqlite3|hdf5|H5[A-Za-z]*\.h|nlopt|mpi\.h|CLI/|Eigen/|solver/|db/|runner/' "SQLite, HDF5, NLopt, MPI, CLI11, Eigen or another demcal library"
check db      'nlohmann/|nlopt|mpi\.h|CLI/|Eigen/|solver/|studies/|runner/' "JSON, NLopt, MPI, CLI11, Eigen or another demcal library"
exit $status
