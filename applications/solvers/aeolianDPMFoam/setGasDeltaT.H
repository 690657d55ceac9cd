/*---------------------------------------------------------------------------*\
    aeolianDPMFoam: CFD-DEM of wind-blown sand
    Copyright (C) 2026 aeolianDPMFoam developers
    License: GPL-3.0-or-later (see LICENSE). Links OpenFOAM (GPL-3.0+).

Description
    The gas step for the next time step (controlDict, re-read every step):
        adjustTimeStep  yes;    // default no: deltaT stays fixed
        maxCo           0.5;    // Courant number bound
        maxDeltaT       8e-5;   // [s]
    As OpenFOAM's setDeltaT (decrease at once, grow by at most 20 % or one
    DEM step a step), but always a whole number of DEM steps (deltaT over
    nSubSteps of the controlDict: the DEM step itself never changes),
    landing on the end time and on the write times of a runTime or
    adjustable writeControl.
    Needs coPerDt: the Courant number per second of step of the last flux.
\*---------------------------------------------------------------------------*/

{
    const dictionary& cd = runTime.controlDict();
    if (cd.getOrDefault<bool>("adjustTimeStep", false))
    {
        const scalar maxCo = cd.getOrDefault<scalar>("maxCo", 0.5);
        const scalar maxDeltaT = cd.getOrDefault<scalar>("maxDeltaT", GREAT);
        if (!(maxCo > 0) || !(maxDeltaT > 0))
        {
            FatalIOErrorInFunction(cd)
                << "With adjustTimeStep, 'maxCo' (" << maxCo << ") and"
                << " 'maxDeltaT' (" << maxDeltaT << ") in " << cd.name()
                << " must be positive (e.g. maxCo 0.5; maxDeltaT 8e-5;)."
                << exit(FatalIOError);
        }
        const scalar dtDEM = cloud.demDeltaT();
        const label n0 = label(std::round(runTime.deltaTValue()/dtDEM));
        // (1e-9: a bound of exactly n DEM steps is n, not n - 1)
        auto steps = [dtDEM](const scalar dt)
        {
            return label(std::floor(min(dt/dtDEM, labelMax/2)*(1 + 1e-9)));
        };
        label n = min(steps(maxDeltaT), max(n0 + 1, label(1.2*n0)));
        if (coPerDt > SMALL) n = min(n, steps(maxCo/coPerDt));
        n = max(n, label(1));

        // Land on a time T in whole DEM steps: take it when it is within
        // this step, split the way there evenly when within two
        const scalar t = runTime.value();
        auto land = [&](const scalar T)
        {
            const label m = label(std::round((T - t)/dtDEM));
            if (m >= 1 && m <= n) n = m;
            else if (m > n && m < 2*n) n = (m + 1)/2;
        };
        land(runTime.endTime().value());
        const word wc = cd.get<word>("writeControl");
        if (wc == "runTime" || wc == "adjustable" || wc == "adjustableRunTime")
        {
            const scalar wi = cd.get<scalar>("writeInterval");
            const scalar t0 = runTime.startTime().value();
            land(t0 + (std::floor((t - t0)/wi + 1e-6) + 1)*wi);
        }
        runTime.setDeltaT(n*dtDEM, false);
    }
}

// ************************************************************************* //
