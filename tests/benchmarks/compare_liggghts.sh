#!/usr/bin/env bash
# Side-by-side throughput of granupress and LIGGGHTS 3.8 on the same settled die bed (20,000 spheres,
# same time step, same punch motion, same number of cores), runs interleaved to share the machine's
# noise; prints medians and their ratio.
# usage: tests/benchmarks/compare_liggghts.sh [BUILD_DIR=build] [ROUNDS=5] [STEPS=2000]
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
build="${1:-$root/build}"; rounds="${2:-5}"; steps="${3:-2000}"
gp="$build/granupress"
bed_csv="$build/bench_bed_20000.csv"; bed_data="$build/bench_bed_20000.data"
command -v liggghts >/dev/null || { echo "compare_liggghts.sh: install the Debian package liggghts" >&2; exit 1; }
"$gp" bench --repeats 1 --steps 10 --threads 1 --bed "$bed_csv" --lammps-data "$bed_data" >/dev/null
declare -A t
for procs in 1 2; do
  for r in $(seq "$rounds"); do
    g=$("$gp" bench --what contacts --repeats 1 --steps "$steps" --threads "$procs" --bed "$bed_csv" | grep '^granupress')
    l=$("$root/tests/benchmarks/liggghts/run_liggghts.sh" "$bed_data" "$steps" "$procs" 2>/dev/null)
    t[gp_$procs]+="$(sed -E 's/.*median_seconds=([0-9.e+-]+).*/\1/' <<<"$g") "
    t[lg_$procs]+="$(sed -E 's/.*seconds=([0-9.e+-]+) .*/\1/' <<<"$l") "
    echo "round $r procs $procs: $g"
    echo "round $r procs $procs: $l"
  done
done
median() { tr ' ' '\n' | grep -v '^$' | sort -g | awk '{a[NR]=$1} END {print a[int((NR+1)/2)]}'; }
for procs in 1 2; do
  g=$(median <<<"${t[gp_$procs]}"); l=$(median <<<"${t[lg_$procs]}")
  awk -v g="$g" -v l="$l" -v p="$procs" -v s="$steps" 'BEGIN {
    printf "cores=%d  granupress median %.3f s (%.3g particle-steps/s)  LIGGGHTS median %.3f s (%.3g particle-steps/s)  ratio %.2f\n",
      p, g, 20000*s/g, l, 20000*s/l, l/g }'
done
