/*---------------------------------------------------------------------------*\
    aeolianDPMFoam: CFD-DEM of wind-blown sand
    Copyright (C) 2026 aeolianDPMFoam developers
    License: GPL-3.0-or-later (see LICENSE). Links OpenFOAM (GPL-3.0+).

Description
    The plain PISO corrector's guard (PIMPLE 'consistent no', OpenFOAM's
    default), at the first outer iteration of every gas step.

    The corrector takes a cell's velocity as H/A, with the neighbours' part
    of the momentum matrix (H) lagged. For a velocity mode uniform across
    the horizontal (x and z) the horizontal neighbours' coefficients cancel
    in the implicit solution but not in H/A: where they reach a large share
    r of the diagonal A, the pressure that the corrector needs to correct
    that mode grows as 1/(1 - r), and the next gas step's momentum predictor
    (which solves the horizontal coupling implicitly) overshoots by the
    same factor. The vertical velocity then grows from one gas step to the
    next, sign alternating, in the clear air under the top, until the run
    fails. r is set by the turbulent viscosity across the horizontal cells,
    nut deltaT/dx^2 and nut deltaT/dz^2 (k-epsilon's nut near the top of the
    box is kappa u* y, some 0.4 m2/s), and the convection. Measured with
    the gas alone from the tutorials' states: the 2D box ran at r = 0.71
    and 0.78 and diverged at 0.82 (within 86 gas steps); the 3D box ran at
    0.76 and 0.83 and diverged at 0.86 (within 212). Above rMax = 0.8 the
    run is stopped with what to change. 'consistent yes' (pEqn.H) runs
    there (the 3D box at 0.99) and is not checked.
\*---------------------------------------------------------------------------*/

if (!pimple.consistent() && pimple.firstIter())
{
    const scalar rMax = 0.8;

    // The vertical: against gravity, or y without it
    const vector up
    (
        mag(g.value()) > VSMALL
      ? vector(-g.value()/mag(g.value()))
      : vector(0, 1, 0)
    );

    // Each cell's sum of the magnitudes of its horizontal neighbours'
    // coefficients (faces whose normal is within 60 degrees of horizontal)
    scalarField h(mesh.nCells(), Zero);
    {
        const labelUList& own = mesh.owner();
        const labelUList& nei = mesh.neighbour();
        const vectorField& Sf = mesh.Sf().primitiveField();
        const scalarField& magSf = mesh.magSf().primitiveField();
        // (through a const reference: the non-const lower() of a
        // symmetric matrix would give it a lower triangle of its own)
        const fvVectorMatrix& M = UcEqn;
        const scalarField& lower = M.lower();
        const scalarField& upper = M.upper();
        forAll(nei, facei)
        {
            if (mag(Sf[facei] & up) < 0.5*magSf[facei])
            {
                h[own[facei]] += mag(upper[facei]);
                h[nei[facei]] += mag(lower[facei]);
            }
        }
        forAll(mesh.boundary(), patchi)
        {
            const fvPatch& pp = mesh.boundary()[patchi];
            if (!pp.coupled())
            {
                continue;
            }
            const labelUList& fc = pp.faceCells();
            const vectorField& bc = M.boundaryCoeffs()[patchi];
            const vectorField& pSf = pp.Sf();
            const scalarField& pMagSf = pp.magSf();
            forAll(fc, i)
            {
                if (mag(pSf[i] & up) < 0.5*pMagSf[i])
                {
                    h[fc[i]] += cmptAv(cmptMag(bc[i]));
                }
            }
        }
    }

    // r = h/(A V), its largest value and where
    const scalarField& V = mesh.V();
    const scalarField& rA = rAUc.primitiveField();
    label worst = -1;
    scalar rWorst = 0;
    forAll(h, celli)
    {
        const scalar r = h[celli]*rA[celli]/V[celli];
        if (r > rWorst)
        {
            rWorst = r;
            worst = celli;
        }
    }
    const scalar rAll = returnReduce(rWorst, maxOp<scalar>());
    if (rAll > rMax)
    {
        // (the lowest processor that holds the largest value reports it)
        const label reporter = returnReduce
        (
            rWorst == rAll && worst >= 0 ? Pstream::myProcNo() : labelMax,
            minOp<label>()
        );
        point where(point::max);
        if (Pstream::myProcNo() == reporter)
        {
            where = mesh.C()[worst];
        }
        reduce(where, minOp<point>());

        const dictionary& pimpleDict = mesh.solutionDict().subDict("PIMPLE");
        FatalIOErrorInFunction(pimpleDict)
            << "At time " << runTime.timeName() << " s (gas step "
            << runTime.deltaTValue() << " s) the gas momentum matrix's"
            << " horizontal neighbour coefficients reach " << rAll
            << " of its diagonal (the cell at " << where << "), above "
            << rMax << ": with the plain PISO corrector (entry 'consistent'"
            << " of PIMPLE in " << pimpleDict.name() << " is off) a vertical"
            << " velocity mode would grow from one gas step to the next"
            << " there and the run would diverge. The share comes from the"
            << " turbulent viscosity across the horizontal cells (nut"
            << " deltaT/dx^2, nut deltaT/dz^2) and the convection. Set"
            << " 'consistent yes;' in PIMPLE (the corrector with"
            << " rAtU = 1/(A - H1), stable there), or shorten deltaT"
            << " (maxDeltaT with adjustTimeStep), or widen the cells."
            << exit(FatalIOError);
    }
}


// ************************************************************************* //
