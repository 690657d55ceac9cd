/*---------------------------------------------------------------------------*\
    aeolianDPMFoam: CFD-DEM of wind-blown sand
    Copyright (C) 2026 aeolianDPMFoam developers
    License: GPL-3.0-or-later (see LICENSE). This file is part of
    aeolianDPMFoam; it does not depend on OpenFOAM.

Description
    Planar soft-sphere walls and specular reflecting planes.

\*---------------------------------------------------------------------------*/

#ifndef aeolianDEM_demWalls_H
#define aeolianDEM_demWalls_H

#include "demVector.H"
#include <string>

namespace aeolian
{
namespace dem
{

//- Planar soft-sphere wall: point and unit normal into the domain
template<int D>
struct Wall
{
    Vec<D> p, n;
    std::string name;
};

//- Specular reflecting plane: point and unit normal into the domain
template<int D>
struct Reflector
{
    Vec<D> p, n;
    std::string name;
};

} // End namespace dem
} // End namespace aeolian

#endif

// ************************************************************************* //
