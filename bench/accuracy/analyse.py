#!/usr/bin/env python3
# aeolianDPMFoam: accuracy ladder analysis (bench/accuracy)
# Copyright (C) 2026 aeolianDPMFoam developers
# License: GPL-3.0-or-later
"""analyse.py WORK: table (stdout) and gnuplot PNGs (WORK/*.png) of the
accuracy ladder written by bench/accuracy/run."""
import glob, math, os, re, subprocess, sys

work = sys.argv[1]
here = os.path.dirname(os.path.abspath(__file__))
root = os.environ.get('AEOLIAN_PROJECT_DIR', os.path.join(here, '..', '..'))
sys.path.insert(0, os.path.join(root, 'bin'))
from aeolianData import CloudLog, Profiles  # noqa: E402
T, T0 = [float(x) for x in open(os.path.join(work, 'settings.txt')).read().split()[1:4:2]]


def timing(run):
    d = {}
    for line in open(os.path.join(work, run, 'timing.txt')):
        p = line.split()
        for k, v in zip(p[::2], p[1::2]):
            d[k] = v
    return d


def cloud_means(run, t1):
    """Time means over t >= t1 of Q and the bed surface (each gas step's row
    weighted by its step: bin/aeolianData.py)"""
    f = glob.glob(os.path.join(work, run, 'postProcessing/cloud/*/cloudLog.dat'))[0]
    m = CloudLog(f).timeMeans(['Q', 'bedSurface'], t1 - 1e-12)
    return tuple(m[0]) if m else (math.nan, math.nan)


def planes(run, w):
    fs = glob.glob(os.path.join(work, run, 'postProcessing/profiles_w%d/*/profiles.dat' % w))
    if not fs:
        return None
    p = Profiles(fs[0])
    bins, rows = p.table(0), p.table(1)
    # closure with the particles' mean-flow momentum flux -rho_m u v (bin
    # means, interpolated linearly between bin centres like R_xy_h), which the
    # storage form of stressProfiles/stressBudget leaves out
    yc = [b['y'] for b in bins]
    fm = [-b['rho_m']*b['u']*b['v'] for b in bins]
    def interp(h):
        if h <= yc[0]:
            return fm[0]
        for i in range(1, len(yc)):
            if h <= yc[i]:
                w = (h - yc[i-1])/(yc[i] - yc[i-1])
                return (1 - w)*fm[i-1] + w*fm[i]
        return fm[-1]
    top = 14.7
    corr = max(abs(r['total'] + r['R_gas'] + r['dPdt'] + interp(r['h']) - top)/top
               for r in rows)*100
    out = subprocess.run([os.path.join(root, 'bin', 'stressBudget'), fs[0], '--storage'],
                         capture_output=True, text=True).stdout
    m = re.search(r'Largest relative deficit: (\S+)% ± (\S+)% at h = (\S+) mm', out)
    clos = (abs(float(m.group(1))), float(m.group(2)), float(m.group(3))) if m else (math.nan,)*3
    return rows, clos + (corr,)


def metrics(run, w=1):
    t1 = T - (T - T0)/w
    q, b = cloud_means(run, t1)
    p = planes(run, w)
    if p is None:
        return None
    rows, clos = p
    return {'Q': q, 'bed': b, 'tot': [r['total'] for r in rows],
            'sig0': rows[0]['sigma_xy'], 'clos': clos}


def err(m, r):
    l2 = math.sqrt(sum((a - b)**2 for a, b in zip(m['tot'], r['tot']))
                   / sum(b*b for b in r['tot']))
    return (l2, abs(m['sig0']/r['sig0'] - 1), abs(m['Q']/r['Q'] - 1),
            abs(m['bed'] - r['bed'])*1e3)


runs = {os.path.basename(os.path.dirname(f)) for f in glob.glob(os.path.join(work, '*/timing.txt'))}
ok = {r for r in runs if timing(r).get('wall_s', 'nan') != 'nan'}
lad = []                     # (axis, label, run, window, wall)
def add(axis, lst, ref):
    for label, run in lst:
        if run in ok:
            lad.append((axis, label, run, 1, float(timing(run)['wall_s']), ref))
dem = [('5.2 st/contact (n8)', 'dem_n8'), ('6.5 st/contact (n10)', 'base')] + [
    ('%.0f st/contact (n%d)' % (6.5*n/10, n), 'dem_n%d' % n) for n in (20, 40, 80)]
demref = [r for _, r in dem if r in ok][-1]
add('dem', dem, demref)
# the exact tangential contact (tangentialScheme exact), against its own
# most resolved run and against the explicit scheme's
exact = [('%.1f st/contact (n%d)' % (6.5*n/10, n), 'exact_n%d' % n) for n in (10, 20, 40, 80)]
exactOk = [r for _, r in exact if r in ok]
if exactOk:
    add('exact', exact, exactOk[-1])
    if demref in ok:
        add('exact', [(l + ' vs explicit*', r) for l, r in exact], demref)
gas = [('dt 2e-5 (n10)', 'base')] + [('dt %s (n%s)' % (d, n), 'gas_dt' + d)
       for d, n in (('3e-5', 15), ('4e-5', 20), ('5e-5', 25), ('6e-5', 30), ('7e-5', 35),
                    ('8e-5', 40), ('1.6e-4', 80))] + [
       ('adjustable, max %s' % m, 'gas_adj' + m) for m in ('8e-5', '1e-4')]
add('gas', gas, 'base')
mesh = [('coarse 3x30', 'mesh_coarse'), ('default 6x60', 'base'), ('fine-x 12x60', 'mesh_finex'),
        ('fine 12x120', 'mesh_fine')]
