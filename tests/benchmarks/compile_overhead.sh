#!/usr/bin/env bash
# What the bond machinery costs a scene without bonds: the same dense die bed of loose spheres
# (granupress bench: 20,000 spheres, Hertz-Mindlin, punch moving) timed with the normal build and
# with a build whose time step has the bond loop and the bonded-pair check compiled out
# (-DGRANUPRESS_BONDS=OFF), rounds interleaved to share the machine's noise; prints each build's
# median and the ratio. (Moisture is applied once at set-up: nothing of it runs per step.)
# usage: tests/benchmarks/compile_overhead.sh [BUILD_DIR=build] [ROUNDS=9] [STEPS=2000] [THREADS=1]
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
build="${1:-$root/build}"; rounds="${2:-9}"; steps="${3:-2000}"; threads="${4:-1}"
nob="$build-nobonds"
cmake -S "$root" -B "$nob" -DCMAKE_BUILD_TYPE=Release -DGRANUPRESS_BONDS=OFF >/dev/null
cmake --build "$nob" --target granupress -j "$(nproc)" >/dev/null
bed="$build/bench_bed_20000.csv"
"$build/granupress" bench --repeats 1 --steps 10 --threads 1 --bed "$bed" >/dev/null   # settles and caches the bed once
with="" without=""
for r in $(seq "$rounds"); do
  a=$("$build/granupress" bench --what contacts --repeats 1 --steps "$steps" --threads "$threads" --bed "$bed" | grep '^granupress')
  b=$("$nob/granupress" bench --what contacts --repeats 1 --steps "$steps" --threads "$threads" --bed "$bed" | grep '^granupress')
  with+="$(sed -E 's/.*median_seconds=([0-9.e+-]+).*/\1/' <<<"$a") "
  without+="$(sed -E 's/.*median_seconds=([0-9.e+-]+).*/\1/' <<<"$b") "
  echo "round $r: with bonds compiled in: $a"
  echo "round $r: bonds compiled out:     $b"
done
median() { tr ' ' '\n' | grep -v '^$' | sort -g | awk '{a[NR]=$1} END {print a[int((NR+1)/2)]}'; }
w=$(median <<<"$with"); o=$(median <<<"$without")
# The ratio of each round's pair too: the two runs of a round share the machine's state of the moment.
r=$(paste <(tr ' ' '\n' <<<"$with" | grep -v '^$') <(tr ' ' '\n' <<<"$without" | grep -v '^$') | awk '{print $1 / $2}' | median)
awk -v w="$w" -v o="$o" -v r="$r" -v n="$rounds" -v t="$threads" 'BEGIN {
  printf "threads=%d rounds=%d  median with bonds compiled in %.3f s, compiled out %.3f s: the normal build takes %+.1f %% (median of the rounds'"'"' ratios: %+.1f %%)\n",
    t, n, w, o, 100 * (w / o - 1), 100 * (r - 1) }'
