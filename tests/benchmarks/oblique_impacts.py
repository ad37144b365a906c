#!/usr/bin/env python3
"""Rebound of oblique impacts on a rigid plane against the impact angle: the tangential velocity
ratio vt'/vt and the spin w'R/v, explicit (tc/200) and CVODE, with the sliding branch of
rigid-body theory drawn beside them (the benchmarks' oblique test, Chung & Ooi 2011).

  tests/benchmarks/oblique_impacts.py BUILD_DIR OUT_DIR

runs the test case that writes the points (GP_OBLIQUE_CSV) and draws OUT_DIR/oblique_impacts.png.
"""
import csv
import os
import subprocess
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def main():
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    build, out = sys.argv[1], sys.argv[2]
    os.makedirs(out, exist_ok=True)
    path = os.path.join(out, "oblique_impacts.csv")
    exe = os.path.join(build, "tests", "test_contact")
    if not os.path.exists(exe):
        sys.exit(f"oblique_impacts.py: {exe} not found: build first (cmake --build {build})")
    env = dict(os.environ, GP_OBLIQUE_CSV=path)
    subprocess.run([exe, "Oblique impacts on a rigid plane*"], check=True, env=env, stdout=subprocess.DEVNULL)
    rows = list(csv.DictReader(open(path)))
    a = [float(r["angle_deg"]) for r in rows]
    col = lambda k: [float(r[k]) for r in rows]  # noqa: E731
    fig, ax = plt.subplots(1, 2, figsize=(10, 4))
    ax[0].plot(a, col("vt_ratio_cvode"), "k-", label="CVODE reference")
    ax[0].plot(a, col("vt_ratio_explicit"), "o", mfc="none", label="explicit, dt = tc/200")
    slide = [(x, y) for x, y in zip(a, col("vt_ratio_sliding")) if y > -1]
    ax[0].plot([x for x, _ in slide], [y for _, y in slide], "r--", label="sliding: 1 - mu (1 + e) / tan(angle)")
    ax[0].set_ylim(-0.2, 1.05)
    ax[0].set_xlabel("impact angle from the normal [deg]")
    ax[0].set_ylabel("tangential velocity ratio vt' / vt")
    ax[1].plot(a, col("w_R_over_v_cvode"), "k-", label="CVODE reference")
    ax[1].plot(a, col("w_R_over_v_explicit"), "o", mfc="none", label="explicit, dt = tc/200")
    ax[1].plot(a, col("w_R_over_v_sliding"), "r--", label="sliding: 5 mu (1 + e) vn / (2 v)")
    ax[1].set_ylim(0, None)
    ax[1].set_xlabel("impact angle from the normal [deg]")
    ax[1].set_ylabel("rebound spin w' R / v")
    for x in ax:
        x.legend(fontsize=8)
        x.grid(alpha=0.3)
    fig.suptitle("Aluminium-oxide sphere (R 2.5 mm) on a rigid plane at 3.9 m/s, mu 0.092, e 0.98")
    fig.tight_layout()
    png = os.path.join(out, "oblique_impacts.png")
    fig.savefig(png, dpi=110)
    print(f"wrote {png} ({len(rows)} angles)")


if __name__ == "__main__":
    main()
