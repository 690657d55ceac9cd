#!/usr/bin/env python3
# aeolianDPMFoam: bench/dpmfoam helper
# Copyright (C) 2026 aeolianDPMFoam developers
# License: GPL-3.0-or-later
"""timedrun.py LOG CMD...: run CMD, copy its output to LOG, and print
'wall_s <total>' and 'loop_s <from the first "Time =" line to "End">'
(wall-clock, time.perf_counter), so that start-up (mesh, cloud reading)
can be told apart from the time loop."""
import subprocess, sys, time

log, cmd = sys.argv[1], sys.argv[2:]
t0 = time.perf_counter()
first = last = None
with open(log, "w") as f:
    p = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                         text=True, bufsize=1)
    for line in p.stdout:
        f.write(line)
        if first is None and line.startswith("Time ="):
            first = time.perf_counter()
        if line.strip() == "End":
            last = time.perf_counter()
    rc = p.wait()
t1 = time.perf_counter()
if rc != 0:
    sys.exit("timedrun: %s failed (rc %d), see %s" % (cmd[0], rc, log))
print("wall_s %.3f" % (t1 - t0))
print("loop_s %.3f" % ((last or t1) - (first or t0)))
