/*---------------------------------------------------------------------------*\
    aeolianDPMFoam: CFD-DEM of wind-blown sand
    Copyright (C) 2026 aeolianDPMFoam developers
    License: GPL-3.0-or-later (see LICENSE). Links OpenFOAM (GPL-3.0+).

Class
    Foam::SchillerNaumann

Description
    Schiller-Naumann drag on an isolated sphere (no fluid-fraction
    correction):
    type SchillerNaumann;

SourceFiles
    SchillerNaumann.C

\*---------------------------------------------------------------------------*/

#ifndef SchillerNaumann_H
#define SchillerNaumann_H

#include "aeolianDragModel.H"
#include "mathematicalConstants.H"

namespace Foam
{

//- Schiller-Naumann on an isolated sphere (no fluid-fraction correction)
class SchillerNaumann
:
    public aeolianDragModel
{
public:
    TypeName("SchillerNaumann");

    SchillerNaumann(const dictionary& d, const scalar rhoc, const scalar muc)
    :
        aeolianDragModel(d, rhoc, muc)
    {}

    virtual double beta(double d, double, double magUr) const
    {
        const scalar Re = max(rhoc_*d*magUr/muc_, 1e-12);
        return CdRe(Re)*muc_*constant::mathematical::pi*d/8;
    }

    virtual double betaAndSlope
    (
        double d, double alpha, double magUr, double& slope
    ) const
    {
        // (one power of Re serves beta and its slope)
        const scalar Re0 = rhoc_*d*magUr/muc_;
        const scalar Re = max(Re0, 1e-12);
        const scalar k = muc_*constant::mathematical::pi*d/8;
        if (Re < 1000)
        {
            const scalar c = 0.15*std::pow(Re, 0.687);
            const scalar b = 24*(1 + c)*k;
            slope = Re0 > 1e-12 ? b/magUr*0.687*c/(1 + c) : 0;
            return b;
        }
        const scalar b = 0.44*Re*k;
        slope = b/magUr;
        return b;
    }
};

} // End namespace Foam

#endif

// ************************************************************************* //
