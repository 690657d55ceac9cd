"""timedrun.py LOG CMD...: run CMD with its output going to LOG, and print
'wall_s <total>' (wall-clock, time.perf_counter, start-up included) and
'loop_s <the time loop>': the CPU time OpenFOAM reports ('ExecutionTime =')
from the first time step's line to the last, plus one mean step for the
first step itself, so that start-up (mesh, cloud reading) can be told apart
from the time loop.

The command writes straight to the file and nothing runs beside it: read
through a pipe, our solver, which logs ~70
lines per gas step, waited on the reader at every line (OpenFOAM flushes
each one) and took 3.72 instead of 3.44 s CPU on the bench/dpmfoam case,
while DPMFoam, which logs little per second, did not pay it."""
# aeolianDPMFoam -- Copyright (C) 2026 aeolianDPMFoam developers
# License: GPL-3.0-or-later
import re, subprocess, sys, time

log, cmd = sys.argv[1], sys.argv[2:]
with open(log, "w") as f:
    t0 = time.perf_counter()
    rc = subprocess.call(cmd, stdout=f, stderr=subprocess.STDOUT)
t1 = time.perf_counter()
if rc != 0:
    sys.exit("timedrun: %s failed (rc %d), see %s" % (cmd[0], rc, log))
et = [float(x) for x in
      re.findall(r"^ExecutionTime = (\S+) s", open(log).read(), re.M)]
if len(et) >= 2:
    loop = (et[-1] - et[0])*len(et)/(len(et) - 1)
else:
    loop = t1 - t0
print("wall_s %.3f" % (t1 - t0))
print("loop_s %.3f" % loop)
