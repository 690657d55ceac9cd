/*---------------------------------------------------------------------------*\
    aeolianDPMFoam: CFD-DEM of wind-blown sand
    Copyright (C) 2026 aeolianDPMFoam developers
    License: GPL-3.0-or-later (see LICENSE). This file is part of
    aeolianDPMFoam; it does not depend on OpenFOAM.

Description
    The narrow interface of contact statistics: one sample per contact of
    a sampled step.

\*---------------------------------------------------------------------------*/

#ifndef aeolianDEM_demContactSampler_H
#define aeolianDEM_demContactSampler_H

#include "demVector.H"
#include "demMaterial.H"

namespace aeolian
{
namespace dem
{

//- Per-contact data handed to a sampler
template<int D>
struct ContactSample
{
    GlobalId a, b;          // global ids; b < 0: wall index -(b+1)
    Vec<D> xa, xb;          // centres (xb: contact point for a wall)
    Vec<D> fn, ft;          // normal, tangential force on a [N] (step mean)
    bool shared = false;    // a partner is another processor's ghost (the
                            // pair is sampled on both processors)
    bool fixedA = false, fixedB = false;    // a, b of a fixed class
};

//- Narrow interface for statistics of contacts
template<int D>
class ContactSampler
{
public:
    virtual ~ContactSampler() {}
    virtual void contact(const ContactSample<D>&) = 0;
};

} // End namespace dem
} // End namespace aeolian

#endif

// ************************************************************************* //
