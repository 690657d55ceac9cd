/*---------------------------------------------------------------------------*\
    aeolianDPMFoam: CFD-DEM of wind-blown sand
    Copyright (C) 2026 aeolianDPMFoam developers
    License: GPL-3.0-or-later (see LICENSE). Links OpenFOAM (GPL-3.0+).
\*---------------------------------------------------------------------------*/

#include "aeolianWind.H"
#include "OStringStream.H"
#include "IStringStream.H"

Foam::scalar Foam::aeolianTopShear(const volVectorField& U)
{
    scalar tau = -1;
    word from;
    forAll(U.boundaryField(), patchi)
    {
        const fvPatchVectorField& pf = U.boundaryField()[patchi];
        if (pf.type() != "fixedShearStress") continue;

        // (the condition keeps its stress private: read it back from what
        // the condition writes)
        OStringStream os;
        pf.write(os);
        IStringStream is(os.str());
        const dictionary d(is);
        const scalar t = mag(d.get<vector>("tau"));
        if (tau >= 0 && mag(t - tau) > 1e-12*max(t, tau))
        {
            FatalErrorInFunction
                << "The patches '" << from << "' and '" << pf.patch().name()
                << "' of " << U.objectPath() << " prescribe different shear"
                << " stresses (" << tau << " and " << t << " m2/s2): the"
                << " wind's friction velocity is then not defined."
                << exit(FatalError);
        }
        tau = t;
        from = pf.patch().name();
    }
    return tau;
}

// ************************************************************************* //
