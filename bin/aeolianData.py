# aeolianDPMFoam: readers of the project's output files, shared by bin/ and bench/
# Copyright (C) 2026 aeolianDPMFoam developers
# License: GPL-3.0-or-later
"""Readers of stressProfiles' profiles.dat and the cloud's cloudLog.dat.

    import aeolianData as ad
    p = ad.Profiles('postProcessing/stressProfiles/3/profiles.dat')
    p.top                      # topStress [Pa] of the header (nan if none)
    p.names                    # block names in order: ['bins', 'planes']
    p.columns('planes')        # column names (units stripped)
    p.rows('planes')           # list of rows (lists of floats)
    p.table('planes')          # list of {column: value}
    p.column('planes', 'tau_gas')   # values of one column
    p.column('planes', 'tau_gas', se=True)   # (values, standard errors)

    log = ad.CloudLog(['postProcessing/cloud/0/cloudLog.dat', ...])
    log.columns                # names of the header line, units stripped
    log.rows                   # {time: row}, one per gas step (a restart's
                               # log repeats none: the first row of a time wins)
    log.timeMeans(['Q', 'bedSurface'], t0, t1)   # step-weighted means

    ad.lagrangianField(case, '6', 'U')   # a cloud's ascii field: one string
                                         # per grain (None if absent)
    ad.vector('(1 2 3) 17')              # (1.0, 2.0, 3.0)
    ad.setLagrangianField(path, values)  # rewrite a field's values

A profiles.dat holds blocks, each announced by '# block K: name' (or, in
files without that line, by its column line alone) and a column line
'# 1:name[unit] 2:...'; a quantity's standard error and sample count
follow it as 'name_se' and 'name_n'.
"""
import glob
import math
import os


def _names(line):
    """Column names of a '# 1:a[unit] 2:b ...' line, units stripped"""
    return [c.split(':', 1)[1].split('[')[0] for c in line[1:].split()]


class Profiles:
    def __init__(self, path):
        self.path = path
        self.top = float('nan')
        self.header = []
        self.names = []
        self._cols = {}
        self._rows = {}
        pending = None
        cur = None
        for line in open(path):
            s = line.strip()
            if s.startswith('#'):
                if 'topStress' in s and math.isnan(self.top):
                    self.top = float(s.split('topStress')[1].split()[0])
                if s.startswith('# block'):
                    pending = s.split(':', 1)[1].split()[0] if ':' in s else None
                elif s.startswith('# 1:'):
                    name = pending if pending is not None else str(len(self.names))
                    pending = None
                    self.names.append(name)
                    self._cols[name] = _names(s)
                    self._rows[name] = []
                    cur = name
                elif cur is None:
                    self.header.append(s)
                continue
            if s and cur is not None:
                self._rows[cur].append([float(x) for x in s.split()])

    def block(self, b):
        """Block name from a name or an index"""
        return self.names[b] if isinstance(b, int) else b

    def columns(self, b):
        return self._cols[self.block(b)]

    def rows(self, b):
        return self._rows[self.block(b)]

    def table(self, b):
        cols = self.columns(b)
        return [dict(zip(cols, r)) for r in self.rows(b)]

    def column(self, b, name, se=False):
        cols = self.columns(b)
        k = cols.index(name)
        vals = [r[k] for r in self.rows(b)]
        if not se:
            return vals
        return vals, [r[k + 1] for r in self.rows(b)]


