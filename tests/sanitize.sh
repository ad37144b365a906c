#!/usr/bin/env bash
# The fast tests again under AddressSanitizer and UndefinedBehaviorSanitizer, in build-asan
# (the long physics runs and the end-to-end runs are left out: several times slower under ASan,
# and they exercise the same code (CI's whole run was 2,684 s of its 45 minutes before the last
# three were added here); so is the ParaView test, whose work is pvpython's).   tests/sanitize.sh [BUILD_DIR=build-asan]
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
build="${1:-build-asan}"
cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DGRANUPRESS_SANITIZE=ON -DGRANUPRESS_DYSSOL=OFF > "$build.log" 2>&1 \
  || { cat "$build.log"; exit 1; }
cmake --build "$build" -j"$(nproc)" >> "$build.log" 2>&1 || { tail -40 "$build.log"; exit 1; }
slow="2D silo|Flat-bottomed 3D silo|Clumps poured|Settled bed|Beds sliding|keeps its energy|Porcelain pressing|quasi-static line|recovers a known|measured summary values|while it writes|[Ss]weep|Plot script|Rolling resistance|unstable stops|Granule bed scene|paper|stopped and resumed|Signals stop|Identical runs|Confined compression|ParaView reads|Direct shear in the 2D box|Bonded granule variants|A silo stopped during|Direct shear: frictionless"
cd "$build"
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 ctest --output-on-failure -E "$slow|MPI ranks"
# OpenMPI's own start-up allocations (in plugins it unloads at MPI_Finalize) are reported as leaks
# of unknown modules: the MPI test runs with leak detection off, everything else still checked.
ASAN_OPTIONS=detect_leaks=0:abort_on_error=1 ctest --output-on-failure -R "MPI ranks"
