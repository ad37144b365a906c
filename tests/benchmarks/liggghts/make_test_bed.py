#!/usr/bin/env python3
"""Write a test packing for the die-compaction benchmark as a LIGGGHTS data file.

Usage: make_test_bed.py N OUT [--spacing MM] [--jitter MM] [--seed S]

N spheres (diameter 1.0 mm, density 2500 kg/m3) are put on a simple-cubic
lattice (spacing 1.0 mm by default) inside the die (cylinder, axis z, radius
12.5 mm, floor z=0), filled layer by layer from the floor up; the top layer
may be partial (its sites are taken in a seeded random order).  Each
coordinate is displaced by a uniform random offset in [-jitter/2, +jitter/2]
(jitter 0.02 mm by default), so neighbour pairs have overlaps or gaps of up
to `jitter` (typically a few um).  Nobody overlaps the floor or the die wall.

Output (SI units, atom_style granular/sphere):
    id type diameter density x y z
Standard library only.
"""
import math
import random
import sys

R_DIE = 0.0125     # m
DIAM = 1.0e-3      # m
DENS = 2500.0      # kg/m3


def main(argv):
    args = [a for a in argv[1:]]
    opts = {"--spacing": "1.0", "--jitter": "0.02", "--seed": "12345"}
    pos = []
    i = 0
    while i < len(args):
        if args[i] in opts:
            opts[args[i]] = args[i + 1]
            i += 2
        else:
            pos.append(args[i])
            i += 1
    if len(pos) != 2:
        sys.stderr.write(__doc__)
        return 2
    n = int(pos[0])
    out = pos[1]
    s = float(opts["--spacing"]) * 1e-3
    jit = float(opts["--jitter"]) * 1e-3
    rng = random.Random(int(opts["--seed"]))
    r = 0.5 * DIAM

    # lattice sites of one layer that keep the sphere inside the die
    rmax = R_DIE - r - 0.5 * jit * math.sqrt(2.0)
    kmax = int(rmax / s) + 1
    layer = []
    for j in range(-kmax, kmax + 1):
        for i in range(-kmax, kmax + 1):
            x, y = i * s, j * s
            if math.hypot(x, y) <= rmax:
                layer.append((x, y))
    per_layer = len(layer)
    nlayers = (n + per_layer - 1) // per_layer

    z0 = r + 0.5 * jit   # first layer: no floor overlap even with jitter
    atoms = []
    for k in range(nlayers):
        sites = list(layer)
        left = n - len(atoms)
        if left < per_layer:
            rng.shuffle(sites)
            sites = sites[:left]
            sites.sort(key=lambda p: (p[1], p[0]))
        z = z0 + k * s
        for (x, y) in sites:
            atoms.append((x + rng.uniform(-0.5, 0.5) * jit,
                          y + rng.uniform(-0.5, 0.5) * jit,
                          z + rng.uniform(-0.5, 0.5) * jit))

    ztop = max(a[2] for a in atoms) + r
    m = 1.0e-3  # box margin (m); the punch plate is 26 mm wide
    with open(out, "w") as f:
        f.write("LIGGGHTS data file: %d spheres, test bed for die compaction "
                "(make_test_bed.py, seed %s)\n\n" % (n, opts["--seed"]))
        f.write("%d atoms\n1 atom types\n\n" % n)
        f.write("%.9g %.9g xlo xhi\n" % (-R_DIE - m, R_DIE + m))
        f.write("%.9g %.9g ylo yhi\n" % (-R_DIE - m, R_DIE + m))
        f.write("%.9g %.9g zlo zhi\n\n" % (-m, ztop + 2 * m))
        f.write("Atoms\n\n")
        for idx, (x, y, z) in enumerate(atoms, 1):
            f.write("%d 1 %.9g %.9g %.12g %.12g %.12g\n"
                    % (idx, DIAM, DENS, x, y, z))
    sys.stderr.write("make_test_bed: %d spheres, %d per layer, %d layers, "
                     "top z+r = %.6g m -> %s\n"
                     % (n, per_layer, nlayers, ztop, out))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
