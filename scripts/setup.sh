#!/usr/bin/env bash
# Installs every build and test dependency from Debian 12's packages (run as root or with
# sudo available), then configures and builds sectio in Release mode into ./build.
# libopenblas0-openmp becomes the libblas.so.3 / liblapack.so.3 that UMFPACK and MUMPS call
# (Debian's alternatives): 3.9x faster factorizations than the reference BLAS on one core
# and threads that follow OMP_NUM_THREADS (BENCHMARKS.md, "Issue 16.5").
set -euo pipefail
cd "$(dirname "$0")/.."
packages=(build-essential cmake ninja-build pkg-config
          libeigen3-dev libyaml-cpp-dev nlohmann-json3-dev libcli11-dev zlib1g-dev
          libgtest-dev libgmock-dev libbenchmark-dev
          clang libclang-rt-14-dev valgrind
          python3 python3-numpy python3-vtk9 python3-matplotlib python3-yaml xvfb xauth
          python3-dev pybind11-dev python3-pytest
          python3-venv python3-pip python3-setuptools python3-wheel
          libsuitesparse-dev petsc-dev libopenmpi-dev openmpi-bin
          libopenblas0-openmp)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]})); then
  SUDO=""; [ "$(id -u)" -ne 0 ] && SUDO="sudo"
  echo "sectio setup: installing ${missing[*]}"
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq "${missing[@]}" >/dev/null
fi
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build build -j "$(nproc)"
