#!/usr/bin/env bash
# Installs what is missing, then configures and builds demcal.
#   scripts/build.sh              Release build in build/release
#   scripts/build.sh --sanitize   Debug build with AddressSanitizer + UndefinedBehaviorSanitizer in build/asan
# Prints the build directory on its last line, so other scripts can use it.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)

build_type=Release
build_dir="$root/build/release"
extra=()
for arg in "$@"; do
  case "$arg" in
    --sanitize) build_type=Debug; build_dir="$root/build/asan"; extra+=(-DDEMCAL_SANITIZE=ON) ;;
    *) echo "build.sh: unknown option '$arg' (known: --sanitize)" >&2; exit 2 ;;
  esac
done

"$root/scripts/install-deps.sh"
jobs=$(nproc 2>/dev/null || echo 2)
cmake -S "$root" -B "$build_dir" -DCMAKE_BUILD_TYPE="$build_type" "${extra[@]}" >&2
cmake --build "$build_dir" -j "$jobs" >&2
echo "$build_dir"
