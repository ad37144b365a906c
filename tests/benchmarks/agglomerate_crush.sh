#!/usr/bin/env bash
# Time per step of MUSEN's agglomerate crush (scenes/granule/musen_agglomerate_crush.json: 5,696
# spheres, 18,802 elastic-plastic bonds, contacts between bonded particles on) on 1 and 2 threads,
# for one build or two builds interleaved round by round (the machine's noise hits both alike).
#
#   tests/benchmarks/agglomerate_crush.sh BIN [OLD_BIN] [ROUNDS] [DISPLACEMENT_M]
#
# DISPLACEMENT_M (default 0.0004, 20,000 steps) shortens the crush; 0.004 is the whole scene.
# Prints one line per run and the medians in ms per step.
set -euo pipefail
bin=$(realpath "$1")
old=${2:+$(realpath "$2")}
rounds=${3:-3}
disp=${4:-0.0004}
root=$(cd "$(dirname "$0")/../.." && pwd)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
python3 - "$root" "$work/crush.json" "$disp" <<'EOF'
import json, sys
root, out, disp = sys.argv[1], sys.argv[2], float(sys.argv[3])
d = json.load(open(f"{root}/scenes/granule/musen_agglomerate_crush.json"))
d["crush"]["max_displacement_m"] = disp
for key in ("particles", "bonds"):
    d[key]["file"] = f"{root}/data/musen_agglomerate/" + d[key]["file"].split("/")[-1]
d["output"] = {"series_interval_s": 1e-5, "snapshot_interval_s": 1.0}
json.dump(d, open(out, "w"))
EOF
steps=$(python3 -c "print(round($disp / 1.0 / 2e-8))")
declare -A times
for r in $(seq 1 "$rounds"); do
  for label in new old; do
    b=$bin; [ "$label" = old ] && b=$old
    [ -z "$b" ] && continue
    for t in 1 2; do
      s=$( { /usr/bin/time -f "%e" "$b" run "$work/crush.json" --out "$work/out" --threads "$t" --quiet >/dev/null; } 2>&1 | tail -1)
      ms=$(python3 -c "print(f'{1000 * $s / $steps:.3f}')")
      echo "round $r $label threads=$t wall_s=$s ms_per_step=$ms"
      times[$label.$t]+="$ms "
    done
  done
done
for key in "${!times[@]}"; do
  python3 -c "import statistics, sys; v = [float(x) for x in sys.argv[2].split()]; print(f'median {sys.argv[1]}: {statistics.median(v):.3f} ms per step over {len(v)} rounds')" "$key" "${times[$key]}"
done | sort
