/*---------------------------------------------------------------------------*\
    aeolianDPMFoam: CFD-DEM of wind-blown sand
    Copyright (C) 2026 aeolianDPMFoam developers
    License: GPL-3.0-or-later (see LICENSE). Links OpenFOAM (GPL-3.0+).

Class
    Foam::DiFelice

Description
    Di Felice (1994) drag with the fluid-fraction correction (the paper's):
    type DiFelice;

SourceFiles
    DiFelice.C

\*---------------------------------------------------------------------------*/

#ifndef DiFelice_H
#define DiFelice_H

#include "aeolianDragModel.H"
#include "demDiFelice.H"

namespace Foam
{

//- Di Felice (1994), SPEC eqs 6-9:
//  F = Cd0/8 pi d^2 rho alpha^2 |ur| ur alpha^-chi
//  chi = 3.7 - 0.65 exp(-(1.5 - log10 Re)^2/2), Re = alpha rho d |ur|/mu
class DiFelice
:
    public aeolianDragModel
{
    //- The law's arithmetic (the DEM's: one grain, or four at a time)
    aeolian::dem::DiFeliceLaw law_;

public:
    TypeName("DiFelice");

    DiFelice(const dictionary& d, const scalar rhoc, const scalar muc)
    :
        aeolianDragModel(d, rhoc, muc),
        law_(rhoc, muc)
    {}

    virtual double beta(double d, double alpha, double magUr) const
    {
        return law_.beta(d, alpha, magUr, nullptr);
    }

    virtual double betaAndSlope
    (
        double d, double alpha, double magUr, double& slope
    ) const
    {
        return law_.beta(d, alpha, magUr, &slope);
    }

    virtual bool hasBetaAndSlope4() const
    {
        return aeolian::dem::DiFeliceLaw::hasLanes();
    }

    virtual void betaAndSlope4
    (
        const double* d, const double* alpha, const double* magUr,
        double* beta, double* slope
    ) const
    {
        law_.beta4(d, alpha, magUr, beta, slope);
    }
};

} // End namespace Foam

#endif

// ************************************************************************* //
