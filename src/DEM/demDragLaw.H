/*---------------------------------------------------------------------------*\
    aeolianDPMFoam: CFD-DEM of wind-blown sand
    Copyright (C) 2026 aeolianDPMFoam developers
    License: GPL-3.0-or-later (see LICENSE). This file is part of
    aeolianDPMFoam; it does not depend on OpenFOAM.

Description
    The drag law as the engine sees it: F = beta (u_f - u_p).

\*---------------------------------------------------------------------------*/

#ifndef aeolianDEM_demDragLaw_H
#define aeolianDEM_demDragLaw_H


namespace aeolian
{
namespace dem
{

//- Drag law seen by the engine: F = beta (u_f - u_p)
class DragLaw
{
public:
    virtual ~DragLaw() {}
    //- Drag coefficient beta [kg/s] for a grain of diameter d in gas of
    //  fraction alpha, at slip speed magUr
    virtual double beta(double d, double alpha, double magUr) const = 0;

    //- beta and its slope dbeta/d|ur| [kg s/m]: between two evaluations
    //  the engine follows the law's tangent. The default differentiates
    //  numerically (central, relative step 1e-5); laws override it with
    //  the closed form.
    virtual double betaAndSlope
    (
        double d, double alpha, double magUr, double& slope
    ) const
    {
        const double b = beta(d, alpha, magUr);
        const double h = 1e-5*magUr;
        slope = h > 0
          ? (beta(d, alpha, magUr + h) - beta(d, alpha, magUr - h))/(2*h)
          : 0;
        return b;
    }

    //- Whether betaAndSlope4 evaluates four grains at once, each lane
    //  bitwise the one-grain betaAndSlope (otherwise the engine calls that
    //  grain by grain)
    virtual bool hasBetaAndSlope4() const { return false; }

    //- betaAndSlope of four grains (where hasBetaAndSlope4)
    virtual void betaAndSlope4
    (
        const double* d, const double* alpha, const double* magUr,
        double* beta, double* slope
    ) const
    {
        for (int k = 0; k < 4; ++k)
        {
            beta[k] = betaAndSlope(d[k], alpha[k], magUr[k], slope[k]);
        }
    }
};

} // End namespace dem
} // End namespace aeolian

#endif

// ************************************************************************* //
