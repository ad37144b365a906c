#!/usr/bin/env bash
# Cost per step of a bonded porcelain bed against its size: the paper-scale scene
# (scenes/porcelain/paper_scale.json, 50 granules) with granules of about 1,000, 4,000 and 16,000
# primary particles (about 50k, 200k and 800k particles), each run STEPS steps from the start of
# pressing and stopped (--stop-at-step). Prints each run's time per step, its phases' shares and
# its memory (the summary's "time per step" and "memory" lines).
#
#   tests/benchmarks/bonded_scaling.sh BIN [STEPS] [THREADS] [TARGETS...]
set -euo pipefail
bin=$(realpath "$1")
steps=${2:-200}
threads=${3:-2}
shift $(( $# < 3 ? $# : 3 ))
targets=("$@")
[ ${#targets[@]} -eq 0 ] && targets=(915 3660 14630)
root=$(cd "$(dirname "$0")/../.." && pwd)
work=$(mktemp -d)
trap 'rm -rf "$work"; rm -f "$root"/scenes/porcelain/.bonded_scaling_*.json' EXIT
for t in "${targets[@]}"; do
  python3 - "$root/scenes/porcelain/paper_scale.json" "$work/scene_$t.json" "$t" <<'PY'
import json, sys
src, out, target = sys.argv[1], sys.argv[2], int(sys.argv[3])
d = json.load(open(src))
d["particles"]["granule_bed"]["types"][0]["granule"]["target_count"] = target
d["output"] = {"series_interval_s": 1.0, "snapshot_interval_s": 1.0}
json.dump(d, open(out, "w"))
PY
  # Includes and data paths are relative to the scene's folder: run a copy placed there.
  cp "$work/scene_$t.json" "$root/scenes/porcelain/.bonded_scaling_$t.json"
  echo "== granules of target_count $t"
  "$bin" run "$root/scenes/porcelain/.bonded_scaling_$t.json" --out "$work/out_$t" --threads "$threads" --quiet \
      --stop-at-step "$steps" 2>&1 | grep -E "^(particles|bonds) |time per step|memory:" || true
  rm -f "$root/scenes/porcelain/.bonded_scaling_$t.json"
done
