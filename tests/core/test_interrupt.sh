#!/usr/bin/env bash
# Signals and crashes, through the command line, on tests/data/small_press.json (seconds):
#  1. SIGTERM and SIGINT during a run: exit 143 / 130, the message says how to resume, a checkpoint and
#     a readable results.h5 (summary "interrupted") are left; `granupress resume` finishes the run, and
#     its series.csv is byte-identical to that of the run left alone.
#  3. (below 2.) SIGTERM during a sweep: every run under way writes its checkpoint and resumes.
#  2. kill -9 at random moments (flushing every 0.02 s, a snapshot every few steps): results.h5 opens
#     (in SWMR mode while the run was writing it, core/io/LiveSeriesFile.hpp; as any file once it had
#     ended), every series has the same length (one rows x columns dataset in the live file) and the
#     provenance is there, every snapshot file (and
#     every snapshot link of a finished file) opens, and every complete line of series.csv is a row
#     (an append cut by the kill may leave one last line without its newline).
#   tests/core/test_interrupt.sh path/to/granupress      (PYTHON overrides /usr/bin/python3)
source "$(dirname "$0")/cli_test_prologue.sh"

"$bin" run "$scene" --out "$tmp/whole" --threads 1 --quiet > "$tmp/whole.log" 2>&1 || { cat "$tmp/whole.log"; fail "the uninterrupted run failed"; exit 1; }

# Waits until the run has written its first progress flush, then sends the signal.
interrupt() {  # signal name, expected exit code
  local sig=$1 want=$2 dir=$tmp/$1
  "$bin" run "$scene" --out "$dir" --threads 1 > "$tmp/$sig.log" 2>&1 &
  local pid=$!
  for _ in $(seq 1 200); do grep -q "step" "$tmp/$sig.log" 2>/dev/null && break; sleep 0.05; done
  sleep 1
  kill -"$sig" "$pid"
  wait "$pid"
  local rc=$?
  [ "$rc" -eq "$want" ] || fail "$sig: exit code $rc, expected $want"
  grep -q "continue with:  granupress resume $dir" "$tmp/$sig.log" || fail "$sig: no resume instruction in the output"
  [ -f "$dir/checkpoint.h5" ] || fail "$sig: no checkpoint"
  "$py" - "$dir/results.h5" <<'PY' || fail "$sig: results.h5 after the signal is not readable or not marked interrupted"
import sys, h5py
with h5py.File(sys.argv[1], "r") as f:
    assert f["summary"].attrs["interrupted"] == 1
    assert len(f["series/time_s"]) > 1
PY
  "$bin" resume "$dir" --quiet > "$tmp/$sig.resume.log" 2>&1 || { cat "$tmp/$sig.resume.log"; fail "$sig: resume failed"; return; }
  cmp -s "$tmp/whole/series.csv" "$dir/series.csv" || fail "$sig: the resumed run's series.csv differs from the uninterrupted run's"
  echo "ok: $sig -> exit $rc, resumed, series identical"
}
interrupt TERM 143
interrupt INT 130

# 3. SIGTERM to a sweep of two runs on two worker processes: each run under way writes its
#    checkpoint (the workers inherit the handlers), the sweep reports them stopped, and each resumes
#    to the end.
printf '{"base_scene": "%s", "parameters": [{"path": "/moisture/value_percent", "values": [1.5, 12.5]}], "combine": "zip", "threads_per_run": 1}\n' \
  "$scene" > "$tmp/sweep.json"
"$bin" sweep "$tmp/sweep.json" --out "$tmp/sweep" --processes 2 > "$tmp/sweep.log" 2>&1 &
spid=$!
for _ in $(seq 1 200); do [ -s "$tmp/sweep/run_0/series.csv" ] && [ -s "$tmp/sweep/run_1/series.csv" ] && break; sleep 0.05; done
sleep 1
pkill -TERM -P "$spid"  # the workers, as a terminal's Ctrl-C reaches the whole group
wait "$spid"
grep -q "exit code 143" "$tmp/sweep.log" || fail "sweep: the runs were not reported stopped by the signal"
for k in 0 1; do
  [ -f "$tmp/sweep/run_$k/checkpoint.h5" ] || fail "sweep: run $k left no checkpoint"
  "$bin" resume "$tmp/sweep/run_$k" --quiet > "$tmp/resume_sweep_$k.log" 2>&1 || fail "sweep: run $k did not resume to its end"
done

# kill -9: a scene that flushes and snapshots often, so that kills land inside writes.
"$py" - "$scene" "$tmp/often.json" "$here/../../core/io" <<'PY'
import json, sys
sys.path.insert(0, sys.argv[3])
from scene_include import load_resolved  # the scene's shared tables (data/), so that the copy needs no other file
j = load_resolved(sys.argv[1])
j["output"] = {"series_interval_s": 1e-6, "snapshot_interval_s": 2e-5, "progress_interval_s": 0.02}
json.dump(j, open(sys.argv[2], "w"))
PY
for k in $(seq 1 8); do
  dir=$tmp/kill$k
  "$bin" run "$tmp/often.json" --out "$dir" --threads 1 > /dev/null 2>&1 &
  pid=$!
  # A random moment between 0.3 and 2.3 s.
  sleep "$(awk -v s="$RANDOM" 'BEGIN { srand(s); printf "%.3f", 0.3 + 2 * rand() }')"
  kill -9 "$pid" 2>/dev/null
  wait "$pid" 2>/dev/null
  "$py" - "$dir" <<'PY' || fail "kill -9 number $k left unreadable results in $dir"
import sys, csv, glob, io, h5py
d = sys.argv[1]
try:
    f = h5py.File(d + "/results.h5", "r")
    live = False
except OSError:  # killed while it wrote in SWMR mode
    f = h5py.File(d + "/results.h5", "r", libver="latest", swmr=True)
    live = True
with f:
    if live:  # one rows x columns dataset while the run goes
        names = f["series/data"].attrs["columns"]
        names = names.decode() if isinstance(names, bytes) else str(names)
        assert f["series/data"].shape[1] == len(names.split("\n"))
        lengths = {f["series/data"].shape[0]}
    else:
        lengths = {len(f["series"][c]) for c in f["series"]}
    assert len(lengths) == 1 and min(lengths) >= 1, lengths
    if not live:
        for s in f["snapshots"]:
            assert f["snapshots"][s]["position_m"].shape[1] == 3
    assert "scene_json" in f.attrs and "settings_used_json" in f.attrs
for path in glob.glob(d + "/snapshots/*.h5"):
    with h5py.File(path, "r") as g:
        assert g["position_m"].shape[1] == 3, path
text = open(d + "/series.csv").read()
complete = text[: text.rfind("\n") + 1]
rows = list(csv.reader(io.StringIO(complete)))
assert len(rows) >= 2 and all(len(r) == len(rows[0]) for r in rows)
print("ok: kill -9 after", lengths.pop(), "rows", "(live file)" if live else "(finished file)", ",", len(rows) - 1, "in series.csv")
PY
done

[ "$fails" -eq 0 ] && echo "PASS" || { echo "$fails failure(s)"; exit 1; }