class CloudLog:
    def __init__(self, paths):
        if isinstance(paths, str):
            paths = [paths]
        self.columns = None
        self.rows = {}
        for f in paths:
            for line in open(f):
                if line.startswith('#'):
                    if self.columns is None:
                        self.columns = [c.split('[')[0] for c in line[1:].split()]
                    continue
                try:
                    c = [float(x) for x in line.split()]
                except ValueError:
                    continue
                # (a row of a log being written may be cut short)
                if c and (self.columns is None or len(c) >= len(self.columns)):
                    self.rows.setdefault(c[0], c)

    @staticmethod
    def ofCase(case):
        """The cloud logs of a case (every start time's)"""
        return CloudLog(sorted(glob.glob(os.path.join(
            case, 'postProcessing', 'cloud', '*', 'cloudLog.dat'))))

    def timeMeans(self, names, t0=-math.inf, t1=math.inf):
        """Means over t0 <= t <= t1 of the named columns, each gas step's
        row weighted by its step (the time since the previous row): time
        means with an adjustable step too. Returns (means, number of rows);
        None if no row is in the window."""
        ks = [self.columns.index(n) for n in names]
        sums = [0.0]*len(ks)
        w = 0.0
        n = 0
        tPrev = None
        for t in sorted(self.rows):
            if tPrev is not None and t0 <= t <= t1:
                dt = t - tPrev
                r = self.rows[t]
                for i, k in enumerate(ks):
                    sums[i] += dt*r[k]
                w += dt
                n += 1
            tPrev = t
        if w <= 0:
            return None
        return [s/w for s in sums], n


def _lagrangianList(text):
    """(start, end, values) of the list in an ascii lagrangian field file:
    'N\n(\nv\n...\n)' or a uniform 'N{v}'"""
    import re
    u = re.search(r'\n(\d+)\{([^}]*)\}', text)
    m = re.search(r'\n(\d+)\s*\n\(\n?', text)
    if u and (not m or u.start() < m.start()):
        return u.start(1), u.end(), [u.group(2).strip()]*int(u.group(1))
    i = re.search(r'\n(\d+)\((.*)\)[ \t]*\n', text)
    if i and (not m or i.start() < m.start()):
        # (a short list on one line: 'N(a b)' or 'N((x y z) (x y z))')
        body = i.group(2)
        vals = re.findall(r'\([^()]*\)', body) if '(' in body else body.split()
        if len(vals) != int(i.group(1)):
            raise ValueError('a one-line list of the wrong length')
        return i.start(1), i.end() - 1, vals
    if not m:
        raise ValueError('no list in the field file')
    n = int(m.group(1))
    body = text[m.end():]
    vals = [l.strip() for l in body.split('\n')[:n]]
    end = m.end() + len('\n'.join(body.split('\n')[:n]))
    close = text.index(')', end if n else m.end() - 1)
    return m.start(1), close + 1, vals


def lagrangianField(case, time=None, name=None, cloud='cloud'):
    """The values of an ascii field file of a cloud, one string per grain
    (a uniform list N{v} expanded): <case>/<time>/lagrangian/<cloud>/<name>,
    or the file's path alone. None if the file is absent."""
    path = case if time is None else os.path.join(
        case, str(time), 'lagrangian', cloud, name)
    if not os.path.exists(path):
        return None
    return _lagrangianList(open(path).read())[2]


def vector(value):
    """The components of the first '(x y z)' of a value (a 'positions'
    line keeps its cell label after it)"""
    return tuple(float(x) for x in value.split(')')[0].strip().strip('(').split())


def setLagrangianField(path, values):
    """Rewrite the list of an ascii lagrangian field file with the given
    value strings (as many as it holds)"""
    text = open(path).read()
    a, b, old = _lagrangianList(text)
    if len(values) != len(old):
        raise ValueError('%s holds %d values, not %d' % (path, len(old), len(values)))
    open(path, 'w').write(
        text[:a] + '%d\n(\n%s\n)' % (len(values), '\n'.join(values)) + text[b:])


def keepLagrangian(cloudDir, keep):
    """Keep only the grains whose indices are in 'keep' (in their order) in
    every ascii field file of a cloud's time folder"""
    keep = list(keep)
    for name in sorted(os.listdir(cloudDir)):
        path = os.path.join(cloudDir, name)
        if not os.path.isfile(path):
            continue
        text = open(path).read()
        try:
            a, b, vals = _lagrangianList(text)
        except ValueError:
            continue
        new = [vals[i] for i in keep]
        open(path, 'w').write(
            text[:a] + '%d\n(\n%s\n)' % (len(new), '\n'.join(new)) + text[b:])

