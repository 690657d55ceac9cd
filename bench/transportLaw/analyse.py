# aeolianDPMFoam: the transport-law sweep's table and plots (bench/transportLaw/run)
# Copyright (C) 2026 aeolianDPMFoam developers
# License: GPL-3.0-or-later
"""analyse.py OUT [--cases DIR] bottom:u* ...
   analyse.py --steady CASE W

Reads OUT/runs/<bottom>_<u*>/{cloudLog*.dat,profiles.dat,windStart} (the
cloud logs, where a run has none there, from its case DIR/<bottom>_<u*>/
postProcessing/cloud/*/cloudLog.dat) and
writes OUT/results.md, OUT/Q.png (Q against u*), OUT/profiles.png (the
flux profiles) and OUT/Qt.png (Q against time, every run).

Over each run's statistics window [a, b] (its profiles.dat):
- Q, the airborne mass and the bed surface: time means of the cloud log;
  standard errors from 10 consecutive batches of the window;
- steady: Q over the window and over the as long window before it (10
  batches each) differ by less than 2 combined standard errors, or by
  less than 5 % of their mean or 0.01 kg/m/s (batches of a tenth of a
  window are correlated in time, so that their standard errors alone
  understate the scatter of a window's mean; 0.01 kg/m/s counts a run
  whose transport has stopped as steady);
- the e-folding height of q_x(y): a weighted least-squares fit of
  ln q_x = a - (y - y_s)/lambda over the bins from the peak of q_x up to
  where q_x falls below 1 % of the peak (weights (q_x/q_x_se)^2), its
  standard error from the fit;
- the grains' mean speed at the bed surface: the bins' u interpolated
  linearly at y_s, with its standard error;
- the transport law: Q = A (u*^2 - u*t^2) fitted by least squares to the
  steady runs of each bottom with Q above 2 % of the largest.
"""
import glob
import math
import os
import subprocess
import sys

import aeolianData as ad

NB = 10


def batches(log, name, a, b, n):
    """Time means of a column over n equal batches of [a, b]"""
    h = (b - a)/n
    out = []
    for k in range(n):
        m = log.timeMeans([name], a + k*h + 1e-12, a + (k + 1)*h + 1e-12)
        if m is None:
            return None
        out.append(m[0][0])
    return out


def meanSe(xs):
    n = len(xs)
    m = sum(xs)/n
    var = sum((x - m)**2 for x in xs)/(n - 1) if n > 1 else 0.0
    return m, math.sqrt(var/n)


def steadiness(log, a, b):
    """(Q over [a, b] - Q over the window before, their combined standard
    error, steady)"""
    w = b - a
    cur = batches(log, 'Q', a, b, NB)
    prev = batches(log, 'Q', a - w, a, NB) if a - w >= min(log.rows) - 0.01*w else None
    if not cur or not prev:
        return math.nan, math.nan, False
    q2, s2 = meanSe(cur)
    q1, s1 = meanSe(prev)
    sc = math.hypot(s1, s2)
    return q2 - q1, sc, abs(q2 - q1) < max(2*sc, 0.05*abs(0.5*(q1 + q2)), 0.01)


if sys.argv[1] == '--steady':
    import glob
    case, w = sys.argv[2], float(sys.argv[3])
    log = ad.CloudLog.ofCase(case)
    b = max(log.rows)
    dq, sc, ok = steadiness(log, b - w, b)
    print('Q over %g-%g s minus the %g s before: %+.3g +- %.2g kg/m/s: %s'
          % (b - w, b, w, dq, sc, 'steady' if ok else 'not steady'))
    sys.exit(0 if ok else 1)

out = sys.argv[1]
args = sys.argv[2:]
cases = None
if args[:1] == ['--cases']:
    cases, args = args[1], args[2:]
runs = [a.split(':') for a in args]