meshref = [r for _, r in mesh if r in ok][-1]
add('mesh', mesh, meshref)
add('solver', [('tolerances 1e-9', 'solver_tight'), ('tutorial (p reuse 4)', 'base'),
               ('p banded exact', 'solver_exact'),
               ('p GAMG GaussSeidel', 'solver_gs'), ('p GAMG DIC', 'solver_dic'),
               ('no mom. predictor', 'solver_nomp')],
    'solver_tight' if 'solver_tight' in ok else 'base')
add('noise', [('default', 'base'), ('bed seed 2', 'noise')], 'base')
if 'base' in ok:
    wb = float(timing('base')['wall_s'])
    for w in (4, 2, 1):
        win = (T - T0)/w
        lad.append(('window', 'last %.4g s' % win, 'base', w, wb*(T0 + win)/T, 'base'))

hdr = ('%-7s %-22s %8s %9s %9s %9s %8s %11s %7s %s' % ('axis', 'setting', 'wall s', 'tot L2',
       'sig_bed', 'Q', 'bed mm', 'closure %', 'corr %', 'Q[kg/m/s] bed[mm] sig_bed[Pa]'))
print('Accuracy ladder: x = 0.03 m, 900 grains, run [0, %g] s, statistics over [%g, %g] s' % (T, T0, T))
print('errors against the reference of each axis (marked *): relative L2 of the total stress')
print('profile over the 41 planes, relative error of the collision stress at h = 0 and of the')
print('mean Q, absolute error of the mean bed surface; closure = the run\'s own largest')
print('|deficit| of bin/stressBudget --storage (% of 14.7 Pa, then /its standard error);')
print('corr = the same with the particles\' mean-flow flux -rho_m u v added (see README)')
print(hdr)
data = {}
for axis, label, run, w, wall, ref in lad:
    m, r = metrics(run, w), metrics(ref, 1 if axis != 'window' else 1)
    if m is None or r is None:
        continue
    e = err(m, r)
    star = '*' if (run == ref and w == 1) else ' '
    print('%-7s %-22s %8.1f %9.3g %9.3g %9.3g %8.3f %6.0f ±%4.0f %7.1f   %.4g %.4g %.4g' % (
        axis, label + star, wall, e[0], e[1], e[2], e[3], m['clos'][0], m['clos'][1], m['clos'][3],
        m['Q'], m['bed']*1e3, m['sig0']))
    if star == ' ':
        data.setdefault(axis, []).append((wall,) + e)
for r in sorted(runs - ok):
    print('%-7s %-22s   FAILED (diverged or crashed, see %s/log.run)' % ('', r, r))

# DEM alone
dc = os.path.join(work, 'demContact.txt')
if os.path.exists(dc):
    print('\nDEM alone, head-on pair at 1 m/s (demContact; vv = REFERENCE velocity Verlet):')
    print('%-5s %9s %12s %12s %12s %10s' % ('', 'st/cont', 'max|de|/e', 'rms|de|/e', 'max|dtc|/tc', 'ns/coll'))
    dd = {}
    for line in open(dc):
        if line.startswith('#'):
            continue
        c = line.split()
        print('%-5s %9s %12s %12s %12s %10s' % (c[0], c[1], c[3], c[4], c[5], c[6]))
        dd.setdefault(c[0], []).append(c)
    for s, rows in dd.items():
        with open(os.path.join(work, 'dem_%s.dat' % s), 'w') as f:
            for c in rows:
                f.write(' '.join(c[1:]) + '\n')

# plots
for axis, pts in data.items():
    with open(os.path.join(work, 'ladder_%s.dat' % axis), 'w') as f:
        for p in sorted(pts):
            f.write(' '.join('%.6g' % max(x, 1e-16) for x in p) + '\n')
gp = ['set terminal pngcairo size 900,650', 'set logscale xy', 'set grid',
      'set key outside right', 'set xlabel "wall time of the run [s]"']
for col, name in ((2, 'total-stress profile, relative L2'), (3, 'collision stress at the bed, relative'),
                  (4, 'mean mass flux Q, relative'), (5, 'mean bed surface, |error| [mm]')):
    tag = ['', '', 'total', 'sigbed', 'Q', 'bed'][col]
    gp += ['set output "%s/err_%s.png"' % (work, tag), 'set ylabel "%s"' % name,
           'set title "aeolianDPMFoam accuracy ladder: %s"' % name,
           'plot ' + ', '.join('"%s/ladder_%s.dat" u 1:%d w lp pt 7 t "%s"' % (work, a, col, a)
                               for a in sorted(data))]
if os.path.exists(dc):
    gp += ['set key inside center right', 'set output "%s/err_dem.png"' % work, 'set xlabel "DEM steps per contact (cost per collision)"',
           'set ylabel "relative error"', 'set yrange [1e-16:1]',
           'set title "Pair contact: ours (exact normal oscillator) vs reference velocity Verlet"',
           'plot "%s/dem_ours.dat" u 1:3 w lp pt 7 t "ours, restitution (max)", '
           '"%s/dem_ours.dat" u 1:5 w lp pt 5 t "ours, contact time (max)", '
           '"%s/dem_vv.dat" u 1:3 w lp pt 7 t "velocity Verlet, restitution (max)", '
           '"%s/dem_vv.dat" u 1:5 w lp pt 5 t "velocity Verlet, contact time (max)"' % ((work,)*4)]
subprocess.run(['gnuplot'], input='\n'.join(gp) + '\n', text=True, check=False)
