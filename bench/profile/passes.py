#!/usr/bin/env python3
"""Group a 'perf report --sort dso,symbol' of the coupled solver by pass.

Reads the report on stdin, prints the share of the samples of each pass
(bench/profile/run). A symbol goes to the first pass whose pattern it
matches; what matches none in the project's libraries is 'other (ours)',
the rest of OpenFOAM and the system is the gas and the run's frame.
"""
import re
import sys

PASSES = [
    ("DEM pairs' rejection (the listed pairs apart within the step, several at a time)", r"rejectLanes|travelBounds"),
    ("DEM pairs in contact, several at a time (the vector lanes)", r"pairsLanes"),
    ("DEM pairs one by one (the pairs with an onset or a release, the remainder), walls", r"computeContacts"),
    ("DEM onsets and releases: the release time's root", r"releaseTime|NormalOscillator::evolve"),
    ("libm: exp, log, pow (the gas, the exchange's coefficient, a drag step's exponential)", r"libm\.so"),
    ("DEM update (gravity, drag, spin)", r"integrateLocals|Engine<\d>::integrate\b|updateSSE2|update3D"),
    ("DEM neighbour lists", r"Engine<\d>::build|PeriodicGhosts|spatialOrder|permute"),
    ("DEM guards", r"checkOverlap|checkFinite"),
    ("drag law (Di Felice: the grains due, four at a time)", r"dragModels|DiFelice|SchillerNaumann|betaAndSlope"),
    ("coupling (locating, alpha_f, drag source)", r"aeolianCloud|aeolianParcel|pointInCell|findCell|tetIndices|particle"),
    ("statistics", r"stressProfile|StressProfileBins"),
    ("gas: the pressure solve (bandedCholesky)", r"bandedCholesky"),
    ("other (ours)", r"libaeolian"),
    ("gas and the run's frame (OpenFOAM, system)", r"."),
]


def main():
    steps, dt = sys.argv[1], sys.argv[2]
    share = {name: 0.0 for name, _ in PASSES}
    top = {name: [] for name, _ in PASSES}
    for line in sys.stdin:
        m = re.match(r"\s*([0-9.]+)%\s+(\S+)\s+\[\.\]\s+(.*)$", line)
        if not m:
            continue
        pct, dso, sym = float(m.group(1)), m.group(2), m.group(3)
        for name, pat in PASSES:
            if re.search(pat, dso + " " + sym):
                share[name] += pct
                top[name].append((pct, sym))
                break
    print("The t = 6 s state, %s gas steps of %s s, one core (perf samples):" % (steps, dt))
    print()
    print("| pass | share of the time | largest symbol |")
    print("|---|---|---|")
    for name, _ in PASSES:
        if share[name] <= 0:
            continue
        t = max(top[name]) if top[name] else (0, "")
        sym = re.split(r"\s{2,}", t[1].strip())[0]
        sym = sym.replace("(anonymous namespace)::", "")
        while re.search(r"<[^<>]*>", sym):
            sym = re.sub(r"<[^<>]*>", "", sym)
        sym = sym.split("(")[0]
        print("| %s | %.1f %% | %s |" % (name, share[name], sym))
    print()


if __name__ == "__main__":
    main()
