/*---------------------------------------------------------------------------*\
    aeolianDPMFoam: CFD-DEM of wind-blown sand
    Copyright (C) 2026 aeolianDPMFoam developers
    License: GPL-3.0-or-later (see LICENSE). Links OpenFOAM (GPL-3.0+).

Description
    Pressure correction for the volume-averaged gas:
        div(alphacf rAUcf grad p) = d(alpha)/dt + div(alphacf phiHbyA)
    with the body-force flux phicSUSu (drag, gravity) in phiHbyA, so that
    the pressure balances them at the faces (no checkerboarding of the
    hydrostatic part; fixedFluxPressure walls see it).
\*---------------------------------------------------------------------------*/

{
    volVectorField HbyA(constrainHbyA(rAUc*UcEqn.H(), Uc, p));

    surfaceScalarField phiHbyA
    (
        "phiHbyA",
        fvc::flux(HbyA) + alphacf*rAUcf*fvc::ddtCorr(Uc, phic)
    );

    if (p.needReference())
    {
        adjustPhi(phiHbyA, Uc, p);
    }

    phiHbyA += phicSUSu;

    // Pressure gradient at fixedFluxPressure patches consistent with phiHbyA
    constrainPressure(p, Uc, phiHbyA, rAUcf);

    while (pimple.correctNonOrthogonal())
    {
        fvScalarMatrix pEqn
        (
            fvm::laplacian(alphacf*rAUcf, p)
         ==
            fvc::ddt(alphac) + fvc::div(alphacf*phiHbyA)
        );

        pEqn.setReference(pRefCell, pRefValue);

        pEqn.solve(mesh.solver(p.select(pimple.finalInnerIter())));

        if (pimple.finalNonOrthogonalIter())
        {
            phic = phiHbyA - pEqn.flux()/alphacf;

            p.relax();

            Uc =
                HbyA
              + rAUc*reconstructFlux((phicSUSu - pEqn.flux()/alphacf)/rAUcf);
            Uc.correctBoundaryConditions();
        }
    }

    // Continuity error of the gas volume flux
    {
        const volScalarField contErr
        (
            fvc::ddt(alphac) + fvc::div(alphacf*phic)
        );
        const scalar sumLocal =
            runTime.deltaTValue()*mag(contErr)().weightedAverage(mesh.V()).value();
        const scalar global =
            runTime.deltaTValue()*contErr.weightedAverage(mesh.V()).value();
        cumulativeContErr += global;

        Info<< "time step continuity errors : sum local = " << sumLocal
            << ", global = " << global
            << ", cumulative = " << cumulativeContErr << endl;
    }
}
