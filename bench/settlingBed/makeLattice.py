#!/usr/bin/env python3
"""Settling-bed benchmark: write the initial lattice (stdlib only, deterministic).

Outputs (in the current directory, or --outdir):
  lattice.txt      '# id x y d rho' then one row per particle (ids 1..N)
  lattice.data     LIGGGHTS/LAMMPS data file, atom_style sphere
                   (columns: id type diameter density x y z)

Lattice: NX x NY = 375 x 12 spheres, x_i = (i+0.5)*0.4 mm, rows 1.2 d apart,
lowest centre at 0.5 mm + d/2, x jitter uniform in +-0.05 d (random.Random(SEED)).
--dim 3: NX x NZ x NY = 25 x 15 x 12 spheres (the same 4500) on the same
spacings, x and z periodic over 10 x 6 mm, x and z jitter; lattice.txt then
has the columns '# id x y z d rho'.
"""
import argparse
import math
import os
import random

D = 0.33e-3          # sphere diameter [m]
RHO = 2650.0         # density [kg/m^3]
NX, NY = 375, 12     # columns (x) x rows (y)
DX = 0.4e-3          # x spacing [m]
DY = 1.2 * D         # row spacing [m]
Y0 = 0.5e-3 + D / 2  # lowest row centre [m]
LX = NX * DX         # periodic length = 0.15 m
LY = 0.02            # domain height (top far above the bed)
JITTER = 0.05 * D
SEED = 20240601


NX3, NZ3 = 25, 15    # 3D: columns in x and z
LX3, LZ3 = NX3 * DX, NZ3 * DX


def positions(dim=2):
    rng = random.Random(SEED)
    pts = []
    for j in range(NY):
        if dim == 2:
            for i in range(NX):
                x = (i + 0.5) * DX + rng.uniform(-JITTER, JITTER)
                x %= LX
                y = Y0 + j * DY
                pts.append((x, y, 0.0))
        else:
            for k in range(NZ3):
                for i in range(NX3):
                    x = ((i + 0.5) * DX + rng.uniform(-JITTER, JITTER)) % LX3
                    z = ((k + 0.5) * DX + rng.uniform(-JITTER, JITTER)) % LZ3
                    pts.append((x, Y0 + j * DY, z))
    return pts


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--outdir", default=".")
    ap.add_argument("--dim", type=int, default=2, choices=(2, 3))
    a = ap.parse_args()
    pts = positions(a.dim)
    lx = LX if a.dim == 2 else LX3
    with open(os.path.join(a.outdir, "lattice.txt"), "w") as f:
        if a.dim == 2:
            f.write("# id x y d rho\n")
            for n, (x, y, _) in enumerate(pts, 1):
                f.write("%d %.12e %.12e %.12e %.6f\n" % (n, x, y, D, RHO))
        else:
            f.write("# id x y z d rho  (periods %.12e %.12e)\n" % (LX3, LZ3))
            for n, (x, y, z) in enumerate(pts, 1):
                f.write("%d %.12e %.12e %.12e %.12e %.6f\n" % (n, x, y, z, D, RHO))
    with open(os.path.join(a.outdir, "lattice.data"), "w") as f:
        f.write("LIGGGHTS data file: settling bed, %d spheres (atom_style sphere)\n\n" % len(pts))
        f.write("%d atoms\n1 atom types\n\n" % len(pts))
        f.write("0 %.12e xlo xhi\n" % lx)
        f.write("0 %.12e ylo yhi\n" % LY)
        if a.dim == 2:
            # 2D: z must be periodic and the atoms sit at z = 0
            f.write("%.12e %.12e zlo zhi\n\n" % (-D, D))
        else:
            f.write("0 %.12e zlo zhi\n\n" % LZ3)
        f.write("Atoms\n\n")
        for n, (x, y, z) in enumerate(pts, 1):
            f.write("%d 1 %.12e %.6f %.12e %.12e %.12e\n" % (n, D, RHO, x, y, z))
    print("wrote lattice.txt and lattice.data: N=%d, sphere mass=%.6e kg"
          % (len(pts), RHO * math.pi * D ** 3 / 6))


if __name__ == "__main__":
    main()