def cloudLogs(name):
    """A run's cloud logs: copied into OUT/runs/<name>, or in its case"""
    import glob
    f = glob.glob(os.path.join(out, 'runs', name, 'cloudLog*.dat'))
    if not f and cases:
        f = glob.glob(os.path.join(cases, name, 'postProcessing', 'cloud', '*', 'cloudLog.dat'))
    def start(p):
        t = os.path.basename(os.path.dirname(p)) if p.endswith('/cloudLog.dat') \
            else os.path.basename(p)[len('cloudLog_'):-len('.dat')]
        try:
            return float(t)
        except ValueError:
            return 0.0
    return sorted(f, key=start)


def efolding(bins, ys):
    """lambda and its standard error from the bins above the flux peak"""
    rows = [r for r in bins if r['count'] > 0]
    if not rows:
        return math.nan, math.nan, 0
    qmax = max(r['q_x'] for r in rows)
    if qmax <= 0:
        return math.nan, math.nan, 0
    ipk = max(range(len(rows)), key=lambda i: rows[i]['q_x'])
    sel = []
    for r in rows[ipk:]:
        if r['q_x'] < 0.01*qmax:
            break
        sel.append(r)
    if len(sel) < 3:
        return math.nan, math.nan, len(sel)
    X = [r['y'] - ys for r in sel]
    Y = [math.log(r['q_x']) for r in sel]
    W = [(r['q_x']/max(r['q_x_se'], 1e-12*r['q_x']))**2 for r in sel]
    Sw = sum(W)
    Sx = sum(w*x for w, x in zip(W, X))
    Sy = sum(w*y for w, y in zip(W, Y))
    Sxx = sum(w*x*x for w, x in zip(W, X))
    Sxy = sum(w*x*y for w, x, y in zip(W, X, Y))
    den = Sw*Sxx - Sx*Sx
    slope = (Sw*Sxy - Sx*Sy)/den
    icpt = (Sy - slope*Sx)/Sw
    # the slope's standard error from the residuals (the bins' standard
    # errors are correlated in height, so the scatter about the fit is used)
    n = len(sel)
    chi2 = sum(w*(y - icpt - slope*x)**2 for w, x, y in zip(W, X, Y))
    sSlope = math.sqrt(Sw/den*chi2/(n - 2)) if n > 2 else math.nan
    lam = -1/slope if slope < 0 else math.nan
    return lam, (sSlope/slope**2 if slope < 0 else math.nan), n


def atHeight(bins, name, ys):
    rows = [r for r in bins if r['count'] > 0]
    for a, b in zip(rows, rows[1:]):
        if a['y'] <= ys <= b['y']:
            w = (ys - a['y'])/(b['y'] - a['y'])
            v = (1 - w)*a[name] + w*b[name]
            s = math.hypot((1 - w)*a[name + '_se'], w*b[name + '_se'])
            return v, s
    return math.nan, math.nan


res = []
for bottom, us in runs:
    d = os.path.join(out, 'runs', '%s_%s' % (bottom, us))
    import glob
    logf = cloudLogs('%s_%s' % (bottom, us))
    prof = os.path.join(d, 'profiles.dat')
    if not (logf and os.path.exists(prof)):
        print('%s u* %s: no results in %s' % (bottom, us, d), file=sys.stderr)
        continue
    log = ad.CloudLog(logf)
    win = open(prof).read(3000).split('window [', 1)[1].split(']', 1)[0]
    t0, t1 = (float(x) for x in win.split(','))
    r = {'bottom': bottom, 'us': float(us), 'name': '%s_%s' % (bottom, us)}
    last = log.rows[max(log.rows)]
    r['lost'] = last[log.columns.index('nLost')] if 'nLost' in log.columns else 0
    r['tEnd'] = max(log.rows)
    r['window'] = (t0, t1)
    wf = os.path.join(d, 'windStart')
    r['wind'] = open(wf).read().strip() if os.path.exists(wf) else 'reset'
    for name in ('Q', 'airborneMass', 'bedSurface'):
        b = batches(log, name, t0, t1, NB)
        r[name] = meanSe(b) if b else (math.nan, math.nan)
    dq, sc, r['steady'] = steadiness(log, t0, t1)
    r['drift'] = (dq, sc)
    p = ad.Profiles(prof)
    bins = p.table('bins')
    ys = r['bedSurface'][0]
    # (statistics that hold more gas time than their window continued an
    # earlier window's sums, as stressProfiles did before it stored its
    # window: their profiles are not this window's)
    head = open(prof).read(3000)
    gasTime = float(head.split(' s of gas time')[0].split()[-1]) if ' s of gas time' in head else t1 - t0
    r['mixed'] = gasTime > 1.01*(t1 - t0)
    if r['mixed']:
        r['lambda'] = (math.nan, math.nan, -1)
        r['uSurf'] = (math.nan, math.nan)
    else:
        r['lambda'] = efolding(bins, ys)
        r['uSurf'] = atHeight(bins, 'u', ys)
    res.append(r)


