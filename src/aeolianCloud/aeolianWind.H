/*---------------------------------------------------------------------------*\
    aeolianDPMFoam: CFD-DEM of wind-blown sand
    Copyright (C) 2026 aeolianDPMFoam developers
    License: GPL-3.0-or-later (see LICENSE). Links OpenFOAM (GPL-3.0+).

Function
    Foam::aeolianTopShear

Description
    The wind's one parameter: the kinematic shear stress |tau| = u*^2
    [m2/s2] that the gas velocity's fixedShearStress patches prescribe (the
    top of the tutorial). aeolianBedInit's initial log-law wind (u*) and
    the stressProfiles' topStress (rho |tau|) follow it unless given.
    Returns -1 if no patch is fixedShearStress; several such patches with
    different stresses are an error.

SourceFiles
    aeolianWind.C

\*---------------------------------------------------------------------------*/

#ifndef aeolianWind_H
#define aeolianWind_H

#include "volFields.H"

namespace Foam
{
    scalar aeolianTopShear(const volVectorField& U);
}

#endif

// ************************************************************************* //
