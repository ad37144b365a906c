#!/usr/bin/env bash
# granupress set-up: installs the Debian packages it needs (when missing), builds in Release, and
# runs the default scene. Usage:
#   ./setup.sh            install + build + run the default scene (porcelain die pressing)
#   ./setup.sh --test     install + build + run the test suite (ctest)
#   ./setup.sh --build    install + build only
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")"
mode="${1:-run}"

# Debian packages: compiler and CMake, the libraries, and the tools the tests and benchmarks use.
packages=(build-essential cmake git libeigen3-dev libsundials-dev libhdf5-dev hdf5-tools nlohmann-json3-dev
          catch2 libcli11-dev libomp-dev libopenmpi-dev openmpi-bin python3-matplotlib python3-h5py python3-numpy
          libnlopt-cxx-dev libboost-dev dyssol libdyssol-dev clang-14 libclang-rt-14-dev)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "setup: installing ${missing[*]}"
  sudo_cmd=""
  [ "$(id -u)" -ne 0 ] && sudo_cmd="sudo"
  $sudo_cmd apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo_cmd apt-get install -y -qq "${missing[@]}"
fi

cmake -S . -B build -DCMAKE_BUILD_TYPE=Release > build.log 2>&1 || { cat build.log; exit 1; }
# The build's own status (not grep's, nor the pipeline's under pipefail, which `|| true` would hide).
set +e
cmake --build build -j"$(nproc)" 2>&1 | tee -a build.log | grep -E "error|warning"
build_status=${PIPESTATUS[0]}
set -e
[ "$build_status" -eq 0 ] || { echo "setup: build failed (exit $build_status), see build.log"; exit 1; }

case "$mode" in
  # Tests run one at a time: each one uses all cores through OpenMP.
  --test) cd build && ctest --output-on-failure ;;
  --build) echo "setup: built build/granupress" ;;
  *) ./build/granupress run scenes/porcelain/bulk_bed_default.json --out out/porcelain ;;
esac
