#!/usr/bin/python3
"""Run time against error for a sweep over an accuracy knob (mass scaling, time step, punch speed).

    tests/benchmarks/sweep_error.py SWEEP_DIR [--reference K] [--window 0.15 0.60] [--stress 25e6]

Reads SWEEP_DIR/sweep.csv and each run's SWEEP_DIR/run_<k>/series.csv. The reference is run K
(default 0: the finest setting first in the sweep file). For every run it prints:
  - the relative L2 difference of its stress-strain curve from the reference over the strain
    window (both curves interpolated on 200 strains of the window):  ||s - s_ref|| / ||s_ref||
  - the relative difference of the green density (wet) where the stress first reaches --stress
  - its wall time and the speed-up over the reference.
Writes SWEEP_DIR/error.csv and, with matplotlib, SWEEP_DIR/error.png (error against wall time).
"""
import argparse
import csv
import math
import os
import sys


def read_series(path):
    with open(path) as f:
        rows = list(csv.DictReader(f))
    strain = [float(r["strain"]) for r in rows if r["phase"] == "1"]
    stress = [float(r["stress_Pa"]) for r in rows if r["phase"] == "1"]
    rho = [float(r["green_density_wet_kg_m3"]) for r in rows if r["phase"] == "1"]
    return strain, stress, rho


def interp(x, xs, ys):
    if x <= xs[0]:
        return ys[0]
    for i in range(1, len(xs)):
        if xs[i] >= x:
            t = (x - xs[i - 1]) / (xs[i] - xs[i - 1]) if xs[i] > xs[i - 1] else 1.0
            return ys[i - 1] + t * (ys[i] - ys[i - 1])
    return ys[-1]


def density_at(stress_level, strain, stress, rho):
    for i in range(1, len(stress)):
        if stress[i] >= stress_level:
            t = (stress_level - stress[i - 1]) / (stress[i] - stress[i - 1]) if stress[i] > stress[i - 1] else 1.0
            return rho[i - 1] + t * (rho[i] - rho[i - 1])
    return float("nan")


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("dir")
    ap.add_argument("--reference", type=int, default=0)
    ap.add_argument("--window", type=float, nargs=2, default=[0.15, 0.60])
    ap.add_argument("--stress", type=float, default=25e6)
    a = ap.parse_args()
    with open(os.path.join(a.dir, "sweep.csv")) as f:
        table = list(csv.DictReader(f))
    if not table:
        sys.exit(f"{a.dir}/sweep.csv: no runs")
    params = [c for c in table[0] if c.startswith("/")]
    runs = {}
    for row in table:
        k = int(row["run"])
        if row["exit_code"] != "0":
            print(f"run {k}: exit code {row['exit_code']}, left out", file=sys.stderr)
            continue
        runs[k] = (row, read_series(os.path.join(a.dir, f"run_{k}", "series.csv")))
    ref_row, (e0, s0, r0) = runs[a.reference]
    lo, hi = a.window
    grid = [lo + (hi - lo) * i / 199 for i in range(200)]
    ref = [interp(x, e0, s0) for x in grid]
    ref_norm = math.sqrt(sum(v * v for v in ref))
    rho_ref = density_at(a.stress, e0, s0, r0)
    out = []
    for k, (row, (e, s, r)) in sorted(runs.items()):
        cur = [interp(x, e, s) for x in grid]
        l2 = math.sqrt(sum((u - v) ** 2 for u, v in zip(cur, ref))) / ref_norm
        rho = density_at(a.stress, e, s, r)
        drho = (rho - rho_ref) / rho_ref if rho_ref == rho_ref and rho == rho else float("nan")
        wall = float(row["wall_s"])
        out.append({"run": k, **{p: row[p] for p in params}, "stress_rel_L2": l2, "density_rel_error": drho,
                    "wall_s": wall, "speedup": float(ref_row["wall_s"]) / wall})
    cols = list(out[0].keys())
    with open(os.path.join(a.dir, "error.csv"), "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=cols)
        w.writeheader()
        w.writerows(out)
    print(" ".join(f"{c:>22}" for c in cols))
    for o in out:
        print(" ".join(f"{o[c]:>22.4g}" if isinstance(o[c], float) else f"{o[c]:>22}" for c in cols))
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        fig, ax = plt.subplots(figsize=(6, 4))
        ax.loglog([o["wall_s"] for o in out], [max(o["stress_rel_L2"], 1e-6) for o in out], "o-")
        for o in out:
            ax.annotate(", ".join(f"{o[p]}" for p in params), (o["wall_s"], max(o["stress_rel_L2"], 1e-6)), fontsize=8)
        ax.axhline(0.02, color="tab:red", ls="--", lw=1, label="2 % budget")
        ax.set_xlabel("wall time (s)")
        ax.set_ylabel(f"stress-strain error, rel. L2 over {lo:g}-{hi:g}")
        ax.set_title(f"run time against error ({', '.join(params)})")
        ax.legend()
        fig.tight_layout()
        fig.savefig(os.path.join(a.dir, "error.png"), dpi=120)
        print(os.path.join(a.dir, "error.png"))
    except ImportError:
        pass


if __name__ == "__main__":
    main()
