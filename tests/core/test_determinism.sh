#!/usr/bin/env bash
# Determinism and provenance, through the command line, on tests/data/small_press.json:
#  1. The same scene run twice on 2 threads writes byte-identical snapshot files and series.csv, and a
#     results.h5 whose every dataset and attribute is identical outside /run_info (date, wall time).
#  2. results.h5 records the scene text, version, commit and the settings used: the moisture-indexed
#     friction and bond yield strength there are the Table 4 values for the scene's 1.5 % moisture.
#  3. 1 thread against 2: the largest relative difference of the stress series stays below 1e-9
#     of the peak (what varies with the thread count is the order of floating-point additions only;
#     measured 9.4e-11 with contacts between bonded particles, 1.6e-13 without them: the bed's many
#     more contacts let round-off grow further), and the bonds (the scene's 8 granules hold 3,592, most of which yield) yield
#     and break alike.
#   tests/core/test_determinism.sh path/to/granupress      (PYTHON overrides /usr/bin/python3)
source "$(dirname "$0")/cli_test_prologue.sh"

for r in a b; do
  "$bin" run "$scene" --out "$tmp/$r" --threads 2 --quiet > "$tmp/$r.log" 2>&1 || { cat "$tmp/$r.log"; fail "run $r failed"; exit 1; }
done
"$bin" run "$scene" --out "$tmp/one" --threads 1 --quiet > "$tmp/one.log" 2>&1 || fail "the 1-thread run failed"

cmp -s "$tmp/a/series.csv" "$tmp/b/series.csv" || fail "series.csv differs between two identical runs"
for f in "$tmp"/a/snapshots/*.h5; do
  cmp -s "$f" "$tmp/b/snapshots/$(basename "$f")" || fail "snapshot $(basename "$f") differs between two identical runs"
done
"$py" - "$tmp" <<'PY' || fail "results.h5 contents or provenance"
import sys, json, h5py, numpy as np
d = sys.argv[1]
def items(f):
    out = {}
    def visit(name, obj):
        if name.startswith("run_info"):
            return
        for k, v in obj.attrs.items():
            out[name + "@" + k] = v
        if isinstance(obj, h5py.Dataset):
            out[name] = obj[()]
    for k, v in f.attrs.items():
        out["@" + k] = v
    f.visititems(visit)
    return out
with h5py.File(d + "/a/results.h5") as fa, h5py.File(d + "/b/results.h5") as fb:
    a, b = items(fa), items(fb)
    assert a.keys() == b.keys(), set(a) ^ set(b)
    for k in a:
        x, y = np.asarray(a[k]), np.asarray(b[k])
        same = x.shape == y.shape and (np.array_equal(x, y, equal_nan=True) if x.dtype.kind == "f" else np.array_equal(x, y))
        assert same, "differs: " + k
    print("ok: results.h5 identical outside /run_info (%d datasets and attributes)" % len(a))
    attrs = fa.attrs
    for key in ("scene_json", "scene_file", "granupress_version", "git_commit", "settings_used_json"):
        assert key in attrs, key
    json.loads(attrs["scene_json"])
    used = json.loads(attrs["settings_used_json"])
    # Table 4, dry group (w < 5 %): sliding friction 0.65 between granule materials, bond yield 2 MPa.
    assert abs(used["moisture"]["percent"] - 1.5) < 1e-12, used["moisture"]
    frictions = {round(i["sliding_friction"], 12) for i in used["interactions"]}
    assert 0.65 in frictions, frictions
    assert any(abs(m["yield_strength_Pa"] - 2e6) < 1e-6 for m in used["bond_materials"]), used["bond_materials"]
    assert used["time_step"]["chosen_s"] > 0 and used["mass_scale"] == 100
    print("ok: provenance: scene text, version %s, commit %s, settings used (friction %s, bond yield %.3g Pa)"
          % (attrs["granupress_version"], attrs["git_commit"], sorted(frictions), used["bond_materials"][0]["yield_strength_Pa"]))
with h5py.File(d + "/a/results.h5") as f2, h5py.File(d + "/one/results.h5") as f1:
    s2, s1 = f2["series/stress_Pa"][:], f1["series/stress_Pa"][:]
    n = min(len(s1), len(s2))
    rel = np.max(np.abs(s2[:n] - s1[:n])) / np.max(np.abs(s1[:n]))
    print("1 thread against 2: largest stress difference %.3g of the peak stress (%d rows)" % (rel, n))
    assert len(s1) == len(s2), (len(s1), len(s2))
    assert rel < 1e-9, rel
    b1 = {k: f1["series/" + k][:] for k in ("bonds_intact", "bonds_yielded", "bonds_broken")}
    b2 = {k: f2["series/" + k][:] for k in b1}
    assert b1["bonds_intact"][0] > 1000 and b1["bonds_yielded"][-1] > 1000, "not a bonded scene that yields"
    for k in b1:
        assert np.array_equal(b1[k], b2[k]), "1 and 2 threads differ in " + k
    print("ok: 1 and 2 threads: %d bonds, %d yielded, %d broken in both" % (b1["bonds_intact"][0], b1["bonds_yielded"][-1], b1["bonds_broken"][-1]))
PY
[ "$fails" -eq 0 ] && echo "PASS" || { echo "$fails failure(s)"; exit 1; }
