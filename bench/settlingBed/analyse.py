#!/usr/bin/env python3
"""Post-process a settled settling-bed state (stdlib only).

Reads either
  * a lattice-format file: '# id x y d rho' then rows 'id x y d rho [vx vy]'
    (lattice.txt, or the final state written by aeolianDEMBench), in 3D
    '# id x y z d rho' and rows 'id x y z d rho [vx vy vz]', or
  * a LIGGGHTS/LAMMPS 'dump custom' with columns id x y [z] radius vx vy [vz]
    (the LAST frame is used; --dim 3: the z columns and the z period).
and prints 'key value' lines (in 3D the columns are squares of the x-z
plane, 2 d wide, the pairs' minimum image in x and z, and no bed_fill_mm):
  n                     number of particles
  max_speed             max |v| [m/s] (0 if no velocity columns)
  bed_surface_mm        bed surface height [mm]: the x range [0,Lx) is cut into
                        ncol = round(Lx / (2 d)) equal columns (227 columns of
                        0.661 mm = 2 d for Lx = 0.15 m); in each column take the top
                        of the highest sphere, max(y + d/2); average over columns.
                        (Same definition for both engines.  Column width 2 d was
                        chosen because it reproduces the peers' 3.23-3.26 mm on the
                        settled LIGGGHTS bed; see README.)
  bed_surface_5mm_mm    same with 30 columns of 5 mm (Lx/30)
  bed_com_mm            2 * mean centre height (height of an even bed with the
                        same centre of mass)
  bed_fill_mm           total disc area / (Lx * 0.9069) (hex-packed fill height)
  coordination          2 * (# sphere-sphere pairs with |xi-xj| < (di+dj)/2) / N,
                        x minimum image over Lx; WALL CONTACTS EXCLUDED
  coordination_wall     same, wall contacts (y < d/2) included: (2*pairs+wall)/N
  coordination_tol1e-3  as 'coordination' but a pair counts if its gap < 1e-3 d
  wall_contacts         # spheres touching the wall y=0
  max_overlap_over_d    max over pair and wall contacts of overlap / d
"""
import argparse
import math
import sys


def read_state(path, dim=2):
    """particles (x, y, z, d, vx, vy, vz) and the periods (lx, lz)"""
    with open(path) as f:
        lines = f.read().splitlines()
    if lines and lines[0].startswith("ITEM:"):
        # LAMMPS dump: find the last 'ITEM: TIMESTEP'
        starts = [i for i, l in enumerate(lines) if l.startswith("ITEM: TIMESTEP")]
        blk = lines[starts[-1]:]
        n = int(blk[3])
        lx = lz = None
        for i, l in enumerate(blk):
            if l.startswith("ITEM: BOX BOUNDS"):
                lo, hi = map(float, blk[i + 1].split()[:2])
                lx = hi - lo
                zlo, zhi = map(float, blk[i + 3].split()[:2])
                lz = zhi - zlo if dim == 3 else None
            if l.startswith("ITEM: ATOMS"):
                cols = l.split()[2:]
                rows = blk[i + 1:i + 1 + n]
                break
        c = {k: j for j, k in enumerate(cols)}
        P = []
        for r in rows:
            v = r.split()
            rad = float(v[c["radius"]]) if "radius" in c else 0.5 * float(v[c["diameter"]])
            g = lambda k: float(v[c[k]]) if k in c else 0.0
            z = g("z") if dim == 3 else 0.0
            vz = g("vz") if dim == 3 else 0.0
            P.append((g("x"), g("y"), z, 2 * rad, g("vx"), g("vy"), vz))
        return P, lx, lz
    P = []
    for l in lines:
        s = l.strip()
        if not s or s.startswith("#"):
            continue
        v = [float(t) for t in s.split()]
        if dim == 3:
            vel = v[6:9] if len(v) > 8 else [0.0, 0.0, 0.0]
            P.append((v[1], v[2], v[3], v[4], vel[0], vel[1], vel[2]))
        else:
            vel = v[5:7] if len(v) > 6 else [0.0, 0.0]
            P.append((v[1], v[2], 0.0, v[3], vel[0], vel[1], 0.0))
    return P, None, None


def surface(P, lx, ncol, lz=None, ncolz=1):
    """mean over ncol equal x-columns (times ncolz in z: squares) of the
    highest sphere top (empty ones skipped)"""
    tops = [None] * (ncol * ncolz)
    for x, y, z, d, _, _, _ in P:
        k = min(int((x % lx) / lx * ncol), ncol - 1)
        if lz:
            k = k * ncolz + min(int((z % lz) / lz * ncolz), ncolz - 1)
        t = y + 0.5 * d
        if tops[k] is None or t > tops[k]:
            tops[k] = t
    tops = [t for t in tops if t is not None]
    return sum(tops) / len(tops)


