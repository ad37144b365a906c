#!/usr/bin/env bash
# Fuzz the scene parser and validator, then the particle and bond file readers, each for a bounded
# time with libFuzzer (clang 14 from Debian, libclang-rt-14-dev), under AddressSanitizer and
# UndefinedBehaviorSanitizer.
#   tests/fuzz/run_fuzz.sh [SECONDS=60 per target] [BUILD_DIR=build-fuzz]
# The scene corpus starts from every shipped scene and test scene, the CSV corpus from a small
# particle and bond file; new interesting inputs are kept in BUILD_DIR/fuzz-corpus(-csv). A finding (crash, leak, UB, an exception other than SceneError, a hang
# over 10 s) is written to tests/fuzz/regressions/ (csv-* for the CSV readers) and the script exits non-zero: commit that file,
# fix the bug; tests/scenes/test_fuzz_regressions.cpp then replays it in every test run.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/../.."
seconds="${1:-60}"
build="${2:-build-fuzz}"
cxx=$(command -v clang++-14 || command -v clang++ || true)
cc=$(command -v clang-14 || command -v clang || true)
[ -n "$cxx" ] || { echo "run_fuzz: needs clang++ (Debian: clang-14 libclang-rt-14-dev)"; exit 2; }
cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_C_COMPILER="$cc" -DCMAKE_CXX_COMPILER="$cxx" \
      -DGRANUPRESS_FUZZ=ON -DGRANUPRESS_NATIVE=OFF -DGRANUPRESS_DYSSOL=OFF -DGRANUPRESS_MPI=OFF > "$build.log" 2>&1 \
  || { cat "$build.log"; exit 1; }
cmake --build "$build" -j"$(nproc)" --target fuzz_scene fuzz_csv >> "$build.log" 2>&1 || { tail -30 "$build.log"; exit 1; }
corpus="$build/fuzz-corpus"
seeds="$build/fuzz-seeds"
mkdir -p "$corpus" "$seeds" "$corpus-csv" "$seeds-csv" tests/fuzz/regressions
# libFuzzer takes folders: the seeds are every shipped scene and test scene, and for the CSV readers
# a particle file and (after an empty line) a bond file, as MUSEN writes them.
find scenes tests/data -name '*.json' -exec cp {} "$seeds/" \;
printf 'id,x,y,z,radius,contact_radius,material\n0,0,0,0,0.0004,0.0004,Glass\n1,0.0008,0,0,0.0004,0.0004,Glass\n\nid,left,right,diameter,initial_length\n2,0,1,0.0006,0.000799999\n' \
  > "$seeds-csv/musen_pair.csv"
before=$(ls tests/fuzz/regressions | wc -l)
rc=0
for target in fuzz_scene fuzz_csv; do
  suffix=""; prefix=""
  [ "$target" = fuzz_csv ] && { suffix="-csv"; prefix="csv-"; }
  "$build/tests/fuzz/$target" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 -max_len=65536 \
    -artifact_prefix=tests/fuzz/regressions/$prefix -print_final_stats=1 "$corpus$suffix" "$seeds$suffix" > "$build/$target.log" 2>&1 || rc=$?
  echo "== $target"
  grep -E "^#[0-9]+.*DONE|stat::number_of_executed_units|stat::peak_rss_mb|ERROR|SUMMARY" "$build/$target.log" | tail -8
  [ "$rc" -eq 0 ] || break
done
after=$(ls tests/fuzz/regressions | wc -l)
if [ "$rc" -ne 0 ] || [ "$after" -ne "$before" ]; then
  tail -40 "$build/$target.log"
  echo "run_fuzz: finding(s) in tests/fuzz/regressions/ (exit $rc): commit them and fix the bug"
  exit 1
fi
echo "run_fuzz: no finding in $seconds s per target"
