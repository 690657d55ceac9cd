/*---------------------------------------------------------------------------*\
    aeolianDPMFoam: CFD-DEM of wind-blown sand
    Copyright (C) 2026 aeolianDPMFoam developers
    License: GPL-3.0-or-later (see LICENSE). Links OpenFOAM (GPL-3.0+).
\*---------------------------------------------------------------------------*/

#include "noDrag.H"
#include "addToRunTimeSelectionTable.H"

namespace Foam
{
    defineTypeNameAndDebug(noDrag, 0);
    addToRunTimeSelectionTable(aeolianDragModel, noDrag, dictionary);
}

// ************************************************************************* //
