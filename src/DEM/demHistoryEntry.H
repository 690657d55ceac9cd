/*---------------------------------------------------------------------------*\
    aeolianDPMFoam: CFD-DEM of wind-blown sand
    Copyright (C) 2026 aeolianDPMFoam developers
    License: GPL-3.0-or-later (see LICENSE). This file is part of
    aeolianDPMFoam; it does not depend on OpenFOAM.

Description
    One stored contact history entry (carried by global ids).

\*---------------------------------------------------------------------------*/

#ifndef aeolianDEM_demHistoryEntry_H
#define aeolianDEM_demHistoryEntry_H

#include "demVector.H"
#include "demMaterial.H"

namespace aeolian
{
namespace dem
{

//- One stored contact history entry, in the canonical orientation
//  (a < b by global id; b < 0 is wall -(b+1))
template<int D>
struct HistoryEntry
{
    GlobalId a, b;
    typename Kinematics<D>::Tangent deltaT;
    double fnPrev;
    // The mean tangential restoring force of the last step (the exact
    // tangential contact's predictor)
    typename Kinematics<D>::Tangent gPrev;
    // The line of centres the last step's impulses acted along (pairs;
    // zero for a wall)
    Vec<D> nPrev;
};

} // End namespace dem
} // End namespace aeolian

#endif

// ************************************************************************* //
