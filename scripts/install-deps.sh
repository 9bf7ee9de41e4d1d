#!/usr/bin/env bash
# Installs the Debian 12 packages demcal builds and tests with, and nothing else.
# Idempotent: when every package is present it does not touch apt at all, so it is
# cheap to call from every entry script. Needs root (or sudo) only when something is missing.
#
#   scripts/install-deps.sh            build + test dependencies
#   scripts/install-deps.sh --print    list the packages and exit
set -euo pipefail

packages=(
  build-essential cmake pkg-config git
  libeigen3-dev          # solver: Eigen 3.4
  libnlopt-cxx-dev       # runner: calibration driver (NLopt 2.7, C++ API)
  libsqlite3-dev         # db: the study store (SQLite 3.40)
  nlohmann-json3-dev     # studies: study files (nlohmann-json 3.11)
  libhdf5-dev            # db: per-point time series (HDF5 1.10)
  libgtest-dev           # tests: GoogleTest
  libcli11-dev           # runner: the demcal command line
  gnuplot-nox            # runner: demcal plot / report draw their SVG and PNG plots with gnuplot
  python3-h5py           # tests: the snapshot acceptance check reads HDF5 behind the XDMF file; examples/python
  python3-pandas         # examples/python/read_study.py (docs/python.md) and its test
  file                   # cpack -G DEB: CPack finds the ELF files to hand to dpkg-shlibdeps (dpkg-dev, from build-essential)
  chromium               # tests: the report page is loaded in headless chromium (no JS errors)
  fonts-dejavu-core      # plots and report screenshots: the font gnuplot and the page name
  libopenmpi-dev         # runner: the MPI back end (demcal run --mpi), MPI C API
  openmpi-bin            # mpirun, for the MPI tests and for running on a cluster
  clang-14 libclang-rt-14-dev libomp-14-dev  # CI: libFuzzer targets (scripts/fuzz.sh), TSan with libomp + Archer (scripts/tsan.sh)
)

if [ "${1:-}" = "--print" ]; then
  printf '%s\n' "${packages[@]}"
  exit 0
fi

missing=()
for p in "${packages[@]}"; do
  # dpkg-query prints "install ok installed" only for a fully installed package.
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  exit 0
fi

echo "install-deps: installing ${missing[*]}" >&2
sudo_cmd=()
if [ "$(id -u)" -ne 0 ]; then
  command -v sudo >/dev/null || { echo "install-deps: need root or sudo to install: ${missing[*]}" >&2; exit 1; }
  sudo_cmd=(sudo)
fi
export DEBIAN_FRONTEND=noninteractive
"${sudo_cmd[@]}" apt-get update -qq
"${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}" >&2
