/*---------------------------------------------------------------------------*\
    aeolianDPMFoam: CFD-DEM of wind-blown sand
    Copyright (C) 2026 aeolianDPMFoam developers
    License: GPL-3.0-or-later (see LICENSE). This file is part of
    aeolianDPMFoam; it does not depend on OpenFOAM.

Class
    aeolian::dem::DiFeliceLaw

Description
    The arithmetic of Di Felice's drag (1994) with the fluid-fraction
    correction (SPEC eqs 6-9), one grain at a time and four at a time
    (AVX2): the same operations in the same order on every lane, with the
    exponentials and logarithms of demFastMath.H, so that the two give
    bitwise the same beta and slope. The run-time selectable law (the
    cloud's DiFelice) calls it.

    F = Cd0/8 pi d^2 rho alpha^2 |ur| ur alpha^-chi,
    chi = 3.7 - 0.65 exp(-(1.5 - log10 Re)^2/2), Re = alpha rho d |ur|/mu,
    Cd0 Re = 24 (1 + 0.15 Re^0.687) below Re = 1000, 0.44 Re above.

SourceFiles
    demDiFelice.C

\*---------------------------------------------------------------------------*/

#ifndef aeolianDEM_demDiFelice_H
#define aeolianDEM_demDiFelice_H

namespace aeolian
{
namespace dem
{

class DiFeliceLaw
{
    //- Gas density [kg/m^3] and dynamic viscosity [Pa s]
    double rho_, mu_;

public:

    DiFeliceLaw(const double rho, const double mu) : rho_(rho), mu_(mu) {}

    //- beta [kg/s] of a grain of diameter d in gas of fraction alpha at
    //  slip speed magUr; with slope, dbeta/d|ur| [kg s/m]
    double beta(double d, double alpha, double magUr, double* slope) const;

    //- Whether beta4 takes four grains at a time (an AVX2 build)
    static bool hasLanes();

    //- beta and slope of four grains (hasLanes(): each lane bitwise
    //  beta(); otherwise one at a time)
    void beta4
    (
        const double* d, const double* alpha, const double* magUr,
        double* beta, double* slope
    ) const;
};

} // End namespace dem
} // End namespace aeolian

#endif

// ************************************************************************* //
