/*---------------------------------------------------------------------------*\
    aeolianDPMFoam: CFD-DEM of wind-blown sand
    Copyright (C) 2026 aeolianDPMFoam developers
    License: GPL-3.0-or-later (see LICENSE). Links OpenFOAM (GPL-3.0+).

Class
    Foam::noDrag

Description
    No drag (DEM-only runs and tests):
    type none;

SourceFiles
    noDrag.C

\*---------------------------------------------------------------------------*/

#ifndef noDrag_H
#define noDrag_H

#include "aeolianDragModel.H"
#include "mathematicalConstants.H"

namespace Foam
{

//- No drag (for DEM-only runs and tests)
class noDrag
:
    public aeolianDragModel
{
public:
    TypeName("none");

    noDrag(const dictionary& d, const scalar rhoc, const scalar muc)
    :
        aeolianDragModel(d, rhoc, muc)
    {}

    virtual double beta(double, double, double) const { return 0; }

    virtual double betaAndSlope(double, double, double, double& s) const
    {
        s = 0;
        return 0;
    }
};

} // End namespace Foam

#endif

// ************************************************************************* //
