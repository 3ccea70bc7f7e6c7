#!/usr/bin/env bash
# Installs every Debian package that ejtune's build, tests, benchmarks and reports need.
# Safe to re-run: apt-get skips what is already there. Needs root (or sudo).
set -euo pipefail

packages=(
  build-essential cmake ninja-build ccache pkg-config
  libeigen3-dev libboost-dev libyaml-cpp-dev nlohmann-json3-dev libcli11-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  libnlopt-dev libnlopt-cxx-dev coinor-libipopt-dev
  libcgal-dev libgmp-dev libmpfr-dev
  liburdfdom-dev liburdfdom-headers-dev libtinyxml-dev   # TinyXML: the reader urdfdom uses; ejtune asks it for lines
  libmujoco-dev   # MuJoCo: the independent reference simulator for URDF arms (bench/reference/)
  gnuplot-nox chromium
  libopenmpi-dev openmpi-bin   # MPI: `mpirun -n N ejtune region|verify` (tests/cli/mpi_*.sh)
  python3 python3-numpy python3-scipy python3-yaml hyperfine
  pybind11-dev python3-pybind11 python3-pytest   # the Python module (python/) and its pytest suite
  clang libclang-rt-14-dev   # libFuzzer for scripts/fuzz.sh (not needed by the build or CI)
)

SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done

if [ "${#missing[@]}" -gt 0 ]; then
  echo "install-deps: installing ${missing[*]}" >&2
  export DEBIAN_FRONTEND=noninteractive
  $SUDO apt-get update -q
  $SUDO apt-get install -y -q --no-install-recommends "${missing[@]}"
else
  echo "install-deps: all packages present" >&2
fi
