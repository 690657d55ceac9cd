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
#include "mathematicalConstants.H"

namespace Foam
{

//- Di Felice (1994), SPEC eqs 6-9:
//  F = Cd0/8 pi d^2 rho alpha^2 |ur| ur alpha^-chi
//  chi = 3.7 - 0.65 exp(-(1.5 - log10 Re)^2/2), Re = alpha rho d |ur|/mu
class DiFelice
:
    public aeolianDragModel
{
    //- beta and, with slope, dbeta/d|ur|. Re is proportional to |ur|, so
    //  dbeta/d|ur| = beta/|ur| dln(beta)/dln(Re), with
    //  dln(beta)/dln(Re) = dln(Cd0 Re)/dln(Re) - ln(alpha) dchi/dln(Re)
    double eval(double d, double alpha, double magUr, double* slope) const
    {
        // Cd0 |ur| pi d^2 rho/8 = CdRe mu pi d/(8 alpha); one logarithm
        // of Re serves Re^0.687 and log10(Re)
        const scalar Re0 = alpha*rhoc_*d*magUr/muc_;
        const scalar Re = max(Re0, 1e-12);
        const scalar lnRe = std::log(Re);
        const scalar ln10 = std::log(10.0);
        scalar CdRe, dlnCdRe;
        if (Re < 1000)
        {
            const scalar c = 0.15*std::exp(0.687*lnRe);
            CdRe = 24*(1 + c);
            dlnCdRe = 0.687*c/(1 + c);
        }
        else
        {
            CdRe = 0.44*Re;
            dlnCdRe = 1;
        }
        const scalar l = 1.5 - lnRe/ln10;
        const scalar g = 0.65*std::exp(-0.5*l*l);
        const scalar chi = 3.7 - g;
        const scalar lnAlpha = alpha == 1 ? 0 : std::log(alpha);
        const scalar alphaPow = alpha == 1 ? 1 : std::exp((2 - chi)*lnAlpha);
        const scalar b = CdRe*muc_*constant::mathematical::pi*d/(8*alpha)*alphaPow;
        if (slope)
        {
            // dchi/dln(Re) = -g l/ln(10)
            *slope = Re0 > 1e-12
              ? b/magUr*(dlnCdRe + lnAlpha*g*l/ln10)
              : 0;
        }
        return b;
    }

public:
    TypeName("DiFelice");

    DiFelice(const dictionary& d, const scalar rhoc, const scalar muc)
    :
        aeolianDragModel(d, rhoc, muc)
    {}

    virtual double beta(double d, double alpha, double magUr) const
    {
        return eval(d, alpha, magUr, nullptr);
    }

    virtual double betaAndSlope
    (
        double d, double alpha, double magUr, double& slope
    ) const
    {
        return eval(d, alpha, magUr, &slope);
    }
};

} // End namespace Foam

#endif

// ************************************************************************* //
