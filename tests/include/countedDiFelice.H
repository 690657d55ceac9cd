/*---------------------------------------------------------------------------*\
    aeolianDPMFoam: CFD-DEM of wind-blown sand
    Copyright (C) 2026 aeolianDPMFoam developers
    License: GPL-3.0-or-later (see LICENSE).

Description
    Di Felice's drag (air: rho 1.2 kg/m3, mu 1.8e-5 Pa s) as the engine's
    DragLaw, counting its calls: nOne one-grain evaluations of beta and its
    slope, nFour four-grain ones (the drag pass's stale grains in lanes).
    For the tests that compare the vector and the plain loops bitwise.

\*---------------------------------------------------------------------------*/

#ifndef countedDiFelice_H
#define countedDiFelice_H

#include "demDiFelice.H"
#include "demDragLaw.H"

namespace aeolianTest
{

struct CountedDiFelice : aeolian::dem::DragLaw
{
    aeolian::dem::DiFeliceLaw law{1.2, 1.8e-5};
    mutable long nOne = 0, nFour = 0;

    double beta(double d, double a, double u) const override
    {
        return law.beta(d, a, u, nullptr);
    }

    double betaAndSlope(double d, double a, double u, double& s) const override
    {
        ++nOne;
        return law.beta(d, a, u, &s);
    }

    bool hasBetaAndSlope4() const override
    {
        return aeolian::dem::DiFeliceLaw::hasLanes();
    }

    void betaAndSlope4
    (
        const double* d, const double* a, const double* u,
        double* b, double* s
    ) const override
    {
        ++nFour;
        law.beta4(d, a, u, b, s);
    }
};

} // End namespace aeolianTest

#endif

// ************************************************************************* //
