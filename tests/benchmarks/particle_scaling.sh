#!/usr/bin/env bash
# Cost against particle count: the bench's dense die bed (granupress bench --what contacts) at
# 10k, 20k, 40k and 160k spheres, each settled once in a die scaled by (N / 20000)^(1/3) so that all
# beds have the same shape, timed in interleaved rounds (one run of each count per round, so that
# the counts share the machine's noise); prints the median time per step and particle-steps per
# second of each count. Settling the 160k bed took 53 min on one core, once.
# usage: tests/benchmarks/particle_scaling.sh [BUILD_DIR=build] [ROUNDS=3] [STEPS=1000] [THREADS=1] [COUNTS="10000 20000 40000 160000"]
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
build="${1:-$root/build}"; rounds="${2:-3}"; steps="${3:-1000}"; threads="${4:-1}"
counts="${5:-10000 20000 40000 160000}"
for n in $counts; do   # settle and cache each bed once
  [ -f "$build/bench_bed_$n.csv" ] || "$build/granupress" bench --what contacts --particles "$n" --bed "$build/bench_bed_$n.csv" \
    --repeats 1 --steps 10 --threads "$threads"
done
declare -A secs contacts
for r in $(seq "$rounds"); do
  for n in $counts; do
    line=$("$build/granupress" bench --what contacts --particles "$n" --bed "$build/bench_bed_$n.csv" --repeats 1 \
      --steps "$steps" --threads "$threads" | grep '^granupress')
    echo "round $r: $line"
    secs[$n]+="$(sed -E 's/.*median_seconds=([0-9.e+-]+).*/\1/' <<<"$line") "
    contacts[$n]="$(sed -E 's/.* contacts=([0-9.e+-]+).*/\1/' <<<"$line")"
  done
done
median() { tr ' ' '\n' | grep -v '^$' | sort -g | awk '{a[NR]=$1} END {print a[int((NR+1)/2)]}'; }
echo "| particles | contacts | time per step | particle-steps/s |"
echo "|---|---|---|---|"
for n in $counts; do
  m=$(median <<<"${secs[$n]}")
  awk -v n="$n" -v m="$m" -v s="$steps" -v c="${contacts[$n]}" 'BEGIN { printf "| %d | %.0f | %.3g ms | %.3g |\n", n, c, 1e3 * m / s, n * s / m }'
done