def fitLaw(rs):
    """Q = A (u*^2 - u*t^2): least squares in u*^2 over the given runs"""
    if len(rs) < 2:
        return math.nan, math.nan
    X = [r['us']**2 for r in rs]
    Y = [r['Q'][0] for r in rs]
    n = len(X)
    mx, my = sum(X)/n, sum(Y)/n
    sxx = sum((x - mx)**2 for x in X)
    A = sum((x - mx)*(y - my) for x, y in zip(X, Y))/sxx
    x0 = mx - my/A
    return A, (math.sqrt(x0) if x0 > 0 else 0.0)


laws = {}
for bottom in sorted(set(r['bottom'] for r in res)):
    rs = [r for r in res if r['bottom'] == bottom]
    qmax = max(r['Q'][0] for r in rs)
    laws[bottom] = fitLaw([r for r in rs if r['steady'] and r['Q'][0] > 0.02*qmax])

with open(os.path.join(out, 'results.md'), 'w') as f:
    f.write('Each run from the developed state at t = 6 s; its statistics window [s]; '
            'standard errors from %d batches.\n\n' % NB)
    f.write('| bottom | u* [m/s] | window [s] | Q [kg/m/s] | airborne mass [kg/m2] | bed surface [mm] '
            '| e-folding height of q_x [mm] (bins) | mean u at the bed surface [m/s] '
            '| Q, window - the one before [kg/m/s] | steady | gas at the start | grains lost |\n')
    f.write('|---|---|---|---|---|---|---|---|---|---|---|---|\n')
    for r in res:
        lam, slam, nl = r['lambda']
        f.write('| %s | %g | %g-%g | %.4g ± %.2g | %.4g ± %.2g | %.3f ± %.3f | %s | %.3f ± %.2g | %+.3g ± %.2g | %s | %s | %d |\n' % (
            r['bottom'], r['us'], r['window'][0], r['window'][1], r['Q'][0], r['Q'][1],
            r['airborneMass'][0], r['airborneMass'][1],
            1e3*r['bedSurface'][0], 1e3*r['bedSurface'][1],
            ('%.2f ± %.2f (%d)' % (1e3*lam, 1e3*slam, nl)) if lam == lam else
            ('n/a (statistics of several windows)' if r['mixed'] else 'n/a (%d)' % nl),
            r['uSurf'][0], r['uSurf'][1],
            r['drift'][0], r['drift'][1], 'yes' if r['steady'] else 'no',
            'kept' if r['wind'] == 'keep' else 'log law', r['lost']))
    f.write('\nThe fit Q = A (u*^2 - u*t^2) over the steady runs with Q above 2 % of the largest:\n\n')
    f.write('| bottom | A [kg s/m3] | u*t [m/s] |\n|---|---|---|\n')
    for b, (A, ut) in laws.items():
        if A == A:
            f.write('| %s | %.4g | %.3g |\n' % (b, A, ut))
        else:
            f.write('| %s | (fewer than two steady runs with flux) | |\n' % b)
print(open(os.path.join(out, 'results.md')).read())