def count_pairs(P, lx, tol, lz=None):
    """sphere-sphere pairs with centre distance < (di+dj)/2 * (1+tol); max overlap/d"""
    dmax = max(p[3] for p in P) * (1 + tol)
    ncx = max(1, int(lx / dmax))
    cw = lx / ncx
    ncz = max(1, int(lz / dmax)) if lz else 1
    cwz = lz / ncz if lz else 1.0
    cells = {}
    for i, (x, y, z, d, _, _, _) in enumerate(P):
        key = (int((x % lx) / cw) % ncx, int(math.floor(y / cw)),
               int((z % lz) / cwz) % ncz if lz else 0)
        cells.setdefault(key, []).append(i)
    pairs = 0
    maxov = 0.0
    zs = (-1, 0, 1) if lz and ncz > 2 else ((0, 1) if lz and ncz == 2 else (0,))
    xs = (-1, 0, 1) if ncx > 2 else ((0, 1) if ncx == 2 else (0,))
    for (cx, cy, cz), idx in cells.items():
        for dx in xs:
            for dy in (-1, 0, 1):
              for dz in zs:
                nb = cells.get(((cx + dx) % ncx, cy + dy, (cz + dz) % ncz))
                if not nb:
                    continue
                for i in idx:
                    xi, yi, zi, di = P[i][0], P[i][1], P[i][2], P[i][3]
                    for j in nb:
                        if j <= i:  # pair seen from both cells: keep one
                            continue
                        rx = xi - P[j][0]
                        rx -= lx * round(rx / lx)
                        ry = yi - P[j][1]
                        rz = zi - P[j][2]
                        if lz:
                            rz -= lz * round(rz / lz)
                        s = 0.5 * (di + P[j][3])
                        r2 = rx * rx + ry * ry + rz * rz
                        if r2 < (s * (1 + tol)) ** 2:
                            pairs += 1
                            maxov = max(maxov, (s - math.sqrt(r2)) / s)
    return pairs, maxov


def analyse(P, lx, ncol=None, lz=None):
    n = len(P)
    out = {"n": n}
    out["max_speed"] = max(math.sqrt(p[4]**2 + p[5]**2 + p[6]**2) for p in P)
    dmean = sum(p[3] for p in P) / n
    if ncol is None:
        ncol = max(1, int(round(lx / (2 * dmean))))
    ncolz = max(1, int(round(lz / (2 * dmean)))) if lz else 1
    out["bed_surface_mm"] = 1e3 * surface(P, lx, ncol, lz, ncolz)
    if not lz:
        out["bed_surface_5mm_mm"] = 1e3 * surface(P, lx, 30)
    out["bed_com_mm"] = 2e3 * sum(p[1] for p in P) / n
    if not lz:
        area = sum(math.pi * (0.25 * p[3] * p[3]) for p in P)
        out["bed_fill_mm"] = 1e3 * area / (lx * math.pi / (2 * math.sqrt(3)))
    pairs, maxov = count_pairs(P, lx, 0.0, lz)
    pairs_tol, _ = count_pairs(P, lx, 1e-3, lz)
    wall = 0
    for x, y, z, d, _, _, _ in P:
        if y < 0.5 * d:
            wall += 1
            maxov = max(maxov, (0.5 * d - y) / d)
    out["contacts"] = pairs
    out["coordination"] = 2.0 * pairs / n
    out["wall_contacts"] = wall
    out["coordination_wall"] = (2.0 * pairs + wall) / n
    out["coordination_tol1e-3"] = 2.0 * pairs_tol / n
    out["max_overlap_over_d"] = maxov
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("state")
    ap.add_argument("--lx", type=float, default=None,
                    help="periodic length in x [m] (default: dump box, else 0.15)")
    ap.add_argument("--ncol", type=int, default=None,
                    help="columns for bed_surface_mm (default round(Lx/(2 d)))")
    ap.add_argument("--dim", type=int, default=2, choices=(2, 3))
    ap.add_argument("--lz", type=float, default=None,
                    help="3D: periodic length in z [m] (default: dump box)")
    a = ap.parse_args()
    P, lx, lz = read_state(a.state, a.dim)
    if a.lx is not None:
        lx = a.lx
    if lx is None:
        lx = 0.15
    if a.lz is not None:
        lz = a.lz
    if a.dim == 3 and lz is None:
        sys.exit("analyse.py: --dim 3 needs --lz (or a dump with its box)")
    for k, v in analyse(P, lx, a.ncol, lz if a.dim == 3 else None).items():
        print(k, ("%.6g" % v) if isinstance(v, float) else v)


if __name__ == "__main__":
    sys.exit(main())
