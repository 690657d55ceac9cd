#!/usr/bin/env python3
# aeolianDPMFoam: wall time per segment of the 9 s run from its logs (docs/paperRun9 README, Cost)
# Copyright (C) 2026 aeolianDPMFoam developers
# License: GPL-3.0-or-later
#   docs/paperRun9/wallTimes.py CASE   (logs: log.aeolianDPMFoam.0-0.6, .0.6-1.5, .1.5-3, log.aeolianDPMFoam)
import re,glob,sys
import os; R=os.path.join(sys.argv[1], '')
tot=0
rows=[]
for f,where in (('log.aeolianDPMFoam.0-0.6','1 core'),('log.aeolianDPMFoam.0.6-1.5','1 core'),('log.aeolianDPMFoam.1.5-3','2 ranks'),('log.aeolianDPMFoam','2 ranks')):
    t=open(R+f).read()
    T=[float(x) for x in re.findall(r'^Time = ([0-9.e+-]+)',t,re.M)]
    cl=[float(m) for m in re.findall(r'ClockTime = ([0-9.e+-]+)',t)]
    ex=[float(m) for m in re.findall(r'ExecutionTime = ([0-9.e+-]+)',t)]
    if not cl: continue
    t0=T[0]-4e-5; t1=T[len(cl)-1]
    rows.append((f,where,t0,t1,cl[-1],ex[-1]))
    tot+=cl[-1]
for r in rows:
    print("| %.2f–%.2f s | %s | %.0f s wall (%.1f min per simulated s) |"%(r[2],r[3],r[1],r[4],r[4]/60/(r[3]-r[2])))
print("total wall %.0f s = %.2f h"%(tot,tot/3600))
