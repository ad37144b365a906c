#!/usr/bin/env python3
"""Order of convergence of granupress's integrator against SUNDIALS CVODE reference solutions.

Runs the reference tests (tests/models/test_reference_solutions.cpp) with GP_CONVERGENCE_CSV set,
then plots error against time step on log-log axes with slopes 1 and 2 for comparison. The cases
with history (friction, elastic-plastic bonds) measure the state error: the largest of position
error over travel, velocity error and r |dw| over the initial speed (and, for the granule, the
plastic strains' error over the largest plastic strain).
    tests/benchmarks/convergence.py BUILD_DIR OUT_DIR
Writes OUT_DIR/convergence.csv and OUT_DIR/convergence.png; prints the fitted orders.
"""
import csv
import os
import subprocess
import sys

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

build, out = sys.argv[1], sys.argv[2]
os.makedirs(out, exist_ok=True)
path = os.path.join(out, "convergence.csv")
if os.path.exists(path):
    os.remove(path)
here = os.path.dirname(os.path.abspath(__file__))
subprocess.run([os.path.join(build, "tests", "test_reference")], check=True, cwd=os.path.join(here, "..", ".."),
               env=dict(os.environ, GP_CONVERGENCE_CSV=path), stdout=subprocess.DEVNULL)
cases = {}
for row in csv.DictReader(open(path)):
    cases.setdefault(row["case"], []).append((float(row["fraction_of_limit"]), float(row["relative_error"]), row["in_fit"] == "1"))
labels = {"bonded_chain": "bonded chain, axial (smooth forces)", "hertz_impact_e1": "Hertz impact, e = 1",
          "hertz_impact_e0.5": "Hertz impact, e = 0.5 (viscous damping)",
          "oblique_friction_e1": "oblique impact, friction 0.3, e = 1 (stick, slide)",
          "oblique_friction_e0.5": "oblique impact, friction 0.3, e = 0.5",
          "bonded_granule_plastic": "bonded granule on a wall (bonds yield, unload)"}
fig, ax = plt.subplots(figsize=(7.2, 5.4))
for name, pts in cases.items():
    f = np.array([p[0] for p in pts])
    e = np.array([p[1] for p in pts])
    fit = np.array([p[2] for p in pts])
    order = np.polyfit(np.log(f[fit]), np.log(e[fit]), 1)[0]
    near = lambda x: e[np.argmin(np.abs(np.log(f / x)))]
    at = ", ".join(f"{x:g}: {near(x):.3g}" for x in (1.0, 0.3, 0.2) if np.min(np.abs(np.log(f / x))) < 0.01)
    print(f"{name}: order {order:.2f} (fitted at or below {f[fit].max():g} of the limit); error at {at}")
    ax.loglog(f, e, "o-", label=f"{labels.get(name, name)}: order {order:.2f}")
f = np.array([0.0125, 1.0])
for p, style in ((1, ":"), (2, "--")):
    ax.loglog(f, 1e-3 * (f / 0.1) ** p, "k" + style, lw=0.8, label=f"slope {p}")
for x, what in ((0.3, "bonded scenes"), (1.0, "silos, shear cells")):
    ax.axvline(x, color="0.5", lw=0.8, ls="-.")
    ax.text(x, ax.get_ylim()[0] * 1.3, " " + what, rotation=90, fontsize=7, color="0.35", va="bottom", ha="right")
ax.set_xlabel("time step / stable limit")
ax.set_ylabel("error (position / travel; with history: state, see the test)")
ax.set_title("velocity Verlet against CVODE (same force code)")
ax.grid(True, which="both", alpha=0.3)
ax.legend(fontsize=8)
fig.tight_layout()
fig.savefig(os.path.join(out, "convergence.png"), dpi=120)
print("wrote", os.path.join(out, "convergence.png"))
