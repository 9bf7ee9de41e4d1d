#!/usr/bin/env bash
# The README's test command: installs what is missing, builds, runs the whole test suite.
#   scripts/test.sh              Release build, every test not labelled 'long'
#   scripts/test.sh --sanitize   the same under AddressSanitizer + UndefinedBehaviorSanitizer (Debug)
#   CTEST_ARGS='-L long' scripts/test.sh   the long validations instead
# Its last line is ctest's summary.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build_dir=$("$root/scripts/build.sh" "$@" | tail -n 1)
jobs=$(nproc 2>/dev/null || echo 2)
# HDF5 1.10 leaks a few KiB inside its own error paths when it reads a corrupt file (the db
# tests do that on purpose); LeakSanitizer is told to ignore exactly those frames.
export LSAN_OPTIONS="suppressions=$root/tests/db/lsan-hdf5.supp${LSAN_OPTIONS:+:$LSAN_OPTIONS}"
# shellcheck disable=SC2086  # CTEST_ARGS is a list of words on purpose
cd "$build_dir" && exec ctest --output-on-failure -j "$jobs" ${CTEST_ARGS:--LE long}
