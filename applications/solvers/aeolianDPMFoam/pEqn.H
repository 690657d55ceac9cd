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

    'consistent yes;' in PIMPLE (as in pimpleFoam): the pressure's change
    over the corrector acts through rAtU = 1/(A - H1), the diagonal without
    the neighbours' coefficients (SIMPLEC), instead of rAU = 1/A. Where the
    neighbours' coefficients dominate the diagonal (k-epsilon's turbulent
    viscosity across thin cells: nut dt/dz^2 > 1 in a 3D box's span), the
    plain corrector leaves a vertical velocity mode unconverged that the
    pressure then amplifies from one gas step to the next; the consistent
    corrector converges it.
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

    // The pressure's coefficient: rAU, or with 'consistent' rAtU (the old
    // pressure's flux moved from rAU to rAtU, so that only the change of
    // the pressure acts through rAtU)
    tmp<volScalarField> rAtUc(rAUc);
    tmp<surfaceScalarField> rAtUcf(rAUcf);
    tmp<surfaceScalarField> snGradPhiOld;
    if (pimple.consistent())
    {
        // (A - H1 is the time derivative's alpha V/dt and the drag's
        // implicit coefficient, positive; the bound, rAtU at most 1000 rAU,
        // only guards it: 0.6 mm span cells at 8e-5 s reach about 180 rAU,
        // where pimpleFoam's bound of 10 rAU left the corrector
        // inconsistent and the gas diverged)
        rAtUc = 1.0/max(1.0/rAUc - UcEqn.H1(), 1e-3/rAUc);
        rAtUcf = fvc::interpolate(rAtUc());
        snGradPhiOld = fvc::snGrad(p)*mesh.magSf();
        phiHbyA += (rAtUcf() - rAUcf)*snGradPhiOld();
    }

    // Pressure gradient at fixedFluxPressure patches consistent with phiHbyA
    constrainPressure(p, Uc, phiHbyA, rAtUcf());

    while (pimple.correctNonOrthogonal())
    {
        fvScalarMatrix pEqn
        (
            fvm::laplacian(alphacf*rAtUcf(), p)
         ==
            fvc::ddt(alphac) + fvc::div(alphacf*phiHbyA)
        );

        pEqn.setReference(pRefCell, pRefValue);

        pEqn.solve(mesh.solver(p.select(pimple.finalInnerIter())));

        if (pimple.finalNonOrthogonalIter())
        {
            phic = phiHbyA - pEqn.flux()/alphacf;

            p.relax();

            if (pimple.consistent())
            {
                // U = rAU (H + forces - grad p_old)
                //   + rAtU (grad p_old - grad p_new), from the face fluxes
                Uc =
                    HbyA
                  + rAUc*reconstructFlux(phicSUSu/rAUcf - snGradPhiOld())
                  + rAtUc()*reconstructFlux
                    (
                        snGradPhiOld() - pEqn.flux()/(alphacf*rAtUcf())
                    );
            }
            else
            {
                Uc =
                    HbyA
                  + rAUc*reconstructFlux
                    (
                        (phicSUSu - pEqn.flux()/alphacf)/rAUcf
                    );
            }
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