# Plots (gnuplot)
dat = os.path.join(out, 'Q.txt')
with open(dat, 'w') as f:
    for bottom in sorted(set(r['bottom'] for r in res)):
        f.write('# %s: u* Q Q_se\n' % bottom)
        for r in sorted((r for r in res if r['bottom'] == bottom), key=lambda r: r['us']):
            f.write('%g %g %g\n' % (r['us'], r['Q'][0], r['Q'][1]))
        f.write('\n\n')
bottoms = sorted(set(r['bottom'] for r in res))
plots = []
for k, b in enumerate(bottoms):
    A, ut = laws[b]
    plots.append("'%s' index %d using 1:2:3 with yerrorbars pt 7 title '%s'" % (dat, k, b))
    if A == A:
        plots.append("(x > %g ? %g*(x*x - %g) : 1/0) with lines dt 2 title '%s: %.3g (u*^2 - %.2f^2)'"
                     % (ut, A, ut*ut, b, A, ut))
g = """set terminal pngcairo size 800,560
set output '%s'
set xlabel 'u* [m/s]'
set ylabel 'Q [kg/m/s]'
set key top left
set grid
set xrange [0:*]
set yrange [*:*]
set samples 400
plot %s
""" % (os.path.join(out, 'Q.png'), ', '.join(plots))
prof = []
for k, b in enumerate(bottoms):
    for r in sorted((r for r in res if r['bottom'] == b and not r['mixed']), key=lambda r: r['us']):
        p = ad.Profiles(os.path.join(out, 'runs', r['name'], 'profiles.dat'))
        fn = os.path.join(out, 'runs', r['name'], 'qx.txt')
        with open(fn, 'w') as f:
            for row in p.table('bins'):
                h = row['y'] - r['bedSurface'][0]
                if h > 0 and row['q_x'] > 0:
                    f.write('%g %g\n' % (1e3*h, row['q_x']))
        if sum(1 for _ in open(fn)) >= 2:
            prof.append((k, "'%s' using 1:2 with linespoints title 'u* %g'" % (fn, r['us'])))
g += """set terminal pngcairo size %d,520
set output '%s'
set multiplot layout 1,%d
set xlabel 'height above the bed surface [mm]'
set ylabel 'q_x [kg/m2/s]'
set logscale y
set xrange [0:60]
set yrange [*:*]
set key top right
""" % (600*len(bottoms), os.path.join(out, 'profiles.png'), len(bottoms))
for k, b in enumerate(bottoms):
    curves = [s for kk, s in prof if kk == k]
    g += ("set title '%s'\nplot %s\n" % (b, ', '.join(curves)) if curves else
          "set title '%s: no flux'\nunset logscale y\nplot [0:1][0:1] 1/0 notitle\nset logscale y\n" % b)
g += 'unset multiplot\n'
# Q against time of every run, its window marked: the adjustment and the
# steady-state test at a glance
ts = []
for r in sorted(res, key=lambda r: (r['bottom'], r['us'])):
    fn = os.path.join(out, 'runs', r['name'], 'Qt.txt')
    log = ad.CloudLog(cloudLogs(r['name']))
    k = log.columns.index('Q')
    with open(fn, 'w') as f:
        tPrint = -1
        for t in sorted(log.rows):
            if t - tPrint >= 0.01:
                f.write('%g %g\n' % (t, log.rows[t][k]))
                tPrint = t
    ts.append("'%s' using 1:2 with lines lw 2 title '%s u* %g (%s, window %g-%g s)'" % (
        fn, r['bottom'], r['us'], "gas kept" if r['wind'] == 'keep' else 'log-law gas',
        r['window'][0], r['window'][1]))
g += """set terminal pngcairo size 1000,600
set output '%s'
unset logscale
set xlabel 't [s]'
set ylabel 'Q [kg/m/s]'
set xrange [6:*]
set yrange [0:*]
set key outside right top
unset title
plot %s
""" % (os.path.join(out, 'Qt.png'), ', '.join(ts))
if subprocess.run(['gnuplot'], input=g.encode()).returncode != 0:
    print('analyse.py: gnuplot failed: the plots may be incomplete', file=sys.stderr)
